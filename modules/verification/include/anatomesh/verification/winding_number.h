// The generalized winding number of a surface at a point (Jacobson et al. 2013): an inside test.
#pragma once

#include <span>

#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/core/vector3.h"

namespace anatomesh {

// Sum of the signed solid angles of the live triangles seen from `point`, divided by 4π
// (van Oosterom & Strackee's formula).  For a closed, outward-oriented surface it is 1
// inside, 0 outside, 2 inside two nested shells; it degrades gracefully on open
// surfaces.  Undefined (a large value) for points on the surface.  O(triangles).
double winding_number(const SurfaceMesh& mesh, const Vector3& point);
// The same over a triangle list (indices into positions), for surfaces no SurfaceMesh holds.
double winding_number(std::span<const Vector3> positions, std::span<const TriangleVertices> triangles, const Vector3& point);

}  // namespace anatomesh
