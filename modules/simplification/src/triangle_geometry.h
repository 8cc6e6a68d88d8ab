// Small geometric kernels of the simplifier: closest point on a triangle, shape quality, and a
// floating-point triangle-triangle overlap test for the local self-intersection guard.
#pragma once

#include <algorithm>
#include <cmath>

#include "anatomesh/core/vector3.h"

namespace anatomesh::simplification {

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

}  // namespace anatomesh::simplification
