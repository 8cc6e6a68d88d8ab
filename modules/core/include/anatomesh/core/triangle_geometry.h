// Small geometric kernels of the simplifier and the remesher: closest point on a triangle, shape quality, and a
// floating-point triangle-triangle overlap test for the local self-intersection guard.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cmath>
#include <limits>

#include "anatomesh/core/vector3.h"

namespace anatomesh {

// The point of the closed triangle (a, b, c) nearest to p, by the same Voronoi regions.
inline Vector3 closest_point_on_triangle(const Vector3& p, const Vector3& a, const Vector3& b, const Vector3& c) {
  const Vector3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vector3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Vector3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denominator = 1.0 / (va + vb + vc);
  return a + (vb * denominator) * ab + (vc * denominator) * ac;
}

// Squared distance from p to the closed triangle (a, b, c), by the Voronoi regions of the
// triangle's vertices, edges and face (no square roots, no division unless needed).
inline double squared_distance_to_triangle(const Vector3& p, const Vector3& a, const Vector3& b, const Vector3& c) {
  const Vector3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return squared_norm(ap);
  const Vector3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return squared_norm(bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return squared_norm(p - (a + v * ab));
  }
  const Vector3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return squared_norm(cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return squared_norm(p - (a + w * ac));
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return squared_norm(p - (b + w * (c - b)));
  }
  const double denominator = va + vb + vc;
  if (!(std::abs(denominator) > 0.0)) {  // degenerate triangle: nearest of its edges
    const auto segment = [&](const Vector3& s, const Vector3& e) {
      const Vector3 d = e - s;
      const double length = squared_norm(d);
      const double t = length > 0.0 ? std::clamp(dot(p - s, d) / length, 0.0, 1.0) : 0.0;
      return squared_norm(p - (s + t * d));
    };
    return std::min({segment(a, b), segment(b, c), segment(c, a)});
  }
  const double v = vb / denominator, w = vc / denominator;
  return squared_norm(p - (a + v * ab + w * ac));
}

// A triangle prepared once for many distance queries (the envelope checks ask thousands of
// points against the same few triangles): edge vectors, the unit normal and the inverse Gram
// matrix are computed once, so a query is a plane distance, two barycentric coordinates and, only
// for a point projecting outside, the distances to the edges it lies beyond.
struct PreparedTriangle {
  Vector3 a, ab, ac, unit_normal;
  double d00 = 0.0, d01 = 0.0, d11 = 0.0, inverse_determinant = 0.0;
  double inverse_ab = 0.0, inverse_ac = 0.0, inverse_bc = 0.0;  // 1 / squared edge lengths
  bool degenerate = true;

  PreparedTriangle() = default;
  PreparedTriangle(const Vector3& first, const Vector3& second, const Vector3& third)
      : a(first), ab(second - first), ac(third - first) {
    const Vector3 normal = cross(ab, ac);
    const double normal_length = norm(normal);
    d00 = dot(ab, ab);
    d01 = dot(ab, ac);
    d11 = dot(ac, ac);
    const double determinant = d00 * d11 - d01 * d01;
    const Vector3 bc = ac - ab;
    const double bc_squared = dot(bc, bc);
    // Relative to the edge lengths: a sliver whose Gram determinant is lost in rounding takes the
    // general routine, which handles it through its edge regions.
    degenerate = !(normal_length > 1e-12 * (d00 + d11)) || !(determinant > 0.0) || !(bc_squared > 0.0);
    if (degenerate) return;
    unit_normal = normal / normal_length;
    inverse_determinant = 1.0 / determinant;
    inverse_ab = 1.0 / d00;
    inverse_ac = 1.0 / d11;
    inverse_bc = 1.0 / bc_squared;
  }

  Vector3 b() const { return a + ab; }
  Vector3 c() const { return a + ac; }

  double squared_distance(const Vector3& p) const {
    if (degenerate) return squared_distance_to_triangle(p, a, b(), c());
    const Vector3 w = p - a;
    const double height = dot(w, unit_normal);
    return planar_part(w, height * height);
  }

  // Whether p is within sqrt(bound) of the triangle; the plane distance alone refuses most far
  // points before any barycentric work.
  bool within(const Vector3& p, double squared_bound) const {
    if (degenerate) return squared_distance_to_triangle(p, a, b(), c()) <= squared_bound;
    const Vector3 w = p - a;
    const double height = dot(w, unit_normal);
    const double height_squared = height * height;
    if (height_squared > squared_bound) return false;
    return planar_part(w, height_squared) <= squared_bound;
  }

