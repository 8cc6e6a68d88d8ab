// What a GeometricSupport holds: the reference mesh, one quartic Gregory patch per triangle, the
// shared cubic edge curves, the per-corner normals and a bounding-volume hierarchy of the flat
// triangles for the closest-point search. Internal to modules/support.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "anatomesh/support/geometric_support.h"

namespace anatomesh {

// Control net of one quartic triangular Gregory patch in the triangle's slot order.
// Edge s is the edge opposite slot s, from slot (s+1)%3 to slot (s+2)%3 (the corner convention).
struct GregoryPatch {
  std::array<Vector3, 3> corner;                     // the vertices
  std::array<std::array<Vector3, 3>, 3> edge;        // edge[s][j-1]: degree-4 points e_1..e_3 of edge s
  // interior[a][s]: the interior point with multi-index 2 at slot a, in the version that edge s
  // (s != a) sees; the blend weights make it exact on edge s. interior[a][a] is unused.
  std::array<std::array<Vector3, 3>, 3> interior;
};

// Result of evaluating a patch: position and the partial derivatives in the parameters
// u = λ1, v = λ2 (λ0 = 1 − u − v).
struct PatchSample {
  Vector3 position;
  Vector3 du;
  Vector3 dv;
};

PatchSample evaluate_patch(const GregoryPatch& patch, const std::array<double, 3>& lambda);

// Cubic Bézier curve value and derivative.
inline Vector3 cubic_point(const Vector3& p0, const Vector3& p1, const Vector3& p2, const Vector3& p3, double t) {
  const double s = 1.0 - t;
  return (s * s * s) * p0 + (3.0 * s * s * t) * p1 + (3.0 * s * t * t) * p2 + (t * t * t) * p3;
}
inline Vector3 cubic_derivative(const Vector3& p0, const Vector3& p1, const Vector3& p2, const Vector3& p3, double t) {
  const double s = 1.0 - t;
  return (3.0 * s * s) * (p1 - p0) + (6.0 * s * t) * (p2 - p1) + (3.0 * t * t) * (p3 - p2);
}

struct BoundingBox {
  Vector3 min{1e300, 1e300, 1e300};
  Vector3 max{-1e300, -1e300, -1e300};
  void extend(const Vector3& p) {
    min = component_min(min, p);
    max = component_max(max, p);
  }
  void extend(const BoundingBox& b) {
    min = component_min(min, b.min);
    max = component_max(max, b.max);
  }
  double squared_distance(const Vector3& p) const {
    double sum = 0.0;
    for (int axis = 0; axis < 3; ++axis) {
      const double below = min[axis] - p[axis], above = p[axis] - max[axis];
      const double gap = below > 0.0 ? below : (above > 0.0 ? above : 0.0);
      sum += gap * gap;
    }
    return sum;
  }
};

// A node covers triangles order[first, first + count) when it is a leaf (count > 0), otherwise
// its children are nodes `first` and `first + 1`.
struct HierarchyNode {
  BoundingBox box;
  std::uint32_t first = 0;
  std::uint32_t count = 0;
};

struct GeometricSupport::Data {
  SurfaceMesh mesh;
  SupportOptions options;
  SupportReport report;
  std::vector<GregoryPatch> patches;               // per triangle slot
  std::vector<std::array<Vector3, 2>> curve;       // per corner: inner cubic points of its edge, next→prev
  std::vector<Vector3> corner_normals;             // per corner
  std::vector<std::uint32_t> vertex_corner_offsets;  // CSR: corners at each vertex (every fan)
  std::vector<std::uint32_t> vertex_corners;
  std::vector<HierarchyNode> nodes;
  std::vector<std::uint32_t> node_triangles;       // triangle ids in leaf order
};

// Builds the hierarchy over the live triangles of data.mesh (in closest_point.cpp).
void build_triangle_hierarchy(GeometricSupport::Data& data);

}  // namespace anatomesh
