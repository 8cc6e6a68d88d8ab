// Vessel-like test surfaces written inline: an open tube (a straight vessel cut at both ends).
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include "anatomesh/core/surface_mesh.h"

namespace anatomesh::testing {

// A cylinder wall of `radius` along z from 0 to `length`, `segments` around, rings about one
// segment apart, triangles labelled 1 and oriented outwards; both ends open.
inline SurfaceMesh make_open_tube(double radius, double length, int segments) {
  const double edge = 2.0 * std::numbers::pi * radius / segments;
  const int rings = std::max(2, static_cast<int>(std::lround(length / edge)) + 1);
  std::vector<Vector3> positions;
  for (int k = 0; k < rings; ++k) {
    for (int j = 0; j < segments; ++j) {
      // Alternate rings turn by half a segment, so the wall triangles are nearly equilateral.
      const double angle = 2.0 * std::numbers::pi * (j + 0.5 * (k % 2)) / segments;
      positions.push_back({radius * std::cos(angle), radius * std::sin(angle), length * k / (rings - 1)});
    }
  }
  auto index = [&](int k, int j) { return static_cast<std::uint32_t>(k * segments + (j % segments + segments) % segments); };
  std::vector<TriangleVertices> triangles;
  for (int k = 0; k + 1 < rings; ++k) {
    for (int j = 0; j < segments; ++j) {
      // (p, p + tangent, p + axis) is outward: tangent x axis = radial.
      if (k % 2 == 0) {
        triangles.push_back({index(k, j), index(k, j + 1), index(k + 1, j)});
        triangles.push_back({index(k, j + 1), index(k + 1, j + 1), index(k + 1, j)});
      } else {
        triangles.push_back({index(k, j), index(k + 1, j + 1), index(k + 1, j)});
        triangles.push_back({index(k, j), index(k, j + 1), index(k + 1, j + 1)});
      }
    }
  }
  return SurfaceMesh::from_triangles(std::move(positions), triangles, std::vector<std::int32_t>(triangles.size(), 1), "tube");
}

}  // namespace anatomesh::testing
