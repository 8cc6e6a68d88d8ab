// Private to the volume module: runs TetGen on a plain surface description in a child process.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "anatomesh/core/error.h"
#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/core/tet_mesh.h"

namespace anatomesh::volume_detail {

// TetGen died of a signal (an assertion of its own, or a crash): the one failure a different set
// of switches can get past, so the caller may want to tell it apart.
class TetGenAborted : public Error {
 public:
  using Error::Error;
};

// A piecewise linear complex of triangles, in TetGen's terms.
struct TetGenInput {
  std::vector<Vector3> points;
  std::vector<TriangleVertices> triangles;    // indices into points
  std::vector<std::int32_t> triangle_labels;  // TetGen facet markers
  std::vector<double> point_sizes;            // empty, or one target edge length per point (-m)
};

// A background mesh for TetGen's -m: tetrahedra covering the domain with a target edge length
// at every point, which TetGen interpolates at the points it inserts.
struct TetGenBackground {
  const TetMesh* mesh = nullptr;
  const std::vector<double>* sizes = nullptr;
};

// Runs tetrahedralize(switches) on `input` in a forked child process, so that TetGen's
// aborts (it keeps its asserts) and crashes (it double-frees on crossing facets) cannot
// take the caller down.  Returns TetGen's output as it comes: tetrahedra in TetGen's
// orientation, TetGen's region numbers (with -A and no region list TetGen numbers the
// enclosed subdomains 1, 2, ...) as region labels, and TetGen's boundary faces with their
// facet markers.  Throws Error, naming the switches, when TetGen reports an error, is killed by
// a signal (TetGenAborted), exits abnormally, produces no or malformed output, or runs longer than
// `timeout_seconds` (the child is then killed).
TetMesh run_tetgen(const TetGenInput& input, const std::string& switches, double timeout_seconds,
                   const TetGenBackground& background = {});

}  // namespace anatomesh::volume_detail
