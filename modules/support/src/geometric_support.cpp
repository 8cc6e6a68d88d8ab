// Construction and evaluation of the G1 support: per-sector vertex normals, shared cubic edge
// curves (Walton & Meek 1996), and quartic Gregory patches whose interior points follow
// Chiyokura & Kimura's cross-boundary construction (see geometric_support.h for why it is G1).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include "anatomesh/core/disjoint_sets.h"
#include "anatomesh/core/error.h"
#include "anatomesh/core/timer.h"
#include "support_data.h"

namespace anatomesh {
namespace {

std::string format_vector(const Vector3& p) {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, "(%.9g, %.9g, %.9g)", p.x, p.y, p.z);
  return buffer;
}

bool is_finite(const Vector3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }


// Interior angle of a triangle at `at`, between the edges towards `p` and `q`.
double corner_angle(const Vector3& at, const Vector3& p, const Vector3& q) {
  const Vector3 e1 = p - at, e2 = q - at;
  return std::atan2(norm(cross(e1, e2)), dot(e1, e2));
}

// Two sectors of a vertex whose normals agree within this sine (~0.6°, far under any ridge angle
// features::detect_features uses) are merged into one.
constexpr double kParallelNormalsSine = 1e-2;
// The ridge direction N_left × N_right is used down to this sine (its direction is then still
// exact to ~1e-10): only it lies in both tangent planes, which the smooth edges next to the ridge
// need to stay G1. Below it (opposite normals of a knife edge folded flat) no direction is defined.
constexpr double kRidgeDirectionSine = 1e-6;
// A chord this close to the end normal (sine ~ 1e-3, 0.06°) has no usable projection.
constexpr double kChordAlongNormalSine = 1e-3;
// Relative area (area / longest edge²) under which a triangle is zero-area: its smallest angle is
// ~1e-12 rad, so its normal is rounding noise.
constexpr double kZeroAreaRelative = 1e-12;
constexpr int kFitLayers = 1;

// Tangent of an edge curve at one end, and the control point distance (see the header).
struct CurveEnd {
  Vector3 tangent;  // unit, oriented along the chord
  double length = 0.0;
  bool fallback = false;
};

CurveEnd curve_end(const Vector3& chord, double chord_length, const Vector3& normal_here,
                   const Vector3& normal_other_side, bool same_sector) {
  const Vector3 direction = chord / chord_length;
  CurveEnd end;
  Vector3 tangent;
  if (!same_sector) {
    const Vector3 ridge = cross(normal_here, normal_other_side);
    const double sine = norm(ridge);
    if (sine > kRidgeDirectionSine) {
      tangent = ridge / sine;
      if (dot(tangent, direction) < 0.0) tangent = -tangent;
    } else {
      // Exactly parallel or opposite sides (a knife edge folded flat): the plane of the mean
      // normal is the best guess left.
      const Vector3 mean = normalized(normal_here + normal_other_side);
      tangent = direction - dot(direction, mean) * mean;
    }
  } else {
    tangent = direction - dot(direction, normal_here) * normal_here;
  }
  const double tangent_length = norm(tangent);
  if (tangent_length < kChordAlongNormalSine) {
    end.tangent = direction;
    end.fallback = true;
  } else {
    end.tangent = tangent / tangent_length;
  }
  const double cosine = std::clamp(dot(end.tangent, direction), 0.0, 1.0);
  end.length = 2.0 * chord_length / (3.0 * (1.0 + cosine));
  return end;
}

// Least-squares coefficients (k, h) of d ≈ k·b + h·g.
std::array<double, 2> decompose(const Vector3& d, const Vector3& b, const Vector3& g) {
  const double bb = dot(b, b), bg = dot(b, g), gg = dot(g, g);
  const double db = dot(d, b), dg = dot(d, g);
  const double determinant = bb * gg - bg * bg;
  if (!(determinant > 1e-300)) return {0.0, gg > 0.0 ? dg / gg : 0.0};
  return {(db * gg - dg * bg) / determinant, (dg * bb - db * bg) / determinant};
}

// Fills patch.interior[a][s] and interior[b][s] for edge s (from slot a to slot b) so that the
// derivative across the edge is k(t)·B(t) + h(t)·C'(t) (header). Needs the corners and every
// edge's degree-4 points.
void solve_edge_interior(GregoryPatch& patch, const std::array<Vector3, 3>& normals,
                         const std::array<std::array<Vector3, 2>, 3>& cubic_inner, int s) {
  const int a = (s + 1) % 3, b = (s + 2) % 3;
  const Vector3& c0 = patch.corner[a];
  const Vector3& c1 = cubic_inner[s][0];
  const Vector3& c2 = cubic_inner[s][1];
  const Vector3& c3 = patch.corner[b];
  const Vector3 e0 = c0, e1 = patch.edge[s][0], e2 = patch.edge[s][1], e3 = patch.edge[s][2], e4 = c3;
  // Row-1 points at the ends: on the neighbouring edges of this triangle.
  const Vector3 r0 = patch.edge[b][2];  // edge b runs s -> a; its point next to a
  const Vector3 r3 = patch.edge[a][0];  // edge a runs b -> s; its point next to b
  // Derivative in the direction (λ_s +1, λ_a −1/2, λ_b −1/2), as Bernstein coefficients d_0..d_3.
  const Vector3 d0 = 4.0 * (r0 - 0.5 * (e0 + e1));
  const Vector3 d3 = 4.0 * (r3 - 0.5 * (e3 + e4));
  const Vector3 g0 = 3.0 * (c1 - c0), g1 = 3.0 * (c2 - c1), g2 = 3.0 * (c3 - c2);
  const Vector3 binormal0 = cross(normals[a], normalized(g0));
  const Vector3 binormal1 = cross(normals[b], normalized(g2));
  const auto [k0, h0] = decompose(d0, binormal0, g0);
  const auto [k1, h1] = decompose(d3, binormal1, g2);
  // k(t)B(t) as degree-2 Bernstein coefficients, elevated to degree 3 (middle two).
  const Vector3 a0 = k0 * binormal0, a1 = 0.5 * (k0 * binormal1 + k1 * binormal0), a2 = k1 * binormal1;
  const Vector3 kb1 = (a0 + 2.0 * a1) / 3.0, kb2 = (2.0 * a1 + a2) / 3.0;
  // h(t)C'(t), degree 3 (middle two).
  const Vector3 hc1 = (2.0 * h0 * g1 + h1 * g0) / 3.0, hc2 = (h0 * g2 + 2.0 * h1 * g1) / 3.0;
  const Vector3 d1 = kb1 + hc1, d2 = kb2 + hc2;
  patch.interior[a][s] = 0.25 * d1 + 0.5 * (e1 + e2);
  patch.interior[b][s] = 0.25 * d2 + 0.5 * (e2 + e3);
}

// Solves the symmetric 5x5 system a·x = b by Gaussian elimination with partial pivoting;
// false when it is singular (fewer than five independent neighbours).
bool solve_5x5(std::array<std::array<double, 5>, 5> a, std::array<double, 5> b, std::array<double, 5>& x) {
  for (int column = 0; column < 5; ++column) {
    int pivot = column;
    for (int row = column + 1; row < 5; ++row)
      if (std::abs(a[row][column]) > std::abs(a[pivot][column])) pivot = row;
    if (!(std::abs(a[pivot][column]) > 1e-12)) return false;
    std::swap(a[pivot], a[column]);
    std::swap(b[pivot], b[column]);
    for (int row = column + 1; row < 5; ++row) {
      const double factor = a[row][column] / a[column][column];
      for (int k = column; k < 5; ++k) a[row][k] -= factor * a[column][k];
      b[row] -= factor * b[column];
    }
  }
  for (int row = 4; row >= 0; --row) {
    double value = b[row];
    for (int k = row + 1; k < 5; ++k) value -= a[row][k] * x[k];
    x[row] = value / a[row][row];
  }
  return true;
}

// The normal at p of the quadric height function z = a x² + b xy + c y² + d x + e y (in the frame
// of the first estimate `normal`) fitted by least squares to `neighbours`: second-order accurate
// where facet normals are first-order only. Returns `normal` when the fit is singular or tilts
// it by more than ~30° (noise or a fold, where the facet estimate is the safer one).
Vector3 fitted_normal(const Vector3& p, const Vector3& normal, const std::vector<Vector3>& neighbours) {
  if (neighbours.size() < 5) return normal;
  const Vector3 helper = std::abs(normal.x) < 0.6 ? Vector3{1, 0, 0} : Vector3{0, 1, 0};
  const Vector3 t1 = normalized(cross(normal, helper)), t2 = cross(normal, t1);
  double scale = 0.0;
  for (const Vector3& q : neighbours) scale += distance(q, p);
  scale = neighbours.size() / scale;  // unit lengths ~ the mean neighbour distance, for conditioning
  std::array<std::array<double, 5>, 5> normal_matrix{};
  std::array<double, 5> right{};
  for (const Vector3& q : neighbours) {
    const Vector3 d = (q - p) * scale;
    const double x = dot(d, t1), y = dot(d, t2), z = dot(d, normal);
    const std::array<double, 5> row{x * x, x * y, y * y, x, y};
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 5; ++j) normal_matrix[i][j] += row[i] * row[j];
      right[i] += row[i] * z;
    }
  }
  std::array<double, 5> coefficients{};
  if (!solve_5x5(normal_matrix, right, coefficients)) return normal;
  const Vector3 fitted = normalized(normal - coefficients[3] * t1 - coefficients[4] * t2);
  return dot(fitted, normal) > 0.85 ? fitted : normal;
}

}  // namespace

