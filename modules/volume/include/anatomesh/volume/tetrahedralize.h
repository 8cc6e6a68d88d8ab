// Tetrahedral meshing of a closed, labelled triangle surface with TetGen, keeping the surface as is.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "anatomesh/core/error.h"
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
  // Volume gradation G (METHOD.md §6, the paper's "dilution"): the target edge length grows
  // away from the surface as h(x) = min over surface vertices s of h(s) + (G - 1)·|x - s|, so
  // two neighbouring edges differ by at most a factor G.  It is imposed in a second TetGen run
  // (-m) on a background mesh (the first run's tetrahedra) carrying h; TetGen interpolates h
  // there and refines every tetrahedron that is too large for it.  G in [1, 10]; 0 = off (one
  // TetGen run, whose Delaunay refinement grades by the radius-edge bound alone).
  double gradation = 1.3;
  // Target edge length at every live surface vertex, mm, in slot order of the vertices (one
  // per vertex slot; dead slots ignored), e.g. from a surface metric.  Empty: the mean length
  // of the edges at the vertex, which is what the surface mesh already realises.  A size below
  // a quarter of the vertex's shortest edge is raised to that (VolumeReport::surface_sizes_raised).
  std::vector<double> surface_sizes;
  // TetGen -O: the level of its mesh optimisation (edge/face flips, vertex smoothing that
  // removes slivers), 0 (none) to 10; TetGen's default is 2.
  int optimization_level = 2;
  // After TetGen: move the interior points of tetrahedra still below min_dihedral_deg to raise
  // their smallest dihedral angle (surface points never move; radius-edge stays within
  // `quality`).  TetGen's -q dihedral value is a target it misses on a handful of
  // tetrahedra; this post-pass removes most of those.  Only with quality refinement on.
  bool repair_slivers = true;
};

// Edges grouped by their depth (distance of their midpoint to the nearest surface vertex,
// through the size field's nearest-seed propagation), to show that sizes grow inward.
struct SizeBand {
  double depth_min_mm = 0.0;
  double depth_max_mm = 0.0;
  std::size_t edge_count = 0;
  double mean_edge_length_mm = 0.0;
  double mean_target_size_mm = 0.0;  // of the size field h at the edges' midpoints
};

// Raised by the pre-flight check: the message names the problems and examples, and
// `offending_triangles` lists every triangle concerned (slot ids of the input surface) with a
// bit set of the problems it has, so a caller can write them to a file the user can open.
enum SurfaceProblem : std::uint32_t {
  kProblemOpenEdge = 1 << 0,            // the triangle has an edge of one triangle only
  kProblemNonManifoldVertex = 1 << 1,   // a corner where separate fans meet
  kProblemDegenerate = 1 << 2,          // zero area
  kProblemDuplicate = 1 << 3,           // the same three vertices as another triangle
  kProblemSelfIntersection = 1 << 4,    // crosses another triangle
  kProblemOrientation = 1 << 5,         // in a component not consistently oriented
};
class SurfaceRejectedError : public Error {
 public:
  struct Triangle {
    std::uint32_t triangle = 0;  // slot id in the input surface
    std::uint32_t problems = 0;  // SurfaceProblem bits
  };
  SurfaceRejectedError(const std::string& message, std::vector<Triangle> triangles)
      : Error(message), triangles_(std::move(triangles)) {}
  const std::vector<Triangle>& offending_triangles() const { return triangles_; }

 private:
  std::vector<Triangle> triangles_;
};

struct VolumeReport {
  std::string tetgen_switches;
  TetQualityReport quality;
  double seconds = 0.0;                     // wall time of the whole call
  double tetgen_seconds = 0.0;              // of which TetGen's child process
  std::size_t surface_triangle_count = 0;
  std::size_t steiner_point_count = 0;      // points TetGen added (all inside the volume)
  // The size field (empty bands when gradation is 0).
  double gradation = 0.0;
  double surface_size_min_mm = 0.0, surface_size_mean_mm = 0.0, surface_size_max_mm = 0.0;
  // Given surface sizes below a quarter of the vertex's shortest edge, raised to it: the surface
  // is kept as it is, so nothing finer can be meshed next to it, and a size file of 1e-6 mm kept
  // TetGen refining until its timeout.
  std::size_t surface_sizes_raised = 0;
  std::size_t background_point_count = 0;   // points of the first run carrying the size field
  double first_pass_seconds = 0.0;          // TetGen's first run (part of tetgen_seconds)
  // When TetGen aborted in the sized second run: its message. The mesh then comes from a run with
  // the same quality bounds and no size field (gradation 0 above, no size bands).
  std::string graded_run_abort;
  std::vector<SizeBand> size_bands;         // bands one mean surface size wide, innermost last
  // The sliver repair (VolumeOptions::repair_slivers): tetrahedra with a dihedral angle below
  // min_dihedral_deg before and after it, and the interior points it moved.
  std::size_t below_dihedral_target_before = 0;
  std::size_t below_dihedral_target_after = 0;
  std::size_t sliver_points_moved = 0;
};

// Target size at each surface vertex slot: the mean length of its edges (0 for a dead slot).
std::vector<double> mean_incident_edge_lengths(const SurfaceMesh& surface);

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
// With a gradation, TetGen runs twice (see VolumeOptions::gradation); both runs keep the
// surface, the reported switches are those of the second.
//
// Throws SurfaceRejectedError when the pre-flight check fails, Error on invalid options, a TetGen
// failure (error code, abort, crash or timeout; the message gives TetGen's switches and
// its last output), or a result that does not keep the surface.
TetMesh tetrahedralize_surface(const SurfaceMesh& surface, const VolumeOptions& options,
                               VolumeReport* report = nullptr, const Logger& logger = null_logger());

}  // namespace anatomesh
