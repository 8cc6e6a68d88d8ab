// Taubin lambda|mu smoothing over first-ring neighbourhoods stored as compressed rows.
#include "anatomesh/smoothing/taubin_smoothing.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "anatomesh/core/error.h"
#include "anatomesh/core/timer.h"
#include "anatomesh/core/triangle_geometry.h"
#include "anatomesh/core/triangle_grid.h"
#include "anatomesh/verification/quality.h"
#include "anatomesh/verification/self_intersection.h"

namespace anatomesh {
namespace {

// First rings as compressed rows: neighbours of v are neighbour[start[v] .. start[v+1]).
struct Rings {
  std::vector<std::uint32_t> start;
  std::vector<std::uint32_t> neighbour;
};

Rings build_rings(const SurfaceMesh& mesh) {
  Rings rings;
  const std::uint32_t vertex_slots = mesh.vertex_slot_count();
  rings.start.assign(vertex_slots + 1, 0);
  rings.neighbour.reserve(3 * static_cast<std::size_t>(mesh.triangle_count()) + 64);
  for (std::uint32_t v = 0; v < vertex_slots; ++v) {
    rings.start[v] = static_cast<std::uint32_t>(rings.neighbour.size());
    const VertexId vertex(v);
    if (!mesh.is_vertex_alive(vertex)) continue;
    mesh.for_each_corner_around(vertex, [&](Corner c) { rings.neighbour.push_back(mesh.vertex(SurfaceMesh::next(c)).index()); });
    if (mesh.is_boundary_vertex(vertex)) {
      rings.neighbour.push_back(mesh.vertex(SurfaceMesh::prev(mesh.vertex_corner(vertex))).index());
    }
  }
  rings.start[vertex_slots] = static_cast<std::uint32_t>(rings.neighbour.size());
  return rings;
}

enum class Motion : std::uint8_t { kFree, kFixed, kAlongLine };

struct VertexMotion {
  std::vector<Motion> motion;
  std::vector<std::array<std::uint32_t, 2>> line_ends;  // for kAlongLine: the two line neighbours
};

// Free vertices follow the Laplacian; vertices on exactly one feature line (a ridge, or a
// boundary / label interface the options let move) slide along it; corners, required,
// non-manifold vertices, line ends and junctions stay.
VertexMotion classify_vertices(const SurfaceMesh& mesh, const SmoothingOptions& options) {
  VertexMotion result;
  const std::uint32_t vertex_slots = mesh.vertex_slot_count();
  result.motion.assign(vertex_slots, Motion::kFree);
  result.line_ends.assign(vertex_slots, {0, 0});
  std::vector<std::uint8_t> line_count(vertex_slots, 0);
  std::vector<std::uint8_t> kept(vertex_slots, 0);
  for (std::uint32_t c = 0; c < 3 * mesh.triangle_slot_count(); ++c) {
    const Corner corner(c);
    const TriangleId t = SurfaceMesh::triangle_of(corner);
    if (!mesh.is_triangle_alive(t)) continue;
    const Corner o = mesh.opposite(corner);
    if (o.valid() && o.index() < c) continue;  // each edge once
    const std::uint8_t tags = mesh.edge_tags(corner);
    const bool boundary = !o.valid();
    const bool interface = !boundary && mesh.label(SurfaceMesh::triangle_of(o)) != mesh.label(t);
    const std::uint32_t a = mesh.vertex(SurfaceMesh::next(corner)).index();
    const std::uint32_t b = mesh.vertex(SurfaceMesh::prev(corner)).index();
    if ((boundary && options.keep_boundaries) || (interface && options.keep_label_interfaces)) {
      kept[a] = kept[b] = 1;
      continue;
    }
    if (!(boundary || interface || (tags & (kEdgeRidge | kEdgeRequired)))) continue;
    for (auto [v, w] : {std::pair{a, b}, std::pair{b, a}}) {
      if (line_count[v] < 2) result.line_ends[v][line_count[v]] = w;
      if (line_count[v] < 255) ++line_count[v];
    }
  }
  const std::uint8_t fixing_tags = kVertexCorner | kVertexRequired | kVertexNonManifold;
  for (std::uint32_t v = 0; v < vertex_slots; ++v) {
    const VertexId vertex(v);
    if (!mesh.is_vertex_alive(vertex) || kept[v] || (mesh.vertex_tags(vertex) & fixing_tags)) {
      result.motion[v] = Motion::kFixed;
    } else if (line_count[v] == 2) {
      result.motion[v] = Motion::kAlongLine;
    } else if (line_count[v] != 0) {
      result.motion[v] = Motion::kFixed;  // the end of a line, or where lines meet
    }
  }
  return result;
}

// One Laplacian step x ← x + factor · Σ w_ij (x_j − x_i) with normalised weights; on a line the
// step uses the two line neighbours and is projected on the line's direction.
void laplacian_step(const Rings& rings, const VertexMotion& motion, SmoothingWeighting weighting, double factor,
                    const std::vector<Vector3>& from, std::vector<Vector3>& to) {
  const std::size_t vertex_slots = motion.motion.size();
  auto weight_of = [weighting](const Vector3& difference) {
    if (weighting == SmoothingWeighting::kUniform) return 1.0;
    const double length = norm(difference);
    return length > 0.0 ? 1.0 / length : 0.0;
  };
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertex_slots, 4096), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t v = range.begin(); v != range.end(); ++v) {
      const Vector3& x = from[v];
      switch (motion.motion[v]) {
        case Motion::kFixed:
          to[v] = x;
          break;
        case Motion::kAlongLine: {
          const Vector3& p0 = from[motion.line_ends[v][0]];
          const Vector3& p1 = from[motion.line_ends[v][1]];
          const double w0 = weight_of(p0 - x), w1 = weight_of(p1 - x);
          const Vector3 step = w0 + w1 > 0.0 ? (w0 * (p0 - x) + w1 * (p1 - x)) / (w0 + w1) : Vector3{};
          const Vector3 tangent = normalized(p1 - p0);
          to[v] = x + (factor * dot(step, tangent)) * tangent;
          break;
        }
        case Motion::kFree: {
          Vector3 sum;
          double weight_sum = 0.0;
          for (std::uint32_t k = rings.start[v]; k < rings.start[v + 1]; ++k) {
            const Vector3 difference = from[rings.neighbour[k]] - x;
            const double weight = weight_of(difference);
            sum += weight * difference;
            weight_sum += weight;
          }
          to[v] = weight_sum > 0.0 ? x + (factor / weight_sum) * sum : x;
          break;
        }
      }
    }
  });
}

