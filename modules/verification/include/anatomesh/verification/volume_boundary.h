// Checks that a tetrahedral mesh's boundary triangles are exactly the triangles of a given surface.
#pragma once

#include <string>

#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/core/tet_mesh.h"

namespace anatomesh {

// Returns "" when all of these hold, otherwise the first violation, naming the elements:
//  * every boundary triangle of `volume` is a face of one of its tetrahedra, and every
//    tetrahedron face that belongs to a single tetrahedron (the hull of the volume) is a
//    boundary triangle;
//  * the boundary triangles, taken as triangles of point positions (orientation ignored)
//    with their labels, are the same multiset as the live triangles of `surface` with
//    their labels (positions compared exactly).
std::string compare_volume_boundary(const TetMesh& volume, const SurfaceMesh& surface);

}  // namespace anatomesh
