// Closest point on the support: a bounding-volume hierarchy of the flat triangles gives the start
// (the closest point of the closest flat triangle), then Gauss–Newton steps on the patch, walking
// across edges into the neighbouring patch, and along an edge curve or around a vertex when the
// minimum lies on a crease, a boundary or a vertex (an active-set walk over the patch network).
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "anatomesh/core/error.h"
#include "support_data.h"

namespace anatomesh {
namespace {

// Leaves hold up to this many triangles: a box test costs about as much as a triangle test, and
// four per leaf keeps the tree shallow without testing many far triangles.
constexpr std::uint32_t kLeafSize = 4;
// A step below this (in barycentric units, i.e. relative to the triangle size) has converged:
// positions are then exact to ~1e-13 of an edge length, far below the 1e-9 promised.
constexpr double kStepTolerance = 1e-13;

// Closest point of triangle (a, b, c) to p, as barycentric coordinates: the Voronoi regions of the
// vertices, then of the edges, then the face (Ericson, Real-Time Collision Detection, §5.1.5).
std::array<double, 3> closest_on_flat_triangle(const Vector3& p, const Vector3& a, const Vector3& b, const Vector3& c) {
  const Vector3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {1.0, 0.0, 0.0};
  const Vector3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return {0.0, 1.0, 0.0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double w = d1 / (d1 - d3);
    return {1.0 - w, w, 0.0};
  }
  const Vector3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return {0.0, 0.0, 1.0};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return {1.0 - w, 0.0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0.0, 1.0 - w, w};
  }
  const double denominator = 1.0 / (va + vb + vc);
  const double v = vb * denominator, w = vc * denominator;
  return {1.0 - v - w, v, w};
}

Vector3 combine(const std::array<Vector3, 3>& p, const std::array<double, 3>& lambda) {
  return lambda[0] * p[0] + lambda[1] * p[1] + lambda[2] * p[2];
}

std::array<Vector3, 3> flat_corners(const SurfaceMesh& mesh, std::uint32_t t) {
  const TriangleVertices v = mesh.triangle(TriangleId(t));
  return {mesh.position(VertexId(v[0])), mesh.position(VertexId(v[1])), mesh.position(VertexId(v[2]))};
}

// Gauss–Newton step of ½|S − q|² on a patch, as a barycentric change (sums to 0).
std::array<double, 3> gauss_newton_step(const PatchSample& sample, const Vector3& q) {
  const Vector3 r = sample.position - q;
  const double a11 = dot(sample.du, sample.du), a12 = dot(sample.du, sample.dv), a22 = dot(sample.dv, sample.dv);
  const double g1 = -dot(sample.du, r), g2 = -dot(sample.dv, r);
  const double determinant = a11 * a22 - a12 * a12;
  double du, dv;
  if (determinant > 1e-12 * a11 * a22) {
    du = (a22 * g1 - a12 * g2) / determinant;
    dv = (a11 * g2 - a12 * g1) / determinant;
  } else {
    // A degenerate parametrisation: a plain gradient step keeps the walk going.
    const double scale = a11 + a22 > 0.0 ? 1.0 / (a11 + a22) : 0.0;
    du = g1 * scale;
    dv = g2 * scale;
  }
  return {-du - dv, du, dv};
}

struct Best {
  std::uint32_t triangle = 0;
  std::array<double, 3> lambda{};
  double squared_distance = 1e300;
  void offer(std::uint32_t t, const std::array<double, 3>& l, const Vector3& position, const Vector3& q) {
    const double d = squared_norm(position - q);
    if (d < squared_distance) {
      squared_distance = d;
      triangle = t;
      lambda = l;
    }
  }
};

void normalize_lambda(std::array<double, 3>& lambda) {
  for (double& value : lambda) value = std::max(value, 0.0);
  const double sum = lambda[0] + lambda[1] + lambda[2];
  for (double& value : lambda) value /= sum;
}

}  // namespace