// The distance along the ray origin + t·direction (t > 0) to triangle abc, or infinity when the
// ray misses it (Möller and Trumbore's test; a ray in the triangle's plane misses). The
// barycentric bounds have a slack of 1e-9: a ray through a vertex or along an edge of the far
// side (an icosahedron's vertex normal passes through the opposite vertex; on voxel surfaces
// rays meet grid vertices) rounds outside every triangle there, and the vertex went unbounded.
double ray_hit(const Vector3& origin, const Vector3& direction, const Vector3& a, const Vector3& b, const Vector3& c) {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  constexpr double kSlack = 1e-9;
  const Vector3 edge1 = b - a, edge2 = c - a;
  const Vector3 p = cross(direction, edge2);
  const double determinant = dot(edge1, p);
  if (!(std::abs(determinant) > 1e-300)) return kInfinity;
  const double inverse = 1.0 / determinant;
  const Vector3 to_origin = origin - a;
  const double u = dot(to_origin, p) * inverse;
  if (u < -kSlack || u > 1.0 + kSlack) return kInfinity;
  const Vector3 q = cross(to_origin, edge1);
  const double v = dot(direction, q) * inverse;
  if (v < -kSlack || u + v > 1.0 + kSlack) return kInfinity;
  const double t = dot(edge2, q) * inverse;
  return t > 0.0 ? t : kInfinity;
}

// A vertex that SmoothingOptions::min_thickness_fraction bounds: its unit outward normal at the
// input position and the farthest it may move inward along it. Only vertices whose far side was
// found within the search distance get one (1.5% of the frog's, all labels), so the bound is
// applied to them alone after each λ|μ pair and in the tangential sweeps.
constexpr std::uint32_t kNoLimit = 0xffffffffu;

struct ThicknessLimit {
  std::uint32_t vertex;
  Vector3 outward;
  double max_inward;
  bool along_line;    // slides along a feature line: held back along its own path, not the normal
  bool held = false;  // the bound has moved it back at least once
};

