// Tetrahedral meshes written inline for the volume format tests.
#pragma once

#include <algorithm>
#include <array>
#include <map>
#include <utility>

#include "anatomesh/core/tet_mesh.h"

namespace anatomesh::testing {

// Two unit cubes side by side along x, each cut into the 6 Kuhn tetrahedra around its main
// diagonal (conforming across the shared face); region 1 on the left, region 2 on the right.
// Boundary triangles are the tet faces used once, oriented outward, labelled by the side they
// lie on: 11 (x = 0), 12 (x = 2), 13 (y = 0), 14 (y = 1), 15 (z = 0), 16 (z = 1).
inline TetMesh make_two_region_bar() {
  TetMesh mesh;
  const auto point_index = [](int i, int j, int k) { return static_cast<std::uint32_t>(i + 3 * (j + 2 * k)); };
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 3; ++i) mesh.points.push_back({double(i), double(j), double(k)});
  const int permutations[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int cube = 0; cube < 2; ++cube) {
    for (const auto& order : permutations) {
      int corner[3] = {cube, 0, 0};
      std::array<std::uint32_t, 4> tet{};
      tet[0] = point_index(corner[0], corner[1], corner[2]);
      for (int step = 0; step < 3; ++step) {
        ++corner[order[step]];
        tet[step + 1] = point_index(corner[0], corner[1], corner[2]);
      }
      const auto& p = mesh.points;
      if (tetrahedron_signed_volume(p[tet[0]], p[tet[1]], p[tet[2]], p[tet[3]]) < 0) std::swap(tet[2], tet[3]);
      mesh.tetrahedra.push_back(tet);
      mesh.region_labels.push_back(cube + 1);
    }
  }
  // Faces of tet with vertices (a b c d) opposite each vertex, oriented outward.
  std::map<std::array<std::uint32_t, 3>, std::pair<std::array<std::uint32_t, 3>, int>> faces;
  for (const auto& tet : mesh.tetrahedra) {
    const std::array<std::array<std::uint32_t, 3>, 4> oriented{{{tet[1], tet[2], tet[3]}, {tet[0], tet[3], tet[2]},
                                                                {tet[0], tet[1], tet[3]}, {tet[0], tet[2], tet[1]}}};
    for (const auto& face : oriented) {
      auto key = face;
      std::sort(key.begin(), key.end());
      auto [it, inserted] = faces.try_emplace(key, face, 0);
      ++it->second.second;
    }
  }
  for (const auto& [key, value] : faces) {
    if (value.second != 1) continue;
    const auto& face = value.first;
    const Vector3 centre = (mesh.points[face[0]] + mesh.points[face[1]] + mesh.points[face[2]]) / 3.0;
    int label = 0;
    if (centre.x == 0) label = 11;
    else if (centre.x == 2) label = 12;
    else if (centre.y == 0) label = 13;
    else if (centre.y == 1) label = 14;
    else if (centre.z == 0) label = 15;
    else label = 16;
    mesh.boundary_triangles.push_back(face);
    mesh.boundary_labels.push_back(label);
  }
  return mesh;
}

}  // namespace anatomesh::testing
