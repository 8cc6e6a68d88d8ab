// A symmetric 3x3 tensor, stored as its six distinct entries: the Riemannian metric of METHOD.md §3.
#pragma once

#include "anatomesh/core/vector3.h"

namespace anatomesh {

struct SymmetricMatrix3 {
  double xx = 1.0, xy = 0.0, xz = 0.0, yy = 1.0, yz = 0.0, zz = 1.0;

  static constexpr SymmetricMatrix3 identity() { return {}; }
  static constexpr SymmetricMatrix3 isotropic(double size) {
    const double value = 1.0 / (size * size);
    return {value, 0.0, 0.0, value, 0.0, value};
  }

  constexpr Vector3 operator*(const Vector3& v) const {
    return {xx * v.x + xy * v.y + xz * v.z, xy * v.x + yy * v.y + yz * v.z,
            xz * v.x + yz * v.y + zz * v.z};
  }
  // vᵀ M v: the squared length of v in this metric.
  constexpr double quadratic_form(const Vector3& v) const { return dot(v, (*this) * v); }
  constexpr double determinant() const {
    return xx * (yy * zz - yz * yz) - xy * (xy * zz - yz * xz) + xz * (xy * yz - yy * xz);
  }
  friend constexpr bool operator==(const SymmetricMatrix3&, const SymmetricMatrix3&) = default;
};

}  // namespace anatomesh
