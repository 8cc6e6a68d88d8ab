// Principal curvatures by a least-squares osculating jet z = f + d·x + e·y + a·x² + b·xy + c·y² in
// the tangent frame of each vertex (or each side of a ridge vertex), over a ring neighbourhood
// that never crosses a ridge edge (Cazals & Pouget 2005, with the normal refit of Goldfeather &
// Interrante 2004). Curvatures and directions come from the shape operator I⁻¹·II of the jet.
#include "anatomesh/metric/curvature.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "anatomesh/core/timer.h"

namespace anatomesh {
namespace {

// Crossing from corner c to the next corner clockwise around vertex(c) crosses the edge opposite
// prev(c); counter-clockwise crosses the edge opposite next(c).
Corner clockwise(const SurfaceMesh& mesh, Corner c) {
  const Corner across = mesh.opposite(SurfaceMesh::prev(c));
  return across.valid() ? SurfaceMesh::prev(across) : Corner::invalid();
}
Corner counter_clockwise(const SurfaceMesh& mesh, Corner c) {
  const Corner across = mesh.opposite(SurfaceMesh::next(c));
  return across.valid() ? SurfaceMesh::next(across) : Corner::invalid();
}
bool is_ridge(const SurfaceMesh& mesh, Corner facing) { return (mesh.edge_tags(facing) & kEdgeRidge) != 0; }

// Scratch space of one thread: generation marks instead of flags that need clearing (MMG's base++).
struct Workspace {
  std::vector<std::uint32_t> triangle_mark;
  std::vector<std::uint32_t> vertex_mark;
  std::uint32_t generation = 0;
  std::vector<Corner> fan;
  std::vector<std::uint8_t> fan_side;
  std::vector<std::uint32_t> frontier, next_frontier, triangles;
  std::vector<Vector3> points;

