// Exactly placed analytic test surfaces with their true principal curvatures, for the metric tests.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include "anatomesh/core/surface_mesh.h"
#include "test_support.h"

namespace anatomesh::testing {

struct TrueCurvatures {
  double curvature_min = 0.0;  // signed like PrincipalCurvatures: convex positive
  double curvature_max = 0.0;
  Vector3 direction_max;       // unit tangent of curvature_max (zero when umbilic)
};

// Open cylinder of radius r about z, from z = 0 to height, `segments` around and rows chosen to
// make the triangles close to equilateral; vertices exactly on the cylinder.
inline SurfaceMesh make_cylinder(int segments, double radius, double height) {
  const double step = 2.0 * std::numbers::pi * radius / segments;
  const int rows = std::max(1, static_cast<int>(std::lround(height / (step * std::sqrt(3.0) / 2.0))));
  std::vector<Vector3> points;
  std::vector<TriangleVertices> triangles;
  for (int j = 0; j <= rows; ++j) {
    for (int i = 0; i < segments; ++i) {
      // Alternate rows shifted by half a step: near-equilateral triangles, valence 6 inside.
      const double angle = 2.0 * std::numbers::pi * (i + 0.5 * (j % 2)) / segments;
      points.push_back({radius * std::cos(angle), radius * std::sin(angle), height * j / rows});
    }
  }
  auto index = [&](int i, int j) { return static_cast<std::uint32_t>(j * segments + (i % segments + segments) % segments); };
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < segments; ++i) {
      if (j % 2 == 0) {
        triangles.push_back({index(i, j), index(i + 1, j), index(i, j + 1)});
        triangles.push_back({index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)});
      } else {
        triangles.push_back({index(i, j), index(i + 1, j + 1), index(i, j + 1)});
        triangles.push_back({index(i, j), index(i + 1, j), index(i + 1, j + 1)});
      }
    }
  }
  return SurfaceMesh::from_triangles(std::move(points), triangles);
}

inline TrueCurvatures cylinder_curvatures(const Vector3& p, double radius) {
  return {0.0, 1.0 / radius, normalized(Vector3{-p.y, p.x, 0.0})};
}

// The icosphere's vertices mapped onto the ellipsoid x²/a² + y²/b² + z²/c² = 1.
inline SurfaceMesh make_ellipsoid(int subdivisions, double a, double b, double c) {
  SurfaceMesh sphere = make_icosphere(subdivisions, 1.0);
  for (std::uint32_t i = 0; i < sphere.vertex_slot_count(); ++i) {
    const Vector3 p = sphere.position(VertexId(i));
    sphere.set_position(VertexId(i), {a * p.x, b * p.y, c * p.z});
  }
  return sphere;
}

// From the Gaussian and mean curvature of the ellipsoid at p:
// K = 1/(a²b²c² s⁴), |H| = |a²+b²+c² − |p|²| / (2 a²b²c² s³), s² = x²/a⁴ + y²/b⁴ + z²/c⁴.
inline TrueCurvatures ellipsoid_curvatures(const Vector3& p, double a, double b, double c) {
  const double abc2 = a * a * b * b * c * c;
  const double s = std::sqrt(p.x * p.x / (a * a * a * a) + p.y * p.y / (b * b * b * b) + p.z * p.z / (c * c * c * c));
  const double gaussian = 1.0 / (abc2 * s * s * s * s);
  const double mean = std::fabs(a * a + b * b + c * c - squared_norm(p)) / (2.0 * abc2 * s * s * s);
  const double root = std::sqrt(std::max(0.0, mean * mean - gaussian));
  return {mean - root, mean + root, {}};
}

// Torus of make_torus(major_segments, minor_segments, R, r): at tube angle φ the curvatures are
// 1/r (around the tube) and cos φ/(R + r cos φ) (around the axis), cos φ = (ρ − R)/r, ρ = |p_xy|.
inline TrueCurvatures torus_curvatures(const Vector3& p, double major_radius, double minor_radius) {
  const double rho = std::hypot(p.x, p.y);
  const double cos_phi = (rho - major_radius) / minor_radius;
  const double around_axis = cos_phi / (major_radius + minor_radius * cos_phi);
  const double around_tube = 1.0 / minor_radius;
  return {std::min(around_axis, around_tube), std::max(around_axis, around_tube), {}};
}

}  // namespace anatomesh::testing