void build_triangle_hierarchy(GeometricSupport::Data& data) {
  const SurfaceMesh& mesh = data.mesh;
  std::vector<std::uint32_t>& order = data.node_triangles;
  order.clear();
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t)
    if (mesh.is_triangle_alive(TriangleId(t))) order.push_back(t);
  std::vector<Vector3> centroid(mesh.triangle_slot_count());
  std::vector<BoundingBox> box(mesh.triangle_slot_count());
  for (std::uint32_t t : order) {
    const auto p = flat_corners(mesh, t);
    centroid[t] = (p[0] + p[1] + p[2]) / 3.0;
    for (const Vector3& corner : p) box[t].extend(corner);
  }
  data.nodes.clear();
  data.nodes.reserve(2 * order.size() / kLeafSize + 2);
  data.nodes.push_back({});
  // Work list of (node, first, count); children are appended as consecutive pairs.
  struct Pending {
    std::uint32_t node, first, count;
  };
  std::vector<Pending> pending{{0, 0, static_cast<std::uint32_t>(order.size())}};
  while (!pending.empty()) {
    const Pending job = pending.back();
    pending.pop_back();
    BoundingBox bounds, centroid_bounds;
    for (std::uint32_t i = job.first; i < job.first + job.count; ++i) {
      bounds.extend(box[order[i]]);
      centroid_bounds.extend(centroid[order[i]]);
    }
    data.nodes[job.node].box = bounds;
    if (job.count <= kLeafSize) {
      data.nodes[job.node].first = job.first;
      data.nodes[job.node].count = job.count;
      continue;
    }
    const Vector3 extent = centroid_bounds.max - centroid_bounds.min;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
    const std::uint32_t half = job.count / 2;
    std::nth_element(order.begin() + job.first, order.begin() + job.first + half, order.begin() + job.first + job.count,
                     [&](std::uint32_t a, std::uint32_t b) { return centroid[a][axis] < centroid[b][axis]; });
    const auto child = static_cast<std::uint32_t>(data.nodes.size());
    data.nodes.push_back({});
    data.nodes.push_back({});
    data.nodes[job.node].first = child;
    data.nodes[job.node].count = 0;
    pending.push_back({child, job.first, half});
    pending.push_back({child + 1, job.first + half, job.count - half});
  }
}

namespace {

// Closest point of the flat mesh (triangle and barycentric coordinates), by branch and bound.
std::pair<std::uint32_t, std::array<double, 3>> closest_flat(const GeometricSupport::Data& data, const Vector3& q) {
  std::uint32_t best_triangle = data.node_triangles.front();
  std::array<double, 3> best_lambda{1.0, 0.0, 0.0};
  double best = 1e300;
  // A median split halves the count at every level, so the depth stays below 64 for any mesh
  // that fits in memory; each level pushes at most one pending sibling.
  std::array<std::uint32_t, 128> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const HierarchyNode& node = data.nodes[stack[--top]];
    if (node.box.squared_distance(q) >= best) continue;
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const std::uint32_t t = data.node_triangles[i];
        const auto p = flat_corners(data.mesh, t);
        const auto lambda = closest_on_flat_triangle(q, p[0], p[1], p[2]);
        const double d = squared_norm(combine(p, lambda) - q);
        if (d < best) {
          best = d;
          best_triangle = t;
          best_lambda = lambda;
        }
      }
      continue;
    }
    const double near_first = data.nodes[node.first].box.squared_distance(q);
    const double near_second = data.nodes[node.first + 1].box.squared_distance(q);
    // Push the farther child first so the nearer is searched first and tightens the bound.
    if (near_first <= near_second) {
      stack[top++] = node.first + 1;
      stack[top++] = node.first;
    } else {
      stack[top++] = node.first;
      stack[top++] = node.first + 1;
    }
  }
  return {best_triangle, best_lambda};
}

enum class WalkMode { kFace, kEdge, kVertex };

}  // namespace

