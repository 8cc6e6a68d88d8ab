// The generalized winding number of a triangle surface at a point, from signed solid angles.
#include "anatomesh/verification/winding_number.h"

#include <cmath>
#include <numbers>

namespace anatomesh {

namespace {

double solid_angle(const Vector3& p0, const Vector3& p1, const Vector3& p2, const Vector3& point) {
  const Vector3 a = p0 - point, b = p1 - point, c = p2 - point;
  const double la = norm(a), lb = norm(b), lc = norm(c);
  // van Oosterom & Strackee (1983): tan(Ω/2) = a·(b×c) / (|a||b||c| + (a·b)|c| + (a·c)|b| + (b·c)|a|).
  const double numerator = dot(a, cross(b, c));
  const double denominator = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
  return 2.0 * std::atan2(numerator, denominator);
}

}  // namespace

double winding_number(const SurfaceMesh& mesh, const Vector3& point) {
  double solid_angle_sum = 0.0;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    const auto v = mesh.triangle(TriangleId(t));
    solid_angle_sum += solid_angle(mesh.position(VertexId(v[0])), mesh.position(VertexId(v[1])), mesh.position(VertexId(v[2])), point);
  }
  return solid_angle_sum / (4.0 * std::numbers::pi);
}

double winding_number(std::span<const Vector3> positions, std::span<const TriangleVertices> triangles, const Vector3& point) {
  double solid_angle_sum = 0.0;
  for (const TriangleVertices& v : triangles) solid_angle_sum += solid_angle(positions[v[0]], positions[v[1]], positions[v[2]], point);
  return solid_angle_sum / (4.0 * std::numbers::pi);
}

}  // namespace anatomesh