  // p's squared height over the plane and the barycentric coordinates of its projection, in
  // one pass; only for a non-degenerate triangle.
  struct Projection {
    double height_squared;
    std::array<double, 3> weights;
    bool inside() const { return weights[0] >= 0.0 && weights[1] >= 0.0 && weights[2] >= 0.0; }
  };
  Projection project(const Vector3& p) const {
    const Vector3 w = p - a;
    const double height = dot(w, unit_normal);
    return {height * height, weights_of(w)};
  }

  // Whether p lies within sqrt(bound) of the plane and projects inside the triangle: the
  // cheap half of `within`, without the edge distances that a point beside the triangle needs.
  // A degenerate triangle answers false (its `within` decides).
  bool within_over_interior(const Vector3& p, double squared_bound) const {
    if (degenerate) return false;
    const Vector3 w = p - a;
    const double height = dot(w, unit_normal);
    if (height * height > squared_bound) return false;  // before the barycentric work
    const std::array<double, 3> weights = weights_of(w);
    return weights[1] >= 0.0 && weights[2] >= 0.0 && weights[1] + weights[2] <= 1.0;
  }

  // Barycentric coordinates (of the corners a, b, c) of p's projection onto the triangle's plane;
  // only for a non-degenerate triangle.
  std::array<double, 3> barycentric(const Vector3& p) const { return weights_of(p - a); }

 private:
  // The barycentric coordinates of the projection of a + w.
  std::array<double, 3> weights_of(const Vector3& w) const {
    const double d20 = dot(w, ab), d21 = dot(w, ac);
    const double v = (d11 * d20 - d01 * d21) * inverse_determinant;
    const double t = (d00 * d21 - d01 * d20) * inverse_determinant;
    return {1.0 - v - t, v, t};
  }