namespace {

ClosestPoint finish(const GeometricSupport& support, const Vector3& q, std::uint32_t t, const std::array<double, 3>& lambda,
                    int steps, bool converged) {
  ClosestPoint result;
  result.on_support = support.evaluate(TriangleId(t), lambda);
  result.distance = distance(q, result.on_support.position);
  result.signed_distance = dot(q - result.on_support.position, result.on_support.normal);
  result.steps = steps;
  result.converged = converged;
  return result;
}

ClosestPoint project(const GeometricSupport& support, const GeometricSupport::Data& data, const Vector3& q,
                     std::uint32_t t, std::array<double, 3> lambda) {
  const SurfaceMesh& mesh = data.mesh;
  WalkMode mode = WalkMode::kFace;
  int entry_slot = -1;  // edge of t the walk entered through (a crease bounce goes to edge mode)
  int edge_slot = -1;   // kEdge: the edge of t being followed
  int vertex_slot = -1; // kVertex: the slot of t at the vertex
  Best best;
  int steps = 0;
  const int max_steps = data.options.max_projection_steps;
  while (steps < max_steps) {
    ++steps;
    if (mode == WalkMode::kFace) {
      const PatchSample sample = evaluate_patch(data.patches[t], lambda);
      best.offer(t, lambda, sample.position, q);
      std::array<double, 3> delta = gauss_newton_step(sample, q);
      double size = std::max({std::abs(delta[0]), std::abs(delta[1]), std::abs(delta[2])});
      if (size < kStepTolerance) return finish(support, q, t, lambda, steps, true);
      // Far from the minimum a Gauss–Newton step can be wild; half a triangle at a time is enough
      // to walk and keeps it on the local sheet.
      if (size > 0.5) {
        for (double& value : delta) value *= 0.5 / size;
        size = 0.5;
      }
      double alpha = 1.0;
      int blocking = -1;
      for (int k = 0; k < 3; ++k) {
        if (delta[k] < 0.0 && lambda[k] + delta[k] < 0.0) {
          const double a = lambda[k] / -delta[k];
          if (a < alpha) {
            alpha = a;
            blocking = k;
          }
        }
      }
      for (int k = 0; k < 3; ++k) lambda[k] += alpha * delta[k];
      if (blocking < 0) {
        normalize_lambda(lambda);
        entry_slot = -1;
        continue;
      }
      lambda[blocking] = 0.0;
      normalize_lambda(lambda);
      // No convergence test here: a clamped step can end exactly on the edge. Crossing (or the
      // edge mode after a bounce) decides, from the step on the other side.
      // Reached a vertex (both other coordinates of the blocking edge's end are 0)?
      for (int k = 0; k < 3; ++k) {
        if (lambda[k] == 1.0) {
          mode = WalkMode::kVertex;
          vertex_slot = k;
        }
      }
      if (mode == WalkMode::kVertex) continue;
      const Corner crossing(3 * t + static_cast<std::uint32_t>(blocking));
      const Corner across = mesh.opposite(crossing);
      if (!across.valid() || blocking == entry_slot) {
        mode = WalkMode::kEdge;
        edge_slot = blocking;
        continue;
      }
      const int slot = static_cast<int>(across.index() % 3);
      std::array<double, 3> mapped{};
      mapped[(slot + 1) % 3] = lambda[(blocking + 2) % 3];
      mapped[(slot + 2) % 3] = lambda[(blocking + 1) % 3];
      t = SurfaceMesh::triangle_of(across).index();
      lambda = mapped;
      entry_slot = slot;
      continue;
    }

    if (mode == WalkMode::kEdge) {
      // Follow the cubic of edge `edge_slot` of t: τ = 0 at slot a, 1 at slot b.
      const int s = edge_slot, a = (s + 1) % 3, b = (s + 2) % 3;
      const GregoryPatch& patch = data.patches[t];
      const auto& inner = data.curve[3 * t + static_cast<std::uint32_t>(s)];
      const double tau = lambda[b];
      const Vector3 point = cubic_point(patch.corner[a], inner[0], inner[1], patch.corner[b], tau);
      const Vector3 derivative = cubic_derivative(patch.corner[a], inner[0], inner[1], patch.corner[b], tau);
      best.offer(t, lambda, point, q);
      double step = -dot(derivative, point - q) / std::max(dot(derivative, derivative), 1e-300);
      step = std::clamp(step, -0.5, 0.5);
      if (std::abs(step) < kStepTolerance) {
        // Converged along the edge; continue into a side whose patch descends away from it.
        const Corner here(3 * t + static_cast<std::uint32_t>(s));
        const Corner across = mesh.opposite(here);
        bool moved = false;
        for (int side = 0; side < 2 && !moved; ++side) {
          const Corner corner = side == 0 ? here : across;
          if (!corner.valid()) continue;
          const std::uint32_t side_triangle = SurfaceMesh::triangle_of(corner).index();
          const int side_slot = static_cast<int>(corner.index() % 3);
          std::array<double, 3> side_lambda{};
          if (side == 0) {
            side_lambda = lambda;
          } else {
            side_lambda[(side_slot + 1) % 3] = lambda[b];
            side_lambda[(side_slot + 2) % 3] = lambda[a];
          }
          const auto delta = gauss_newton_step(evaluate_patch(data.patches[side_triangle], side_lambda), q);
          if (delta[side_slot] > kStepTolerance) {
            t = side_triangle;
            lambda = side_lambda;
            entry_slot = side_slot;
            mode = WalkMode::kFace;
            moved = true;
          }
        }
        if (moved) continue;
        return finish(support, q, t, lambda, steps, true);
      }
      const double next_tau = tau + step;
      if (next_tau <= 0.0 || next_tau >= 1.0) {
        vertex_slot = next_tau <= 0.0 ? a : b;
        lambda = {0.0, 0.0, 0.0};
        lambda[vertex_slot] = 1.0;
        mode = WalkMode::kVertex;
        continue;
      }
      lambda[s] = 0.0;
      lambda[a] = 1.0 - next_tau;
      lambda[b] = next_tau;
      continue;
    }

    // kVertex: at vertex(3t + vertex_slot); leave into the patch or along the edge that descends most.
    const VertexId vertex = mesh.vertex(Corner(3 * t + static_cast<std::uint32_t>(vertex_slot)));
    const Vector3 point = mesh.position(vertex);
    const Vector3 r = point - q;
    best.offer(t, lambda, point, q);
    double best_descent = 0.0;
    std::uint32_t next_triangle = t;
    std::array<double, 3> next_lambda = lambda;
    WalkMode next_mode = WalkMode::kVertex;
    int next_edge = -1;
    const std::uint32_t first = data.vertex_corner_offsets[vertex.index()];
    const std::uint32_t last = data.vertex_corner_offsets[vertex.index() + 1];
    // First the patches around the vertex whose Gauss–Newton step points into them.
    for (std::uint32_t i = first; i < last; ++i) {
      const std::uint32_t c = data.vertex_corners[i];
      const std::uint32_t tv = c / 3;
      const int sv = static_cast<int>(c % 3);
      std::array<double, 3> at{};
      at[sv] = 1.0;
      const PatchSample sample = evaluate_patch(data.patches[tv], at);
      const auto delta = gauss_newton_step(sample, q);
      const double out1 = delta[(sv + 1) % 3], out2 = delta[(sv + 2) % 3];
      if (out1 >= 0.0 && out2 >= 0.0 && std::max(out1, out2) > kStepTolerance) {
        // Predicted decrease of ½|r|² for the step: −g·δ.
        const double descent = -(dot(sample.du, r) * delta[1] + dot(sample.dv, r) * delta[2]);
        if (descent > best_descent) {
          best_descent = descent;
          next_triangle = tv;
          next_lambda = at;
          next_mode = WalkMode::kFace;
        }
      }
    }
    // Otherwise the edge curve leaving the vertex with the steepest descent (a crease or boundary).
    if (next_mode == WalkMode::kVertex) {
      double steepest = 0.0;
      for (std::uint32_t i = first; i < last; ++i) {
        const std::uint32_t c = data.vertex_corners[i];
        const std::uint32_t tv = c / 3;
        const int sv = static_cast<int>(c % 3);
        // The two edges of tv at the vertex: edge (sv+2) starts there (τ = 0), edge (sv+1) ends there (τ = 1).
        for (int which = 0; which < 2; ++which) {
          const int edge = which == 0 ? (sv + 2) % 3 : (sv + 1) % 3;
          const auto& inner = data.curve[3 * tv + static_cast<std::uint32_t>(edge)];
          const Vector3 leaving = normalized(which == 0 ? inner[0] - point : inner[1] - point);
          const double slope = dot(r, leaving);  // rate of change of ½|r|² per unit length leaving the vertex
          if (slope < -1e-12 * (norm(r) + 1e-300) && slope < steepest) {
            steepest = slope;
            next_triangle = tv;
            next_lambda = {0.0, 0.0, 0.0};
            next_lambda[sv] = 1.0;
            next_mode = WalkMode::kEdge;
            next_edge = edge;
          }
        }
      }
    }
    if (next_mode == WalkMode::kVertex) return finish(support, q, t, lambda, steps, true);
    t = next_triangle;
    lambda = next_lambda;
    mode = next_mode;
    edge_slot = next_edge;
    entry_slot = -1;
  }
  return finish(support, q, best.triangle, best.lambda, steps, false);
}

void check_query(const Vector3& q) {
  if (!(std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)))
    throw Error("geometric support: closest-point query at a non-finite position");
}

}  // namespace

ClosestPoint GeometricSupport::closest_point(const Vector3& query) const {
  check_query(query);
  const auto [triangle, lambda] = closest_flat(*data_, query);
  return project(*this, *data_, query, triangle, lambda);
}

ClosestPoint GeometricSupport::closest_point(const Vector3& query, TriangleId start) const {
  check_query(query);
  const SurfaceMesh& mesh = data_->mesh;
  if (!start.valid() || start.index() >= mesh.triangle_slot_count() || !mesh.is_triangle_alive(start))
    throw Error("geometric support: start triangle " + std::to_string(start.index()) + " is not a live triangle");
  const auto p = flat_corners(mesh, start.index());
  return project(*this, *data_, query, start.index(), closest_on_flat_triangle(query, p[0], p[1], p[2]));
}

}  // namespace anatomesh
