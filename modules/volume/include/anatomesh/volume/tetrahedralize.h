// Tetrahedral meshing of a closed, labelled triangle surface with TetGen, keeping the surface as is.
#pragma once

#include <cstddef>
#include <string>

#include "anatomesh/core/logger.h"
#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/core/tet_mesh.h"
#include "anatomesh/verification/quality.h"

namespace anatomesh {

struct VolumeOptions {
  // The three bounds below drive TetGen's Delaunay refinement, which splits an offending
  // tetrahedron at its circumcentre.  Because the surface is kept (-Y), a split whose point
  // would encroach on a surface triangle is refused, so a tetrahedron resting on a coarse
  // surface triangle can stay out of bounds: the bounds hold where the surface triangles
  // are fine compared with them.  Bounds not met are logged as warnings and can be read
  // from VolumeReport::quality.
  //
  // Radius-edge ratio bound (circumradius / shortest edge; TetGen -q's first value); >= 1.0,
  // or 0 to switch quality refinement off.  Measured to hold on smooth test surfaces.
  double quality = 1.5;
  // TetGen 1.5's -q second value: tetrahedra with a dihedral angle below it (degrees) are
  // also split.  A target, not a guarantee (refused splits leave some slightly below it);
  // TetGen may not terminate for large values, hence [0, 18].  Ignored when quality is 0.
  double min_dihedral_deg = 10.0;
  // Volume bound on every tetrahedron (TetGen -a), mm³; 0 = no bound.
  double max_volume_mm3 = 0.0;
  // TetGen runs in a child process that is killed after this many seconds; > 0.
  double timeout_seconds = 600.0;
  // Check the surface first (closed, manifold, no degenerate, duplicate or crossing
  // triangles) and refuse it with a message naming the elements.  Without the check a bad
  // surface makes TetGen fail; that failure is still reported as an Error.
  bool preflight = true;
};

struct VolumeReport {
  std::string tetgen_switches;
  TetQualityReport quality;
  double seconds = 0.0;                     // wall time of the whole call
  double tetgen_seconds = 0.0;              // of which TetGen's child process
  std::size_t surface_triangle_count = 0;
  std::size_t steiner_point_count = 0;      // points TetGen added (all inside the volume)
};

// Meshes the volume enclosed by `surface` (closed, consistently oriented outwards; one or
// several disjoint or nested shells).  The surface triangles are kept exactly (no Steiner
// points on them): the boundary triangles of the result are the surface's live triangles
// in slot order, with their vertex order and labels, and the first points are the
// surface vertices they use, in slot order.  Tetrahedra are positively oriented.
//
// Region labels, one region per triangle label: TetGen numbers the enclosed subdomains
// (-A), and every connected patch of equally labelled triangles lends its label to the
// subdomain on its inner side (against the normal), weighted by its area.  So nested
// shells labelled 1 (outer) and 2 (inner) give a region 1 between them and a region 2
// inside the inner one; a single vessel with inlet, outlet and wall labels is one region
// with the label of the largest of them (the wall).  An enclosed cavity (a shell oriented
// inwards inside another, winding number 0) is left empty.
//
// Throws Error on invalid options, a surface that fails the pre-flight check, a TetGen
// failure (error code, abort, crash or timeout; the message gives TetGen's switches and
// its last output), or a result that does not keep the surface.
TetMesh tetrahedralize_surface(const SurfaceMesh& surface, const VolumeOptions& options,
                               VolumeReport* report = nullptr, const Logger& logger = null_logger());

}  // namespace anatomesh
