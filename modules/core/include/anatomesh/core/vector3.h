// A plain 3-vector of doubles with the handful of operations geometry code needs.
#pragma once

#include <cmath>

namespace anatomesh {

struct Vector3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;

  constexpr double& operator[](int axis) { return axis == 0 ? x : (axis == 1 ? y : z); }
  constexpr double operator[](int axis) const { return axis == 0 ? x : (axis == 1 ? y : z); }

  constexpr Vector3& operator+=(const Vector3& other) {
    x += other.x; y += other.y; z += other.z;
    return *this;
  }
  constexpr Vector3& operator-=(const Vector3& other) {
    x -= other.x; y -= other.y; z -= other.z;
    return *this;
  }
  constexpr Vector3& operator*=(double scale) {
    x *= scale; y *= scale; z *= scale;
    return *this;
  }
  friend constexpr bool operator==(const Vector3&, const Vector3&) = default;
};

constexpr Vector3 operator+(Vector3 a, const Vector3& b) { return a += b; }
constexpr Vector3 operator-(Vector3 a, const Vector3& b) { return a -= b; }
constexpr Vector3 operator-(const Vector3& a) { return {-a.x, -a.y, -a.z}; }
constexpr Vector3 operator*(Vector3 a, double s) { return a *= s; }
constexpr Vector3 operator*(double s, Vector3 a) { return a *= s; }
constexpr Vector3 operator/(Vector3 a, double s) { return a *= (1.0 / s); }

constexpr double dot(const Vector3& a, const Vector3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vector3 cross(const Vector3& a, const Vector3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
constexpr double squared_norm(const Vector3& a) { return dot(a, a); }
inline double norm(const Vector3& a) { return std::sqrt(dot(a, a)); }
inline double distance(const Vector3& a, const Vector3& b) { return norm(a - b); }

// Returns the zero vector for a zero input rather than NaNs: callers treat a
// degenerate direction as "no direction".
inline Vector3 normalized(const Vector3& a) {
  const double length = norm(a);
  return length > 0.0 ? a / length : Vector3{};
}

// Component-wise min/max, for bounding boxes.
inline Vector3 component_min(const Vector3& a, const Vector3& b) {
  return {std::fmin(a.x, b.x), std::fmin(a.y, b.y), std::fmin(a.z, b.z)};
}
inline Vector3 component_max(const Vector3& a, const Vector3& b) {
  return {std::fmax(a.x, b.x), std::fmax(a.y, b.y), std::fmax(a.z, b.z)};
}

}  // namespace anatomesh
