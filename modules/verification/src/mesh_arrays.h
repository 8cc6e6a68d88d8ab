// Private helpers of the verification module: a surface's live triangles as plain arrays, and a union-find.
#pragma once

#include <cstdint>
#include <numeric>
#include <vector>

#include "anatomesh/core/disjoint_sets.h"
#include "anatomesh/core/surface_mesh.h"

namespace anatomesh::verification_detail {

// The live triangles of a mesh, in slot order, with their slot ids.
struct LiveTriangles {
  std::vector<std::uint32_t> ids;           // triangle slot index
  std::vector<TriangleVertices> vertices;   // vertex slot indices
};

inline LiveTriangles live_triangles(const SurfaceMesh& mesh) {
  LiveTriangles live;
  live.ids.reserve(mesh.triangle_count());
  live.vertices.reserve(mesh.triangle_count());
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    live.ids.push_back(t);
    live.vertices.push_back(mesh.triangle(TriangleId(t)));
  }
  return live;
}


}  // namespace anatomesh::verification_detail
