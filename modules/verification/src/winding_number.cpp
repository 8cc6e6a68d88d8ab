// The generalized winding number of a triangle surface at a point, from signed solid angles.
#include "anatomesh/verification/winding_number.h"

#include <cmath>
#include <numbers>

namespace anatomesh {

double winding_number(const SurfaceMesh& mesh, const Vector3& point) {
  double solid_angle_sum = 0.0;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    const auto v = mesh.triangle(TriangleId(t));
    const Vector3 a = mesh.position(VertexId(v[0])) - point;
    const Vector3 b = mesh.position(VertexId(v[1])) - point;
    const Vector3 c = mesh.position(VertexId(v[2])) - point;
    const double la = norm(a), lb = norm(b), lc = norm(c);
    // van Oosterom & Strackee (1983): tan(Ω/2) = a·(b×c) / (|a||b||c| + (a·b)|c| + (a·c)|b| + (b·c)|a|).
    const double numerator = dot(a, cross(b, c));
    const double denominator = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
    solid_angle_sum += 2.0 * std::atan2(numerator, denominator);
  }
  return solid_angle_sum / (4.0 * std::numbers::pi);
}

}  // namespace anatomesh