namespace {

// One level of de Casteljau's reduction of a triangular Bézier net, in place: the points of degree
// d - 1 from those of degree d, Q_{ijk} = λ_0 Q_{i+1,j,k} + λ_1 Q_{i,j+1,k} + λ_2 Q_{i,j,k+1}, with
// the multi-index (i, j, d - i - j) at row i, column j (row i of degree d starts at
// Σ_{r<i} (d + 1 - r)). A slot written (out(i, j) = in(i, j) − i) is never read again at its level.
template <int degree>
void reduce_level(std::array<Vector3, 15>& points, const std::array<double, 3>& lambda) {
  constexpr auto in = [](int i, int j) { return (degree + 1) * i - i * (i - 1) / 2 + j; };
  constexpr auto out = [](int i, int j) { return degree * i - i * (i - 1) / 2 + j; };
#pragma GCC unroll 4
  for (int i = 0; i < degree; ++i) {
#pragma GCC unroll 4
    for (int j = 0; i + j < degree; ++j) {
      points[out(i, j)] = lambda[0] * points[in(i + 1, j)] + lambda[1] * points[in(i, j + 1)] + lambda[2] * points[in(i, j)];
    }
  }
}

}  // namespace

PatchSample evaluate_patch(const GregoryPatch& patch, const std::array<double, 3>& lambda) {
  // The quartic's 15 control points, multi-index (i, j, 4 - i - j) at row i, column j (row i
  // holds 5 - i points), with the three interior points blended for this λ; then de Casteljau's
  // reduction to the three points of degree 1, Q_0, Q_1, Q_2: the position is Σ λ_i Q_i and the
  // derivative in λ_i (the λ taken as independent) is 4 Q_i, plus, for the blended points, their
  // Bernstein weight times the blend's own derivative. Term by term, with the classification of
  // each multi-index at every call, this took a quarter of the remesher's instructions in
  // closest-point walks (callgrind, the frog liver's computational mesh).
  std::array<Vector3, 15> points;
  const auto at = [](int i, int j) { return 5 * i - i * (i - 1) / 2 + j; };  // row i starts at Σ_{r<i} (5 - r)
  for (int i = 0; i < 3; ++i) {
    // Corner i: multi-index 4 at slot i.
    std::array<int, 3> m{};
    m[i] = 4;
    points[at(m[0], m[1])] = patch.corner[i];
  }
  for (int s = 0; s < 3; ++s) {
    // Edge s (slot s at 0): edge[s][j - 1] has multiplicity j at slot b = s + 2 and 4 - j at a = s + 1.
    const int edge_a = (s + 1) % 3, edge_b = (s + 2) % 3;
    for (int j = 1; j <= 3; ++j) {
      std::array<int, 3> m{};
      m[edge_b] = j;
      m[edge_a] = 4 - j;
      points[at(m[0], m[1])] = patch.edge[s][j - 1];
    }
  }
  // The interior points (multiplicity 2 at slot a), each a blend of its two versions that is exact
  // on the edges x and y: (λ_x P_y + λ_y P_x) / (λ_x + λ_y).
  std::array<Vector3, 3> partial{};
  for (int a = 0; a < 3; ++a) {
    const int x = (a + 1) % 3, y = (a + 2) % 3;
    std::array<int, 3> m{1, 1, 1};
    m[a] = 2;
    const Vector3& on_x = patch.interior[a][x];
    const Vector3& on_y = patch.interior[a][y];
    const double sum = lambda[x] + lambda[y];
    Vector3& point = points[at(m[0], m[1])];
    if (sum < 1e-100) {
      point = 0.5 * (on_x + on_y);  // its basis function and derivatives vanish here
      continue;
    }
    point = (lambda[x] * on_y + lambda[y] * on_x) / sum;
    // Bernstein weight 12 λ_a² λ_x λ_y times the blend's derivative in λ_x and λ_y.
    const double weight = 12.0 * lambda[a] * lambda[a] * lambda[x] * lambda[y];
    const double inverse_square = weight / (sum * sum);
    partial[x] += (lambda[y] * inverse_square) * (on_y - on_x);
    partial[y] += (lambda[x] * inverse_square) * (on_x - on_y);
  }
  // De Casteljau in place, degree 4 → 3 → 2 → 1 (reduce_level, unrolled at compile time).
  reduce_level<4>(points, lambda);
  reduce_level<3>(points, lambda);
  reduce_level<2>(points, lambda);
  // Degree 1: out(i, j) = 2i - i(i-1)/2 + j: (0,0) → 0 is Q_2 (k = 1), (0,1) → 1 is Q_1, (1,0) → 2 is Q_0.
  const Vector3& q0 = points[2];
  const Vector3& q1 = points[1];
  const Vector3& q2 = points[0];
  const Vector3 position = lambda[0] * q0 + lambda[1] * q1 + lambda[2] * q2;
  partial[0] += 4.0 * q0;
  partial[1] += 4.0 * q1;
  partial[2] += 4.0 * q2;
  return {position, partial[1] - partial[0], partial[2] - partial[0]};
}

