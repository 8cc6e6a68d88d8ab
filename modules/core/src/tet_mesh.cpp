// Invariant checks for TetMesh.
#include "anatomesh/core/tet_mesh.h"

#include <string>

namespace anatomesh {

double tetrahedron_signed_volume(const Vector3& p0, const Vector3& p1, const Vector3& p2, const Vector3& p3) {
  return dot(p1 - p0, cross(p2 - p0, p3 - p0)) / 6.0;
}

std::string TetMesh::validate() const {
  const std::size_t point_count = points.size();
  if (region_labels.size() != tetrahedra.size()) {
    return "tetrahedra and region labels differ in count (" + std::to_string(tetrahedra.size()) + " vs " +
           std::to_string(region_labels.size()) + ")";
  }
  if (boundary_labels.size() != boundary_triangles.size()) {
    return "boundary triangles and labels differ in count (" + std::to_string(boundary_triangles.size()) + " vs " +
           std::to_string(boundary_labels.size()) + ")";
  }
  for (std::size_t t = 0; t < tetrahedra.size(); ++t) {
    for (std::uint32_t v : tetrahedra[t]) {
      if (v >= point_count) return "tetrahedron " + std::to_string(t) + " references point " + std::to_string(v) + " of " + std::to_string(point_count);
    }
    const auto& tet = tetrahedra[t];
    if (!(tetrahedron_signed_volume(points[tet[0]], points[tet[1]], points[tet[2]], points[tet[3]]) > 0.0)) {
      return "tetrahedron " + std::to_string(t) + " has non-positive volume";
    }
  }
  for (std::size_t t = 0; t < boundary_triangles.size(); ++t) {
    for (std::uint32_t v : boundary_triangles[t]) {
      if (v >= point_count) return "boundary triangle " + std::to_string(t) + " references point " + std::to_string(v) + " of " + std::to_string(point_count);
    }
  }
  return {};
}

}  // namespace anatomesh
