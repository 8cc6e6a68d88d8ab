// A tetrahedral mesh: points, tetrahedra with a region label, boundary triangles with a face label.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "anatomesh/core/vector3.h"

namespace anatomesh {

struct TetMesh {
  std::vector<Vector3> points;                              // mm
  std::vector<std::array<std::uint32_t, 4>> tetrahedra;    // positive orientation (see below)
  std::vector<std::int32_t> region_labels;                 // one per tetrahedron
  std::vector<std::array<std::uint32_t, 3>> boundary_triangles;  // faces on the surface
  std::vector<std::int32_t> boundary_labels;               // one per boundary triangle (face id)

  // Checks index ranges, column sizes and that every tetrahedron has positive volume,
  // det[p1-p0, p2-p0, p3-p0] > 0; empty string when valid, else the first violation.
  std::string validate() const;
};

double tetrahedron_signed_volume(const Vector3& p0, const Vector3& p1, const Vector3& p2, const Vector3& p3);

}  // namespace anatomesh