  double planar_part(const Vector3& w, double height_squared) const {
    const double d20 = dot(w, ab), d21 = dot(w, ac);
    const double v = (d11 * d20 - d01 * d21) * inverse_determinant;
    const double t = (d00 * d21 - d01 * d20) * inverse_determinant;
    const double u = 1.0 - v - t;
    if (v >= 0.0 && t >= 0.0 && u >= 0.0) return height_squared;
    // Outside: the nearest point is on an edge whose opposite barycentric coordinate is negative.
    double best = std::numeric_limits<double>::infinity();
    if (t < 0.0) {  // beyond edge ab
      const double s = std::clamp(d20 * inverse_ab, 0.0, 1.0);
      best = std::min(best, squared_norm(w - s * ab));
    }
    if (v < 0.0) {  // beyond edge ac
      const double s = std::clamp(d21 * inverse_ac, 0.0, 1.0);
      best = std::min(best, squared_norm(w - s * ac));
    }
    if (u < 0.0) {  // beyond edge bc
      const Vector3 bc = ac - ab, wb = w - ab;
      const double s = std::clamp(dot(wb, bc) * inverse_bc, 0.0, 1.0);
      best = std::min(best, squared_norm(wb - s * bc));
    }
    return best;
  }
};

// Sign of the volume of (a, b, c, d): exact where the products are (coordinates on a voxel
// lattice, the degenerate cases of marching-cubes surfaces), a floating-point sign elsewhere.
inline double orientation(const Vector3& a, const Vector3& b, const Vector3& c, const Vector3& d) {
  return dot(cross(b - a, c - a), d - a);
}

// Whether the closed segment pq meets the closed triangle abc, touching included.
inline bool segment_meets_triangle(const Vector3& p, const Vector3& q, const Vector3& a, const Vector3& b, const Vector3& c) {
  const Vector3 normal = cross(b - a, c - a);
  double op = dot(normal, p - a), oq = dot(normal, q - a);
  // An end within a relative 1e-10 of the triangle's size from its plane is in the plane. Points
  // of a flat face made by projections and interpolations lie off it by rounding only, and the
  // signs of orientations among nearly coplanar points are noise: two triangles of one fan on a
  // flat face (one shared vertex) were taken for crossing, and on a tetrahedron's faces the
  // remesher's guard refused 767 of its splits. Exact zeros (voxel lattices) stay exact.
  const double scale = std::max({squared_norm(b - a), squared_norm(c - a), squared_norm(p - a), squared_norm(q - a)});
  const double tolerance = 1e-10 * norm(normal) * std::sqrt(scale);
  if (std::abs(op) <= tolerance) op = 0.0;
  if (std::abs(oq) <= tolerance) oq = 0.0;
  if ((op > 0.0 && oq > 0.0) || (op < 0.0 && oq < 0.0)) return false;
  if (op == 0.0 && oq == 0.0) {
    // In the triangle's plane: drop the axis of the normal's largest component and decide in 2D.
    const int drop = std::abs(normal.x) >= std::abs(normal.y) && std::abs(normal.x) >= std::abs(normal.z) ? 0
                     : std::abs(normal.y) >= std::abs(normal.z)                                         ? 1
                                                                                                       : 2;
    const int u = (drop + 1) % 3, v = (drop + 2) % 3;
    const auto orient2 = [&](const Vector3& x, const Vector3& y, const Vector3& z) {
      return (y[u] - x[u]) * (z[v] - x[v]) - (y[v] - x[v]) * (z[u] - x[u]);
    };
    const auto inside = [&](const Vector3& x) {
      const double s0 = orient2(a, b, x), s1 = orient2(b, c, x), s2 = orient2(c, a, x);
      return (s0 >= 0.0 && s1 >= 0.0 && s2 >= 0.0) || (s0 <= 0.0 && s1 <= 0.0 && s2 <= 0.0);
    };
    if (inside(p) || inside(q)) return true;
    const auto segments_meet = [&](const Vector3& s, const Vector3& e) {
      const double d0 = orient2(p, q, s), d1 = orient2(p, q, e);
      if (d0 == 0.0 && d1 == 0.0) {
        // Collinear: they meet when their extents along the line overlap.
        const int axis = std::abs(q[u] - p[u]) + std::abs(e[u] - s[u]) >= std::abs(q[v] - p[v]) + std::abs(e[v] - s[v]) ? u : v;
        return std::max(std::min(p[axis], q[axis]), std::min(s[axis], e[axis])) <=
               std::min(std::max(p[axis], q[axis]), std::max(s[axis], e[axis]));
      }
      const double d2 = orient2(s, e, p), d3 = orient2(s, e, q);
      return ((d0 >= 0.0 && d1 <= 0.0) || (d0 <= 0.0 && d1 >= 0.0)) && ((d2 >= 0.0 && d3 <= 0.0) || (d2 <= 0.0 && d3 >= 0.0));
    };
    return segments_meet(a, b) || segments_meet(b, c) || segments_meet(c, a);
  }
  // The segment reaches the plane: it meets the triangle when the line pq passes inside or on
  // the triangle's edges (the three orientations about pq agree in sign or vanish).
  const double s0 = orientation(p, q, a, b), s1 = orientation(p, q, b, c), s2 = orientation(p, q, c, a);
  return (s0 >= 0.0 && s1 >= 0.0 && s2 >= 0.0) || (s0 <= 0.0 && s1 <= 0.0 && s2 <= 0.0);
}

// 4√3·area / Σ l²: 1 for an equilateral triangle, 0 for a flat one.
inline double triangle_quality(const Vector3& a, const Vector3& b, const Vector3& c) {
  const double sum = squared_norm(b - a) + squared_norm(c - b) + squared_norm(a - c);
  if (!(sum > 0.0)) return 0.0;
  return 2.0 * std::sqrt(3.0) * norm(cross(b - a, c - a)) / sum;
}

// Smallest interior angle, radians.
inline double triangle_min_angle(const Vector3& a, const Vector3& b, const Vector3& c) {
  const auto angle = [](const Vector3& p, const Vector3& q, const Vector3& r) {
    const Vector3 u = q - p, v = r - p;
    return std::atan2(norm(cross(u, v)), dot(u, v));
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

// Whether two triangles that share no vertex overlap (separating-axis test on the 11 axes of
// two triangles: both normals, the 9 edge cross products, and the 6 in-plane edge normals). Floating point: this guards the
// simplifier; the exact verdict on the result comes from the verification module.
inline bool triangles_overlap(const Vector3* t, const Vector3* u) {
  const auto separated_on = [&](const Vector3& axis) {
    if (squared_norm(axis) < 1e-30) return false;
    double t_low = dot(axis, t[0]), t_high = t_low, u_low = dot(axis, u[0]), u_high = u_low;
    for (int i = 1; i < 3; ++i) {
      const double tv = dot(axis, t[i]), uv = dot(axis, u[i]);
      t_low = std::min(t_low, tv); t_high = std::max(t_high, tv);
      u_low = std::min(u_low, uv); u_high = std::max(u_high, uv);
    }
    return t_high < u_low || u_high < t_low;
  };
  const Vector3 normal_t = cross(t[1] - t[0], t[2] - t[0]), normal_u = cross(u[1] - u[0], u[2] - u[0]);
  if (separated_on(normal_t) || separated_on(normal_u)) return false;
  // In-plane axes, which decide the (nearly) coplanar case where the cross products vanish.
  for (int i = 0; i < 3; ++i) {
    if (separated_on(cross(t[(i + 1) % 3] - t[i], normal_t)) || separated_on(cross(u[(i + 1) % 3] - u[i], normal_u))) return false;
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (separated_on(cross(t[(i + 1) % 3] - t[i], u[(j + 1) % 3] - u[j]))) return false;
    }
  }
  return true;
}

// Whether two triangles with shared vertices (bits of the masks; one or two shared) can only
// touch, decided from the first one's plane: two that share an edge and are not coplanar meet
// on the line of that edge, that is on the edge; two that share one vertex meet only there when
// the second's other two vertices lie strictly on one side of the first's plane. Most pairs the
// self-intersection guards test are neighbours on a smooth surface, and overlap_beyond_contact
// lets them go here before its own tests (those were a sixth of the simplifier's instructions
// on the frog liver, callgrind). "Strictly" is a height above a relative 1e-8 of the pair's
// size, far above rounding, so that this exit never decides a case the tests below would decide
// otherwise; nearer the plane they decide.
inline bool clearly_apart_at_contact(const Vector3* first, int first_mask, const Vector3* second, int second_mask) {
  const int first_shared = std::countr_zero(static_cast<unsigned>(first_mask));
  const Vector3& origin = first[first_shared];
  const Vector3 edge_one = first[(first_shared + 1) % 3] - origin, edge_two = first[(first_shared + 2) % 3] - origin;
  const Vector3 normal = cross(edge_one, edge_two);
  const double normal_squared = squared_norm(normal);
  if (!(normal_squared > 0.0)) return false;  // a flat first triangle has no plane to decide by
  double size_squared = std::max(squared_norm(edge_one), squared_norm(edge_two));
  double low = 0.0, high = 0.0;
  int count = 0;
  for (int j = 0; j < 3; ++j) {
    if (second_mask & (1 << j)) continue;
    const Vector3 offset = second[j] - origin;
    size_squared = std::max(size_squared, squared_norm(offset));
    const double height = dot(normal, offset);
    low = count == 0 ? height : std::min(low, height);
    high = count == 0 ? height : std::max(high, height);
    ++count;
  }
  const double tolerance_squared = 1e-16 * normal_squared * size_squared;
  return (low > 0.0 && low * low > tolerance_squared) || (high < 0.0 && high * high > tolerance_squared);
}

// Triangles that share vertices touch there; shrinking both a little toward their centroids
// separates a mere contact from a real overlap (a fan folding over itself, a fin folded back
// over a shared edge), which the separating-axis test then sees. Shrinking also separates a
// contact along a line that starts at a shared vertex (two fans of a non-manifold vertex of a
// voxel surface, one lying on the other's plane), so triangles with one shared vertex are also
// tested exactly: they meet beyond it exactly when the edge opposite it in one triangle meets
// the other triangle (the intersection is convex and contains the shared vertex, so its far end
// lies on an opposite edge).
inline bool overlap_beyond_contact(const std::array<Vector3, 3>& first, const std::array<std::uint32_t, 3>& first_vertices,
                            const Vector3* second, const std::uint32_t* second_vertices) {
  int shared_vertices = 0, first_mask = 0, second_mask = 0;
  bool same_positions = true;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (first_vertices[i] == second_vertices[j]) {
        ++shared_vertices;
        first_mask |= 1 << i;
        second_mask |= 1 << j;
        same_positions = same_positions && first[i] == second[j];
      }
    }
  }
  if (shared_vertices == 0) return triangles_overlap(first.data(), second);
  if ((shared_vertices == 1 || shared_vertices == 2) && same_positions &&
      (clearly_apart_at_contact(first.data(), first_mask, second, second_mask) ||
       (shared_vertices == 1 && clearly_apart_at_contact(second, second_mask, first.data(), first_mask)))) {
    return false;
  }
  if (shared_vertices == 1) {
    const int first_shared = std::countr_zero(static_cast<unsigned>(first_mask));
    const int second_shared = std::countr_zero(static_cast<unsigned>(second_mask));
    const Vector3 &p = first[(first_shared + 1) % 3], &q = first[(first_shared + 2) % 3];
    const Vector3 &r = second[(second_shared + 1) % 3], &s = second[(second_shared + 2) % 3];
    if (segment_meets_triangle(p, q, second[0], second[1], second[2]) ||
        segment_meets_triangle(r, s, first[0], first[1], first[2])) {
      return true;
    }
  }
  constexpr double kShrink = 1e-4;
  const Vector3 first_centre = (first[0] + first[1] + first[2]) / 3.0;
  const Vector3 second_centre = (second[0] + second[1] + second[2]) / 3.0;
  Vector3 a[3], b[3];
  for (int i = 0; i < 3; ++i) {
    a[i] = first[i] + kShrink * (first_centre - first[i]);
    b[i] = second[i] + kShrink * (second_centre - second[i]);
  }
  return triangles_overlap(a, b);
}

}  // namespace anatomesh
