// Private helpers of the verification module: a surface's live triangles as plain arrays, and a union-find.
#pragma once

#include <cstdint>
#include <numeric>
#include <vector>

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

// Union-find with path halving and union by size.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t count) : parent_(count), size_(count, 1) {
    std::iota(parent_.begin(), parent_.end(), std::uint32_t{0});
  }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
  }

 private:
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint32_t> size_;
};

}  // namespace anatomesh::verification_detail