// The bound's correction of a vertex at `position` that started at `original`: none within the
// limit. A free vertex loses only the excess along the input normal (its motion in the tangent
// plane is kept); a line vertex gives back the fraction of its displacement that keeps it within
// the limit, which leaves it on the path it slid along.
bool hold_within(const ThicknessLimit& limit, const Vector3& original, Vector3& position) {
  const double inward = -dot(position - original, limit.outward);
  if (!(inward > limit.max_inward)) return false;
  if (limit.along_line) {
    position = original + (limit.max_inward / inward) * (position - original);
  } else {
    position += (inward - limit.max_inward) * limit.outward;
  }
  return true;
}

std::vector<ThicknessLimit> measure_thickness_limits(const SurfaceMesh& mesh, const VertexMotion& motion, double fraction) {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  const std::uint32_t vertex_slots = mesh.vertex_slot_count();
  std::vector<Vector3> outward(vertex_slots, Vector3{});
  double edge_length_sum = 0.0;
  std::size_t edge_count = 0;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    const auto v = mesh.triangle(TriangleId(t));
    const Vector3 &a = mesh.position(VertexId(v[0])), &b = mesh.position(VertexId(v[1])), &c = mesh.position(VertexId(v[2]));
    const Vector3 area_normal = cross(b - a, c - a);  // twice the area, so the sum is area-weighted
    for (std::uint32_t w : v) outward[w] += area_normal;
    edge_length_sum += distance(a, b) + distance(b, c) + distance(c, a);
    edge_count += 3;
  }
  const double mean_edge = edge_count > 0 ? edge_length_sum / static_cast<double>(edge_count) : 0.0;
  if (!(mean_edge > 0.0)) return {};
  // Eight mean edge lengths: the filter moves a vertex of a marching-cubes surface by about one
  // voxel at most (1.23 mm on the frog's label 13, 1 mm voxels), so with the default fraction the
  // bound can only hold a vertex whose thickness is below four times that.
  const double search = 8.0 * mean_edge;
  const double cell = 2.0 * mean_edge;
  TriangleGrid grid(cell, mesh.triangle_slot_count());
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    const auto v = mesh.triangle(TriangleId(t));
    grid.insert(t, mesh.position(VertexId(v[0])), mesh.position(VertexId(v[1])), mesh.position(VertexId(v[2])));
  }
  // The thickness behind each free vertex, infinity where no far side is found. The grid is only
  // read from here on: the queries run in parallel.
  std::vector<double> thickness(vertex_slots, kInfinity);
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, vertex_slots, 1024), [&](const tbb::blocked_range<std::uint32_t>& range) {
    for (std::uint32_t v = range.begin(); v != range.end(); ++v) {
      const double length = norm(outward[v]);
      if (motion.motion[v] == Motion::kFixed || !(length > 0.0)) continue;
      outward[v] = outward[v] / length;
      const Vector3 origin = mesh.position(VertexId(v));
      const Vector3 inward = -outward[v];
      double nearest = kInfinity;
      // Along the ray a cell at a time, nearest first: the first stretch with a hit ends the search.
      for (double start = 0.0; start < search && !(nearest <= start); start += cell) {
        const double end = std::min(start + cell, search);
        const Vector3 from = origin + start * inward, to = origin + end * inward;
        grid.for_each_near(component_min(from, to), component_max(from, to), [&](std::uint32_t t) {
          const auto w = mesh.triangle(TriangleId(t));
          if (w[0] == v || w[1] == v || w[2] == v) return;
          nearest = std::min(nearest, ray_hit(origin, inward, mesh.position(VertexId(w[0])), mesh.position(VertexId(w[1])),
                                              mesh.position(VertexId(w[2]))));
        });
      }
      if (nearest <= search) thickness[v] = nearest;
    }
  });
  const double kept_side = 0.5 * (1.0 - fraction);
  std::vector<ThicknessLimit> limits;
  for (std::uint32_t v = 0; v < vertex_slots; ++v) {
    if (thickness[v] < kInfinity) limits.push_back({v, outward[v], kept_side * thickness[v], motion.motion[v] == Motion::kAlongLine});
  }
  return limits;
}

// Puts each bounded vertex that has moved inward farther than its limit back onto it.
void hold_thickness(std::vector<ThicknessLimit>& limits, const std::vector<Vector3>& original, std::vector<Vector3>& positions) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, limits.size(), 1024), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      ThicknessLimit& limit = limits[i];
      if (hold_within(limit, original[limit.vertex], positions[limit.vertex])) limit.held = true;
    }
  });
}

