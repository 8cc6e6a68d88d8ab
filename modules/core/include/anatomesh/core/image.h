// A scalar voxel image in physical (patient) coordinates, millimetres, with the full direction matrix.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "anatomesh/core/vector3.h"

namespace anatomesh {

// Voxel values are stored as float: exact for label maps up to 2^24 and for the
// 16-bit grey levels of CT/MRI, at half the memory of double.
struct Image {
  std::array<std::size_t, 3> size{0, 0, 0};     // voxels along i, j, k (i fastest in memory)
  Vector3 spacing{1.0, 1.0, 1.0};              // mm between voxel centres along i, j, k
  Vector3 origin{0.0, 0.0, 0.0};               // physical position of voxel (0,0,0), mm
  // Row-major direction cosines: column c is the physical direction of index axis c.
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::vector<float> values;                    // size[0]*size[1]*size[2] voxels

  std::size_t voxel_count() const { return size[0] * size[1] * size[2]; }
  std::size_t linear_index(std::size_t i, std::size_t j, std::size_t k) const {
    return i + size[0] * (j + size[1] * k);
  }
  float at(std::size_t i, std::size_t j, std::size_t k) const { return values[linear_index(i, j, k)]; }

  // physical = origin + D · diag(spacing) · index; continuous indices are allowed.
  Vector3 index_to_physical(const Vector3& index) const;
  Vector3 physical_to_index(const Vector3& physical) const;
  // Length of one voxel's diagonal, mm: the natural tolerance unit for extracted surfaces.
  double voxel_diagonal() const;
};

// Checks sizes, positive spacing and an invertible direction matrix; throws Error naming `what`.
void validate_image(const Image& image, const char* what);

}  // namespace anatomesh