GeometricSupport GeometricSupport::build(const SurfaceMesh& mesh, const SupportOptions& options) {
  const Stopwatch stopwatch;
  auto data = std::make_shared<Data>();
  data->mesh = mesh;
  data->options = options;
  const SurfaceMesh& m = data->mesh;
  const std::uint32_t triangle_slots = m.triangle_slot_count();
  const std::uint32_t vertex_slots = m.vertex_slot_count();
  const std::uint32_t corner_slots = 3 * triangle_slots;
  if (options.max_projection_steps < 8 || options.max_projection_steps > 100000)
    throw Error("geometric support: max_projection_steps = " + std::to_string(options.max_projection_steps) +
                " is outside [8, 100000]");
  if (m.triangle_count() == 0) throw Error("geometric support: the mesh has no triangles");
  if (!options.vertex_normals.empty() && options.vertex_normals.size() != vertex_slots)
    throw Error("geometric support: " + std::to_string(options.vertex_normals.size()) +
                " vertex normals given for a mesh of " + std::to_string(vertex_slots) + " vertex slots");

  // ----- validation: finite positions, no zero-area triangle --------------------------------
  std::vector<Vector3> triangle_normals(triangle_slots);
  for (std::uint32_t t = 0; t < triangle_slots; ++t) {
    if (!m.is_triangle_alive(TriangleId(t))) continue;
    const TriangleVertices v = m.triangle(TriangleId(t));
    for (std::uint32_t vertex : v)
      if (!is_finite(m.position(VertexId(vertex))))
        throw Error("geometric support: vertex " + std::to_string(vertex) + " has a non-finite coordinate " +
                    format_vector(m.position(VertexId(vertex))));
    const Vector3 n = m.triangle_normal_unnormalized(TriangleId(t));
    double longest = 0.0;
    for (int i = 0; i < 3; ++i)
      longest = std::max(longest, squared_norm(m.position(VertexId(v[(i + 1) % 3])) - m.position(VertexId(v[i]))));
    if (!(0.5 * norm(n) > kZeroAreaRelative * longest))
      throw Error("geometric support: triangle " + std::to_string(t) + " (vertices " + std::to_string(v[0]) + ", " +
                  std::to_string(v[1]) + ", " + std::to_string(v[2]) + ") has zero area");
    triangle_normals[t] = normalized(n);
  }

  // ----- sectors: corners of a vertex joined across interior edges that are not ridges -----
  DisjointSets sectors(corner_slots);
  SupportReport& report = data->report;
  for (std::uint32_t c = 0; c < corner_slots; ++c) {
    if (!m.is_triangle_alive(SurfaceMesh::triangle_of(Corner(c)))) continue;
    const Corner opposite = m.opposite(Corner(c));
    if (!opposite.valid()) {
      ++report.boundary_edge_count;
      continue;
    }
    if (opposite.index() < c || (m.edge_tags(Corner(c)) & kEdgeRidge)) continue;
    // Edge a = vertex(next(c)) -> b = vertex(prev(c)); across it, a is at prev(opposite).
    sectors.unite(SurfaceMesh::next(Corner(c)).index(), SurfaceMesh::prev(opposite).index());
    sectors.unite(SurfaceMesh::prev(Corner(c)).index(), SurfaceMesh::next(opposite).index());
  }
  std::vector<std::uint32_t> sector(corner_slots, 0);
  std::vector<Vector3> sector_sum(corner_slots);
  std::vector<double> sector_weight(corner_slots, 0.0);
  for (std::uint32_t c = 0; c < corner_slots; ++c) {
    const TriangleId t = SurfaceMesh::triangle_of(Corner(c));
    if (!m.is_triangle_alive(t)) continue;
    sector[c] = sectors.find(c);
    const Vector3& at = m.position(m.vertex(Corner(c)));
    const Vector3& to_next = m.position(m.vertex(SurfaceMesh::next(Corner(c))));
    const Vector3& to_prev = m.position(m.vertex(SurfaceMesh::prev(Corner(c))));
    double weight;
    if (options.normal_weights == VertexNormalWeights::kAngle) {
      weight = corner_angle(at, to_next, to_prev);
    } else {
      // Max 1999: sin(angle) / (|e1|·|e2|) = |e1 × e2| / (|e1|²·|e2|²).
      const Vector3 e1 = to_next - at, e2 = to_prev - at;
      weight = norm(cross(e1, e2)) / (squared_norm(e1) * squared_norm(e2));
    }
    sector_sum[sector[c]] += weight * triangle_normals[t.index()];
    sector_weight[sector[c]] += weight;
  }

  // ----- vertex → corners (every fan, so non-manifold vertices are handled) ------------------
  data->vertex_corner_offsets.assign(vertex_slots + 1, 0);
  for (std::uint32_t c = 0; c < corner_slots; ++c)
    if (m.is_triangle_alive(SurfaceMesh::triangle_of(Corner(c)))) ++data->vertex_corner_offsets[m.vertex(Corner(c)).index() + 1];
  for (std::uint32_t v = 0; v < vertex_slots; ++v) data->vertex_corner_offsets[v + 1] += data->vertex_corner_offsets[v];
  data->vertex_corners.resize(data->vertex_corner_offsets.back());
  {
    std::vector<std::uint32_t> fill(data->vertex_corner_offsets.begin(), data->vertex_corner_offsets.end() - 1);
    for (std::uint32_t c = 0; c < corner_slots; ++c)
      if (m.is_triangle_alive(SurfaceMesh::triangle_of(Corner(c)))) data->vertex_corners[fill[m.vertex(Corner(c)).index()]++] = c;
  }

  // ----- corner normals: the sector's, or the given one at a single-sector vertex -------------
  data->corner_normals.assign(corner_slots, Vector3{});
  // Generation marks (MMG's base++) for the neighbourhood gathering of the quadric fit.
  std::vector<std::uint32_t> triangle_mark(triangle_slots, 0), vertex_mark(vertex_slots, 0);
  std::uint32_t generation = 0;
  std::vector<std::uint32_t> neighbourhood_triangles;
  std::vector<Vector3> neighbourhood_points;
  for (std::uint32_t v = 0; v < vertex_slots; ++v) {
    const std::uint32_t begin = data->vertex_corner_offsets[v], end = data->vertex_corner_offsets[v + 1];
    if (begin == end) continue;
    // Sectors whose normals are nearly parallel become one: no ridge direction can be taken
    // between them, and one shared normal keeps the support G1 across their (weak) ridge edge here.
    for (std::uint32_t i = begin; i < end; ++i) {
      for (std::uint32_t j = i + 1; j < end; ++j) {
        const std::uint32_t keep = sector[data->vertex_corners[i]], merge = sector[data->vertex_corners[j]];
        if (keep == merge) continue;
        const Vector3 a = normalized(sector_sum[keep]), b = normalized(sector_sum[merge]);
        if (!(dot(a, b) > 0.0 && norm(cross(a, b)) < kParallelNormalsSine)) continue;
        sector_sum[keep] += sector_sum[merge];
        sector_weight[keep] += sector_weight[merge];
        for (std::uint32_t k = begin; k < end; ++k)
          if (sector[data->vertex_corners[k]] == merge) sector[data->vertex_corners[k]] = keep;
      }
    }
    const std::uint32_t first_sector = sector[data->vertex_corners[begin]];
    bool single_sector = true;
    for (std::uint32_t i = begin; i < end; ++i) single_sector = single_sector && sector[data->vertex_corners[i]] == first_sector;
    if (!single_sector) ++report.split_vertex_count;
    for (std::uint32_t i = begin; i < end; ++i) {
      const std::uint32_t c = data->vertex_corners[i];
      const Vector3 sum = sector_sum[sector[c]];
      const double length = norm(sum);
      // Unit normals with positive weights: a sum a millionth of the total weight means the fan
      // folds back on itself and its mean direction is noise.
      if (!(length > 1e-6 * sector_weight[sector[c]]))
        throw Error("geometric support: the triangle normals around vertex " + std::to_string(v) +
                    " cancel out (a folded fan); no normal can be taken there");
      data->corner_normals[c] = sum / length;
    }
    if (single_sector && options.vertex_normals.empty() && options.fit_quadric_normals) {
      // Neighbourhood: the fan and two layers of triangles beyond it, never across a ridge or a
      // boundary, so the fit sees one smooth sheet.
      ++generation;
      neighbourhood_triangles.clear();
      neighbourhood_points.clear();
      for (std::uint32_t i = begin; i < end; ++i) {
        const std::uint32_t t = data->vertex_corners[i] / 3;
        if (triangle_mark[t] != generation) {
          triangle_mark[t] = generation;
          neighbourhood_triangles.push_back(t);
        }
      }
      std::size_t layer_begin = 0;
      for (int layer = 0; layer < kFitLayers; ++layer) {
        const std::size_t layer_end = neighbourhood_triangles.size();
        for (std::size_t i = layer_begin; i < layer_end; ++i) {
          for (int slot = 0; slot < 3; ++slot) {
            const Corner c(3 * neighbourhood_triangles[i] + static_cast<std::uint32_t>(slot));
            const Corner across = m.opposite(c);
            if (!across.valid() || (m.edge_tags(c) & kEdgeRidge)) continue;
            const std::uint32_t t = across.index() / 3;
            if (triangle_mark[t] == generation) continue;
            triangle_mark[t] = generation;
            neighbourhood_triangles.push_back(t);
          }
        }
        layer_begin = layer_end;
      }
      vertex_mark[v] = generation;
      for (std::uint32_t t : neighbourhood_triangles)
        for (std::uint32_t corner_vertex : m.triangle(TriangleId(t)))
          if (vertex_mark[corner_vertex] != generation) {
            vertex_mark[corner_vertex] = generation;
            neighbourhood_points.push_back(m.position(VertexId(corner_vertex)));
          }
      const Vector3 fitted = fitted_normal(m.position(VertexId(v)), data->corner_normals[data->vertex_corners[begin]],
                                           neighbourhood_points);
      for (std::uint32_t i = begin; i < end; ++i) data->corner_normals[data->vertex_corners[i]] = fitted;
    }
    if (single_sector && !options.vertex_normals.empty()) {
      const Vector3& given = options.vertex_normals[v];
      const double length = norm(given);
      if (!is_finite(given) || !(length > 0.0))
        throw Error("geometric support: the given normal of vertex " + std::to_string(v) + " " + format_vector(given) +
                    " is zero or not finite");
      const Vector3 unit = given / length;
      if (!(dot(unit, data->corner_normals[data->vertex_corners[begin]]) > 0.0))
        throw Error("geometric support: the given normal of vertex " + std::to_string(v) + " " + format_vector(given) +
                    " points more than 90 degrees away from its triangles' normal");
      for (std::uint32_t i = begin; i < end; ++i) data->corner_normals[data->vertex_corners[i]] = unit;
      ++report.given_normal_count;
    }
  }

  // ----- edge curves, computed once per edge and copied reversed to the other side ------------
  data->curve.assign(corner_slots, {});
  for (std::uint32_t c = 0; c < corner_slots; ++c) {
    if (!m.is_triangle_alive(SurfaceMesh::triangle_of(Corner(c)))) continue;
    const Corner opposite = m.opposite(Corner(c));
    if (opposite.valid() && opposite.index() < c) {
      data->curve[c] = {data->curve[opposite.index()][1], data->curve[opposite.index()][0]};
      continue;
    }
    const std::uint32_t corner_a = SurfaceMesh::next(Corner(c)).index(), corner_b = SurfaceMesh::prev(Corner(c)).index();
    const Vector3& pa = m.position(m.vertex(Corner(corner_a)));
    const Vector3& pb = m.position(m.vertex(Corner(corner_b)));
    const Vector3 chord = pb - pa;
    const double chord_length = norm(chord);
    // Across the edge, a sits at prev(opposite) and b at next(opposite).
    const std::uint32_t across_a = opposite.valid() ? SurfaceMesh::prev(opposite).index() : corner_a;
    const std::uint32_t across_b = opposite.valid() ? SurfaceMesh::next(opposite).index() : corner_b;
    const CurveEnd end_a = curve_end(chord, chord_length, data->corner_normals[corner_a], data->corner_normals[across_a],
                                     sector[corner_a] == sector[across_a]);
    const CurveEnd end_b = curve_end(-chord, chord_length, data->corner_normals[corner_b], data->corner_normals[across_b],
                                     sector[corner_b] == sector[across_b]);
    report.straight_tangent_fallback_count += (end_a.fallback ? 1 : 0) + (end_b.fallback ? 1 : 0);
    if (opposite.valid() && (sector[corner_a] != sector[across_a] || sector[corner_b] != sector[across_b]))
      ++report.crease_edge_count;
    data->curve[c] = {pa + end_a.length * end_a.tangent, pb + end_b.length * end_b.tangent};
  }

  // ----- patches -----------------------------------------------------------------------------
  data->patches.assign(triangle_slots, {});
  for (std::uint32_t t = 0; t < triangle_slots; ++t) {
    if (!m.is_triangle_alive(TriangleId(t))) continue;
    ++report.triangle_count;
    GregoryPatch& patch = data->patches[t];
    std::array<Vector3, 3> normals;
    std::array<std::array<Vector3, 2>, 3> inner;
    for (int slot = 0; slot < 3; ++slot) {
      const std::uint32_t c = 3 * t + static_cast<std::uint32_t>(slot);
      patch.corner[slot] = m.position(m.vertex(Corner(c)));
      normals[slot] = data->corner_normals[c];
      inner[slot] = data->curve[c];
      if (!(dot(normals[slot], triangle_normals[t]) > 0.0)) ++report.folded_corner_count;
    }
    for (int s = 0; s < 3; ++s) {
      const Vector3& c0 = patch.corner[(s + 1) % 3];
      const Vector3& c3 = patch.corner[(s + 2) % 3];
      patch.edge[s] = {0.25 * c0 + 0.75 * inner[s][0], 0.5 * (inner[s][0] + inner[s][1]), 0.75 * inner[s][1] + 0.25 * c3};
    }
    for (int s = 0; s < 3; ++s) solve_edge_interior(patch, normals, inner, s);
  }

  build_triangle_hierarchy(*data);
  report.build_seconds = stopwatch.seconds();
  return GeometricSupport(std::move(data));
}