// One sweep of tangential relaxation, vertex after vertex (each move sees the ones before it, so
// the guard below holds for the result): a free vertex moves `factor` of the way toward the
// centroid of its ring within its tangent plane, when that raises the worst quality of its
// triangles and turns none of their normals by more than 30°. Moving within the tangent plane
// keeps the surface where it is to first order, but on a curved thin part many sweeps added up
// to an inward motion past the thickness bound (the MNI brain: a vertex 1.05 of its thickness in,
// measured by the independent check), so a bounded vertex's target is held within its limit
// before the guard judges it (`limit_of`: each vertex's entry in `limits`, kNone for none).
// Returns the number of vertices moved.
std::size_t tangential_sweep(const SurfaceMesh& mesh, const Rings& rings, const VertexMotion& motion, double factor,
                             const std::vector<Vector3>& original, std::vector<ThicknessLimit>& limits,
                             const std::vector<std::uint32_t>& limit_of, std::vector<Vector3>& positions,
                             std::vector<std::uint32_t>& fan) {
  constexpr double kCosMaximumTurn = 0.8660254037844386;  // cos 30°
  std::size_t moved = 0;
  for (std::uint32_t v = 0; v < positions.size(); ++v) {
    if (motion.motion[v] != Motion::kFree || rings.start[v + 1] == rings.start[v]) continue;
    fan.clear();
    mesh.for_each_corner_around(VertexId(v), [&](Corner c) { fan.push_back(SurfaceMesh::triangle_of(c).index()); });
    Vector3 normal, centroid;
    double old_min = 1.0;
    for (std::uint32_t t : fan) {
      const auto tri = mesh.triangle(TriangleId(t));
      normal += cross(positions[tri[1]] - positions[tri[0]], positions[tri[2]] - positions[tri[0]]);
      old_min = std::min(old_min, triangle_quality(positions[tri[0]], positions[tri[1]], positions[tri[2]]));
    }
    normal = normalized(normal);
    for (std::uint32_t k = rings.start[v]; k < rings.start[v + 1]; ++k) centroid += positions[rings.neighbour[k]];
    centroid = centroid / static_cast<double>(rings.start[v + 1] - rings.start[v]);
    const Vector3 step = centroid - positions[v];
    Vector3 target = positions[v] + factor * (step - dot(step, normal) * normal);
    const bool held = limit_of[v] != kNoLimit && hold_within(limits[limit_of[v]], original[v], target);
    double new_min = 1.0;
    bool turned = false;
    for (std::uint32_t t : fan) {
      const auto tri = mesh.triangle(TriangleId(t));
      std::array<Vector3, 3> p = {positions[tri[0]], positions[tri[1]], positions[tri[2]]};
      const Vector3 before = cross(p[1] - p[0], p[2] - p[0]);
      for (int i = 0; i < 3; ++i) {
        if (tri[i] == v) p[i] = target;
      }
      const Vector3 after = cross(p[1] - p[0], p[2] - p[0]);
      new_min = std::min(new_min, triangle_quality(p[0], p[1], p[2]));
      turned = turned || !(dot(before, after) > kCosMaximumTurn * norm(before) * norm(after));
    }
    if (turned || !(new_min > old_min)) continue;
    positions[v] = target;
    if (held) limits[limit_of[v]].held = true;
    ++moved;
  }
  return moved;
}

}  // namespace

double enclosed_volume(const SurfaceMesh& mesh) {
  double six_volume = 0.0;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    const TriangleId triangle(t);
    if (!mesh.is_triangle_alive(triangle)) continue;
    const auto v = mesh.triangle(triangle);
    six_volume += dot(mesh.position(VertexId(v[0])), cross(mesh.position(VertexId(v[1])), mesh.position(VertexId(v[2]))));
  }
  return six_volume / 6.0;
}

double mean_dihedral_deviation_deg(const SurfaceMesh& mesh) {
  double angle_sum = 0.0;
  std::size_t edge_count = 0;
  for (std::uint32_t c = 0; c < 3 * mesh.triangle_slot_count(); ++c) {
    const Corner corner(c);
    const Corner o = mesh.opposite(corner);
    if (!o.valid() || o.index() < c || !mesh.is_triangle_alive(SurfaceMesh::triangle_of(corner))) continue;
    const Vector3 n0 = normalized(mesh.triangle_normal_unnormalized(SurfaceMesh::triangle_of(corner)));
    const Vector3 n1 = normalized(mesh.triangle_normal_unnormalized(SurfaceMesh::triangle_of(o)));
    const double angle = std::acos(std::clamp(dot(n0, n1), -1.0, 1.0));
    angle_sum += angle * angle;
    ++edge_count;
  }
  return edge_count ? std::sqrt(angle_sum / edge_count) * 180.0 / std::acos(-1.0) : 0.0;
}

