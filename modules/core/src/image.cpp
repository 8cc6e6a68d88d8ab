// Voxel-to-physical mapping with the full direction matrix (physical = origin + D·diag(spacing)·index).
#include "anatomesh/core/image.h"

#include <cmath>
#include <string>

#include "anatomesh/core/error.h"

namespace anatomesh {
namespace {

double determinant3(const std::array<double, 9>& m) {
  return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6]);
}

}  // namespace

Vector3 Image::index_to_physical(const Vector3& index) const {
  const Vector3 scaled{index.x * spacing.x, index.y * spacing.y, index.z * spacing.z};
  const auto& d = direction;
  return origin + Vector3{d[0] * scaled.x + d[1] * scaled.y + d[2] * scaled.z,
                          d[3] * scaled.x + d[4] * scaled.y + d[5] * scaled.z,
                          d[6] * scaled.x + d[7] * scaled.y + d[8] * scaled.z};
}

Vector3 Image::physical_to_index(const Vector3& physical) const {
  // Invert D by its adjugate: D is tiny and usually orthonormal, but need not be.
  const auto& m = direction;
  const double det = determinant3(m);
  const std::array<double, 9> inverse{
      (m[4] * m[8] - m[5] * m[7]) / det, (m[2] * m[7] - m[1] * m[8]) / det, (m[1] * m[5] - m[2] * m[4]) / det,
      (m[5] * m[6] - m[3] * m[8]) / det, (m[0] * m[8] - m[2] * m[6]) / det, (m[2] * m[3] - m[0] * m[5]) / det,
      (m[3] * m[7] - m[4] * m[6]) / det, (m[1] * m[6] - m[0] * m[7]) / det, (m[0] * m[4] - m[1] * m[3]) / det};
  const Vector3 r = physical - origin;
  const Vector3 scaled{inverse[0] * r.x + inverse[1] * r.y + inverse[2] * r.z,
                       inverse[3] * r.x + inverse[4] * r.y + inverse[5] * r.z,
                       inverse[6] * r.x + inverse[7] * r.y + inverse[8] * r.z};
  return {scaled.x / spacing.x, scaled.y / spacing.y, scaled.z / spacing.z};
}

double Image::voxel_diagonal() const { return norm(spacing); }

void validate_image(const Image& image, const char* what) {
  const std::string name(what);
  if (image.size[0] == 0 || image.size[1] == 0 || image.size[2] == 0) {
    throw Error(name + ": image has an empty dimension (" + std::to_string(image.size[0]) + "x" +
                std::to_string(image.size[1]) + "x" + std::to_string(image.size[2]) + ")");
  }
  if (image.values.size() != image.voxel_count()) {
    throw Error(name + ": image holds " + std::to_string(image.values.size()) + " values for " +
                std::to_string(image.voxel_count()) + " voxels");
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (!(image.spacing[axis] > 0.0) || !std::isfinite(image.spacing[axis])) {
      throw Error(name + ": spacing along axis " + std::to_string(axis) + " is " + std::to_string(image.spacing[axis]) +
                  " mm; it must be positive");
    }
  }
  if (std::abs(determinant3(image.direction)) < 1e-9) {
    throw Error(name + ": direction matrix is singular");
  }
}

}  // namespace anatomesh