  void prepare(const SurfaceMesh& mesh) {
    if (triangle_mark.size() != mesh.triangle_slot_count()) triangle_mark.assign(mesh.triangle_slot_count(), 0);
    if (vertex_mark.size() != mesh.vertex_slot_count()) vertex_mark.assign(mesh.vertex_slot_count(), 0);
  }
  std::uint32_t next_generation() {
    if (++generation == 0) {
      std::fill(triangle_mark.begin(), triangle_mark.end(), 0);
      std::fill(vertex_mark.begin(), vertex_mark.end(), 0);
      generation = 1;
    }
    return generation;
  }
};

// The fan of v in order, with the side of each corner; returns the number of sides.
int split_fan_into_sides(const SurfaceMesh& mesh, VertexId v, Workspace& work) {
  work.fan.clear();
  work.fan_side.clear();
  mesh.for_each_corner_around(v, [&](Corner c) { work.fan.push_back(c); });
  int side = 0;
  work.fan_side.push_back(0);
  for (std::size_t i = 1; i < work.fan.size(); ++i) {
    if (is_ridge(mesh, SurfaceMesh::prev(work.fan[i - 1])) && side < 254) ++side;
    work.fan_side.push_back(static_cast<std::uint8_t>(side));
  }
  const bool closed = clockwise(mesh, work.fan.back()) == work.fan.front();
  if (!closed) return side + 1;
  if (side == 0) return 1;  // no ridge, or a single ridge edge ending here: one side all round
  if (is_ridge(mesh, SurfaceMesh::prev(work.fan.back()))) return side + 1;
  // The last sector continues into the first across a smooth edge: they are one side.
  for (auto& s : work.fan_side) {
    if (s == side) s = 0;
  }
  return side;
}

// Adds the triangles around vertex(start) reachable from start without crossing a ridge.
void add_reachable_around(const SurfaceMesh& mesh, Corner start, Workspace& work, std::uint32_t generation) {
  auto visit = [&](Corner c) {
    const std::uint32_t t = SurfaceMesh::triangle_of(c).index();
    if (work.triangle_mark[t] == generation) return;
    work.triangle_mark[t] = generation;
    work.next_frontier.push_back(t);
    work.triangles.push_back(t);
  };
  for (Corner c = start;;) {  // clockwise
    if (is_ridge(mesh, SurfaceMesh::prev(c))) break;
    c = clockwise(mesh, c);
    if (!c.valid() || c == start) break;
    visit(c);
  }
  for (Corner c = start;;) {  // counter-clockwise
    if (is_ridge(mesh, SurfaceMesh::next(c))) break;
    c = counter_clockwise(mesh, c);
    if (!c.valid() || c == start) break;
    visit(c);
  }
}

// Collects the points of side `side` of v (v first) into work.points, relative to v, and returns
// the area-weighted normal of the side's own triangles.
Vector3 gather_side(const SurfaceMesh& mesh, VertexId v, int side, const CurvatureOptions& options, Workspace& work) {
  const std::uint32_t generation = work.next_generation();
  work.frontier.clear();
  work.triangles.clear();
  Vector3 normal;
  for (std::size_t i = 0; i < work.fan.size(); ++i) {
    if (work.fan_side[i] != side) continue;
    const TriangleId t = SurfaceMesh::triangle_of(work.fan[i]);
    work.triangle_mark[t.index()] = generation;
    work.frontier.push_back(t.index());
    work.triangles.push_back(t.index());
    normal += mesh.triangle_normal_unnormalized(t);
  }
  const Vector3 origin = mesh.position(v);
  work.points.clear();
  work.points.push_back({});
  work.vertex_mark[v.index()] = generation;
  std::size_t gathered = 0;  // triangles whose vertices are already in points
  auto gather_vertices = [&]() {
    for (; gathered < work.triangles.size(); ++gathered) {
      const TriangleVertices corners = mesh.triangle(TriangleId(work.triangles[gathered]));
      for (std::uint32_t u : corners) {
        if (work.vertex_mark[u] == generation) continue;
        work.vertex_mark[u] = generation;
        work.points.push_back(mesh.position(VertexId(u)) - origin);
      }
    }
  };
  gather_vertices();
  const int max_levels = std::clamp(options.rings, 1, 4) + 2;
  for (int level = 1; level < max_levels; ++level) {
    const bool enough_rings = level >= std::clamp(options.rings, 1, 4);
    if (enough_rings && work.points.size() >= static_cast<std::size_t>(options.min_points)) break;
    work.next_frontier.clear();
    for (std::uint32_t t : work.frontier) {
      for (int slot = 0; slot < 3; ++slot) add_reachable_around(mesh, SurfaceMesh::corner(TriangleId(t), slot), work, generation);
    }
    if (work.next_frontier.empty()) break;
    std::swap(work.frontier, work.next_frontier);
    gather_vertices();
  }
  return normalized(normal);
}

void tangent_frame(const Vector3& n, Vector3& t1, Vector3& t2) {
  const Vector3 helper = std::fabs(n.x) < 0.6 ? Vector3{1, 0, 0} : (std::fabs(n.y) < 0.6 ? Vector3{0, 1, 0} : Vector3{0, 0, 1});
  t1 = normalized(cross(n, helper));
  t2 = cross(n, t1);
}

// Jet derivatives at the origin of the frame.
struct Jet {
  double fx = 0, fy = 0, fxx = 0, fxy = 0, fyy = 0;
  bool full = false;  // all six coefficients fitted
  bool valid = false;
};

Jet fit_jet(const std::vector<Vector3>& points, const Vector3& t1, const Vector3& t2, const Vector3& n) {
  Jet jet;
  double scale = 0.0;
  for (const Vector3& q : points) scale = std::max(scale, squared_norm(q));
  scale = std::sqrt(scale);
  if (scale <= 0.0) return jet;
  // Scaled to the unit disc, the normal matrix stays well conditioned at every mesh size.
  const double inverse = 1.0 / scale;
  if (points.size() >= 6) {
    Eigen::Matrix<double, 6, 6> normal_matrix = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> right = Eigen::Matrix<double, 6, 1>::Zero();
    for (const Vector3& q : points) {
      const double x = dot(q, t1) * inverse, y = dot(q, t2) * inverse, z = dot(q, n) * inverse;
      Eigen::Matrix<double, 6, 1> row;
      row << x * x, x * y, y * y, x, y, 1.0;
      normal_matrix.selfadjointView<Eigen::Lower>().rankUpdate(row);
      right += row * z;
    }
    normal_matrix.triangularView<Eigen::StrictlyUpper>() = normal_matrix.transpose();
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> solver(normal_matrix);
    const auto diagonal = solver.vectorD();
    // A rank-deficient neighbourhood (points on a line, a thin sliver of a side) has a pivot
    // many orders below the largest; the fit would be arbitrary there.
    if (solver.info() == Eigen::Success && diagonal.minCoeff() > 1e-10 * diagonal.maxCoeff()) {
      const Eigen::Matrix<double, 6, 1> c = solver.solve(right);
      jet.fxx = 2.0 * c[0] * inverse;
      jet.fxy = c[1] * inverse;
      jet.fyy = 2.0 * c[2] * inverse;
      jet.fx = c[3];
      jet.fy = c[4];
      jet.full = jet.valid = true;
      return jet;
    }
  }
  // Fallback: a quadric through the vertex with the frame's normal, z = a·x² + b·xy + c·y².
  if (points.size() >= 4) {
    Eigen::Matrix3d normal_matrix = Eigen::Matrix3d::Zero();
    Eigen::Vector3d right = Eigen::Vector3d::Zero();
    for (const Vector3& q : points) {
      const double x = dot(q, t1) * inverse, y = dot(q, t2) * inverse, z = dot(q, n) * inverse;
      const Eigen::Vector3d row(x * x, x * y, y * y);
      normal_matrix += row * row.transpose();
      right += row * z;
    }
    const Eigen::LDLT<Eigen::Matrix3d> solver(normal_matrix);
    const auto diagonal = solver.vectorD();
    if (solver.info() == Eigen::Success && diagonal.minCoeff() > 1e-10 * diagonal.maxCoeff()) {
      const Eigen::Vector3d c = solver.solve(right);
      jet.fxx = 2.0 * c[0] * inverse;
      jet.fxy = c[1] * inverse;
      jet.fyy = 2.0 * c[2] * inverse;
      jet.valid = true;
    }
  }
  return jet;
}

PrincipalCurvatures curvatures_from_jet(const Jet& jet, const Vector3& t1, const Vector3& t2, const Vector3& n) {
  PrincipalCurvatures result;
  const double e = 1.0 + jet.fx * jet.fx, f = jet.fx * jet.fy, g = 1.0 + jet.fy * jet.fy;
  const double w = std::sqrt(1.0 + jet.fx * jet.fx + jet.fy * jet.fy);
  const double l = jet.fxx / w, m = jet.fxy / w, nn = jet.fyy / w;
  const double det_first = e * g - f * f;
  // Weingarten map S = I⁻¹ II.
  const double s00 = (g * l - f * m) / det_first, s01 = (g * m - f * nn) / det_first;
  const double s10 = (e * m - f * l) / det_first, s11 = (e * nn - f * m) / det_first;
  const double half_trace = 0.5 * (s00 + s11);
  const double discriminant = std::sqrt(std::max(0.0, half_trace * half_trace - (s00 * s11 - s01 * s10)));
  const double k_high = half_trace + discriminant;  // eigenvalues of S; curvature = −eigenvalue
  // Eigenvector of k_high in parameter space, from the better conditioned row.
  double a = s01, b = k_high - s00;
  if (a * a + b * b < (k_high - s11) * (k_high - s11) + s10 * s10) {
    a = k_high - s11;
    b = s10;
  }
  if (a * a + b * b < 1e-300) {
    a = 1.0;
    b = 0.0;
  }
  result.normal = normalized(n - t1 * jet.fx - t2 * jet.fy);
  const Vector3 along_high = normalized(t1 * a + t2 * b + n * (a * jet.fx + b * jet.fy));
  const Vector3 d_high = normalized(along_high - result.normal * dot(along_high, result.normal));
  const Vector3 d_low = cross(result.normal, d_high);
  // −k_high is the smaller curvature (the surface bends towards −n for a convex shape).
  result.curvature_min = -k_high;
  result.curvature_max = -(half_trace - discriminant);
  result.direction_min = d_high;
  result.direction_max = d_low;
  result.fitted = jet.full;
  return result;
}

PrincipalCurvatures estimate_side(const SurfaceMesh& mesh, VertexId v, int side, const CurvatureOptions& options, Workspace& work) {
  Vector3 n = gather_side(mesh, v, side, options, work);
  if (squared_norm(n) == 0.0) n = {0, 0, 1};
  Vector3 t1, t2;
  tangent_frame(n, t1, t2);
  Jet jet = fit_jet(work.points, t1, t2, n);
  if (jet.valid && jet.full && options.refine_normal) {
    const Vector3 refined = normalized(n - t1 * jet.fx - t2 * jet.fy);
    // A refit normal far from the triangles' (over 60°) means the fit went astray (a folded
    // neighbourhood); keep the first frame then.
    if (dot(refined, n) > 0.5) {
      n = refined;
      tangent_frame(n, t1, t2);
      const Jet second = fit_jet(work.points, t1, t2, n);
      if (second.valid) jet = second;
    }
  }
  if (!jet.valid) {
    PrincipalCurvatures flat;
    flat.normal = n;
    flat.direction_min = t1;
    flat.direction_max = t2;
    flat.fitted = false;
    return flat;
  }
  return curvatures_from_jet(jet, t1, t2, n);
}

}  // namespace

CurvatureField estimate_curvature(const SurfaceMesh& mesh, const CurvatureOptions& options, CurvatureReport* report) {
  const Stopwatch time;
  const std::uint32_t vertex_slots = mesh.vertex_slot_count();
  CurvatureField field;
  field.corner_side.assign(3 * static_cast<std::size_t>(mesh.triangle_slot_count()), 0);
  std::vector<std::uint32_t> side_counts(vertex_slots, 0);
  tbb::enumerable_thread_specific<Workspace> workspaces;

  // Pass 1: the sides of every vertex (each corner belongs to one vertex: no write is shared).
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, vertex_slots, 1024), [&](const tbb::blocked_range<std::uint32_t>& range) {
    Workspace& work = workspaces.local();
    for (std::uint32_t i = range.begin(); i != range.end(); ++i) {
      const VertexId v(i);
      if (!mesh.is_vertex_alive(v)) continue;
      side_counts[i] = static_cast<std::uint32_t>(split_fan_into_sides(mesh, v, work));
      for (std::size_t k = 0; k < work.fan.size(); ++k) field.corner_side[work.fan[k].index()] = work.fan_side[k];
    }
  });
  field.first_estimate.assign(vertex_slots + 1, 0);
  for (std::uint32_t i = 0; i < vertex_slots; ++i) field.first_estimate[i + 1] = field.first_estimate[i] + side_counts[i];
  field.estimates.resize(field.first_estimate[vertex_slots]);

  // Pass 2: one fit per side.
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, vertex_slots, 256), [&](const tbb::blocked_range<std::uint32_t>& range) {
    Workspace& work = workspaces.local();
    work.prepare(mesh);
    for (std::uint32_t i = range.begin(); i != range.end(); ++i) {
      const VertexId v(i);
      if (side_counts[i] == 0) continue;
      split_fan_into_sides(mesh, v, work);
      for (std::uint32_t side = 0; side < side_counts[i]; ++side) {
        field.estimates[field.first_estimate[i] + side] = estimate_side(mesh, v, static_cast<int>(side), options, work);
      }
    }
  });

  if (report) {
    *report = {};
    report->vertex_count = mesh.vertex_count();
    report->estimate_count = field.estimates.size();
    for (std::uint32_t count : side_counts) report->multi_side_vertex_count += count > 1 ? 1 : 0;
    for (const auto& estimate : field.estimates) report->fallback_estimate_count += estimate.fitted ? 0 : 1;
    report->seconds = time.seconds();
  }
  return field;
}

}  // namespace anatomesh