namespace {

// Takes back part of the smoothing where the smoothed surface crosses itself: each vertex of a
// crossing triangle keeps half of its displacement, then a quarter, an eighth, then none; a vertex
// already back at its input position that still crosses passes the step on to its ring. Halving
// first matters: a vertex put straight back leaves a patch of raw voxel staircase in a smoothed
// surface, whose folds of a hundredth of a voxel are ridges and slivers to every later stage (the
// MNI brain's sulci, 50 iterations: put straight back, 22 vertices, and 18 triangles of the
// geometric mesh at 0.1% below quality 0.1, the worst, 0.024, on raw voxel-edge positions; halved,
// 6 vertices and 8 triangles; steps of 3/4 gave 7 triangles for 60% more time).
// Stops when a round has nothing left to take back (what still crosses crossed in the input).
// Returns the number of vertices that gave back any of their displacement.
std::size_t revert_crossings(SurfaceMesh& mesh, const Rings& rings, const std::vector<Vector3>& original, std::size_t& remaining) {
  const std::vector<Vector3> smoothed(mesh.positions().begin(), mesh.positions().end());
  // Displacement kept, in sixteenths of the smoothing's: 16 → 8 → 4 → 2 → 0.
  std::vector<std::uint8_t> kept(original.size(), 16);
  for (int round = 0; round < 256; ++round) {
    const SelfIntersectionReport crossings = find_self_intersections(mesh, std::numeric_limits<std::size_t>::max());
    remaining = crossings.intersecting_pair_count;
    if (remaining == 0) break;
    std::vector<std::uint32_t> to_reduce;
    for (const auto& [first, second] : crossings.pairs) {
      for (std::uint32_t t : {first, second}) {
        for (std::uint32_t v : mesh.triangle(TriangleId(t))) {
          if (kept[v] > 0) {
            to_reduce.push_back(v);
          } else {
            // Already back and still crossing: its smoothed neighbours are the cause.
            for (std::uint32_t i = rings.start[v]; i < rings.start[v + 1]; ++i) {
              if (kept[rings.neighbour[i]] > 0) to_reduce.push_back(rings.neighbour[i]);
            }
          }
        }
      }
    }
    std::sort(to_reduce.begin(), to_reduce.end());
    to_reduce.erase(std::unique(to_reduce.begin(), to_reduce.end()), to_reduce.end());
    if (to_reduce.empty()) break;
    for (std::uint32_t v : to_reduce) {
      kept[v] = kept[v] > 2 ? static_cast<std::uint8_t>(kept[v] / 2) : 0;
      mesh.set_position(VertexId(v), original[v] + (static_cast<double>(kept[v]) / 16.0) * (smoothed[v] - original[v]));
    }
  }
  return static_cast<std::size_t>(std::count_if(kept.begin(), kept.end(), [](std::uint8_t k) { return k < 16; }));
}

}  // namespace

