// Private to the volume module: gives TetGen's subdomains the labels of the surface patches facing into them.
#pragma once

#include "anatomesh/core/logger.h"
#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/core/tet_mesh.h"
#include "tetgen_process.h"

namespace anatomesh::volume_detail {

// `mesh` is TetGen's output adopted by the caller: positive tetrahedra, boundary
// triangles equal to `input.triangles` (their orientation), region_labels holding TetGen's
// subdomain numbers.  Every patch of equally labelled triangles (connected through shared
// edges) votes, with its area, for the subdomain on its inner side (against the normal);
// a subdomain takes the label with the largest vote, ties going to the smaller label.
// A subdomain no patch faces into is a hole when the winding number of `surface` is ~0
// inside it (an enclosed cavity): its tetrahedra, and the interior points only they use,
// are removed.  Otherwise (an inside-out shell) it takes the label of the patches facing
// it from outside, or 0, with a warning.
void label_regions(TetMesh& mesh, const TetGenInput& input, const SurfaceMesh& surface, const Logger& logger);

}  // namespace anatomesh::volume_detail