SupportPoint GeometricSupport::evaluate(TriangleId triangle, const std::array<double, 3>& barycentric) const {
  const Data& data = *data_;
  if (!triangle.valid() || triangle.index() >= data.mesh.triangle_slot_count() || !data.mesh.is_triangle_alive(triangle))
    throw Error("geometric support: triangle " + std::to_string(triangle.index()) + " is not a live triangle of the mesh");
  std::array<double, 3> lambda = barycentric;
  const double sum = lambda[0] + lambda[1] + lambda[2];
  const bool in_range = std::isfinite(sum) && std::abs(sum - 1.0) <= 1e-9 && lambda[0] >= -1e-9 && lambda[1] >= -1e-9 &&
                        lambda[2] >= -1e-9;
  if (!in_range)
    throw Error("geometric support: barycentric coordinates " + format_vector({lambda[0], lambda[1], lambda[2]}) +
                " on triangle " + std::to_string(triangle.index()) + " are not a point of the triangle");
  for (double& value : lambda) value = std::max(value, 0.0);
  const double clamped_sum = lambda[0] + lambda[1] + lambda[2];
  for (double& value : lambda) value /= clamped_sum;
  const GregoryPatch& patch = data.patches[triangle.index()];
  SupportPoint result;
  result.triangle = triangle;
  result.barycentric = lambda;
  for (int slot = 0; slot < 3; ++slot) {
    if (lambda[slot] == 1.0) {
      // At a vertex: its exact position and this side's normal (the patch's own limit).
      result.position = patch.corner[slot];
      result.normal = data.corner_normals[3 * triangle.index() + static_cast<std::uint32_t>(slot)];
      return result;
    }
  }
  const PatchSample sample = evaluate_patch(patch, lambda);
  result.position = sample.position;
  result.normal = normalized(cross(sample.du, sample.dv));
  if (result.normal == Vector3{}) {
    // A degenerate parametrisation (the patch folds to a line here): the blend of the corner
    // normals is the best available direction.
    for (int slot = 0; slot < 3; ++slot)
      result.normal += lambda[slot] * data.corner_normals[3 * triangle.index() + static_cast<std::uint32_t>(slot)];
    result.normal = normalized(result.normal);
  }
  return result;
}