SmoothingReport smooth_taubin(SurfaceMesh& mesh, const SmoothingOptions& options, const Logger& logger) {
  if (options.iterations < 0) throw Error("smooth: iterations must be >= 0, got " + std::to_string(options.iterations));
  if (options.tangential_iterations < 0 || options.tangential_iterations > 1000) {
    throw Error("smooth: tangential_iterations must be in [0, 1000], got " + std::to_string(options.tangential_iterations));
  }
  if (!(options.min_thickness_fraction >= 0.0 && options.min_thickness_fraction <= 0.9)) {
    throw Error("smooth: min_thickness_fraction must be in [0, 0.9] (0: no bound), got " + std::to_string(options.min_thickness_fraction));
  }
  if (!(options.lambda > 0.0 && options.lambda < 1.0)) {
    throw Error("smooth: lambda must be in (0, 1), got " + std::to_string(options.lambda));
  }
  if (!(options.mu < -options.lambda && options.mu > -1.0)) {
    throw Error("smooth: mu must satisfy -1 < mu < -lambda (Taubin's non-shrinking condition), got mu = " +
                std::to_string(options.mu) + " with lambda = " + std::to_string(options.lambda));
  }
  const Stopwatch stopwatch;
  SmoothingReport report;
  report.iterations = options.iterations;
  report.volume_before_mm3 = enclosed_volume(mesh);
  report.roughness_before_deg = mean_dihedral_deviation_deg(mesh);
  report.min_quality_before = measure_triangle_quality(mesh).min_quality;

  const Rings rings = build_rings(mesh);
  const VertexMotion motion = classify_vertices(mesh, options);
  for (std::uint32_t v = 0; v < motion.motion.size(); ++v) {
    if (!mesh.is_vertex_alive(VertexId(v))) continue;
    switch (motion.motion[v]) {
      case Motion::kFixed: ++report.fixed_vertex_count; break;
      case Motion::kAlongLine: ++report.line_vertex_count; break;
      case Motion::kFree: ++report.moved_vertex_count; break;
    }
  }
  std::vector<Vector3> current(mesh.positions().begin(), mesh.positions().end());
  const std::vector<Vector3> original = current;
  std::vector<Vector3> scratch(current.size());
  std::vector<ThicknessLimit> thickness_limits;
  if (options.min_thickness_fraction > 0.0 && (options.iterations > 0 || options.tangential_iterations > 0)) {
    thickness_limits = measure_thickness_limits(mesh, motion, options.min_thickness_fraction);
  }
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    laplacian_step(rings, motion, options.weighting, options.lambda, current, scratch);
    laplacian_step(rings, motion, options.weighting, options.mu, scratch, current);
    hold_thickness(thickness_limits, original, current);
  }
  {
    std::vector<std::uint32_t> fan;
    std::vector<std::uint32_t> limit_of(options.tangential_iterations > 0 ? current.size() : 0, kNoLimit);
    for (std::uint32_t i = 0; i < thickness_limits.size() && !limit_of.empty(); ++i) limit_of[thickness_limits[i].vertex] = i;
    for (int sweep = 0; sweep < options.tangential_iterations; ++sweep) {
      const std::size_t moved = tangential_sweep(mesh, rings, motion, 0.5, original, thickness_limits, limit_of, current, fan);
      report.tangential_move_count += moved;
      if (moved == 0) break;
    }
  }
  report.thickness_held_vertex_count = static_cast<std::size_t>(
      std::count_if(thickness_limits.begin(), thickness_limits.end(), [](const ThicknessLimit& limit) { return limit.held; }));
  for (std::uint32_t v = 0; v < current.size(); ++v) {
    if (mesh.is_vertex_alive(VertexId(v))) mesh.set_position(VertexId(v), current[v]);
  }
  if (options.prevent_self_intersections) {
    report.reverted_vertex_count = revert_crossings(mesh, rings, original, report.self_intersecting_pairs_after);
    if (report.reverted_vertex_count > 0) {
      logger.info("smooth: put " + std::to_string(report.reverted_vertex_count) +
                  " vertices back to their input positions where the smoothed surface crossed itself");
    }
  }
  // Displacements of the final positions, after any vertex went back.
  double displacement_sum = 0.0;
  for (std::uint32_t v = 0; v < current.size(); ++v) {
    if (!mesh.is_vertex_alive(VertexId(v))) continue;
    const double moved = distance(mesh.position(VertexId(v)), original[v]);
    report.max_displacement_mm = std::max(report.max_displacement_mm, moved);
    displacement_sum += moved;
  }
  if (mesh.vertex_count() > 0) report.mean_displacement_mm = displacement_sum / mesh.vertex_count();
  report.volume_after_mm3 = enclosed_volume(mesh);
  if (report.volume_before_mm3 != 0.0) {
    report.volume_change_percent = 100.0 * (report.volume_after_mm3 - report.volume_before_mm3) / std::abs(report.volume_before_mm3);
  }
  report.roughness_after_deg = mean_dihedral_deviation_deg(mesh);
  report.min_quality_after = measure_triangle_quality(mesh).min_quality;
  report.seconds = stopwatch.seconds();
  logger.info("smooth: " + std::to_string(options.iterations) + " lambda|mu iterations, volume change " +
              std::to_string(report.volume_change_percent) + " %");
  // The filter keeps the volume of shapes many edges across (marching-cubes organs: below 0.2%);
  // a mesh whose features are a few edges across is all high frequency to it (a cube of 12
  // triangles lost 80%).
  if (std::abs(report.volume_change_percent) > 1.0) {
    logger.warning("smooth: the enclosed volume changed by " + std::to_string(report.volume_change_percent) +
                   " %: the mesh is coarse for the filter, which keeps the volume of shapes many edges across (fewer "
                   "iterations, or a finer surface)");
  }
  return report;
}

}  // namespace anatomesh