EdgePoint GeometricSupport::edge_point(Corner c, double t) const {
  const Data& data = *data_;
  if (!c.valid() || c.index() >= 3 * data.mesh.triangle_slot_count() ||
      !data.mesh.is_triangle_alive(SurfaceMesh::triangle_of(c)))
    throw Error("geometric support: corner " + std::to_string(c.index()) + " is not a corner of a live triangle");
  if (!(t >= 0.0 && t <= 1.0))
    throw Error("geometric support: edge parameter " + std::to_string(t) + " on corner " + std::to_string(c.index()) +
                " is outside [0, 1]");
  const Vector3& pa = data.mesh.position(data.mesh.vertex(SurfaceMesh::next(c)));
  const Vector3& pb = data.mesh.position(data.mesh.vertex(SurfaceMesh::prev(c)));
  const auto& inner = data.curve[c.index()];
  EdgePoint result;
  result.position = cubic_point(pa, inner[0], inner[1], pb, t);
  result.tangent = normalized(cubic_derivative(pa, inner[0], inner[1], pb, t));
  auto side_normal = [&](Corner side, double along) {
    // On the edge opposite `side`: barycentric 0 at its slot, (1 − along, along) at next, prev.
    std::array<double, 3> lambda{};
    const int slot = static_cast<int>(side.index() % 3);
    lambda[(slot + 1) % 3] = 1.0 - along;
    lambda[(slot + 2) % 3] = along;
    return evaluate(SurfaceMesh::triangle_of(side), lambda).normal;
  };
  result.normal = side_normal(c, t);
  const Corner opposite = data.mesh.opposite(c);
  result.opposite_normal = opposite.valid() ? side_normal(opposite, 1.0 - t) : result.normal;
  return result;
}

Vector3 GeometricSupport::corner_normal(Corner c) const {
  if (!c.valid() || c.index() >= data_->corner_normals.size())
    throw Error("geometric support: corner " + std::to_string(c.index()) + " is out of range");
  return data_->corner_normals[c.index()];
}

const SurfaceMesh& GeometricSupport::mesh() const { return data_->mesh; }
const SupportReport& GeometricSupport::report() const { return data_->report; }

}  // namespace anatomesh
