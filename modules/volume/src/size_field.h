// Private to the volume module: the volume size field grown from the surface sizes with a
// gradation (METHOD.md §6, the paper's "dilution"), and its measurement on a finished mesh.
#pragma once

#include <cstddef>
#include <vector>

#include "anatomesh/core/tet_mesh.h"
#include "anatomesh/volume/tetrahedralize.h"

namespace anatomesh::volume_detail {

struct SizeField {
  std::vector<double> sizes;   // target edge length at every point, mm
  std::vector<double> depths;  // distance from every point to the surface vertex whose size reached it, mm
};

// h(p) = min over surface points s of size(s) + (gradation - 1)·|p - s|, evaluated by a
// Dijkstra-ordered propagation of the nearest seed along the edges of `mesh` (each point keeps
// the seed that gives it the smallest h and hands that seed on): exact where the minimising
// seed is reached through points that share it, otherwise an upper bound, which is the usual
// approximation of a graded size field on a mesh.  The first `surface_sizes.size()` points of
// `mesh` are the surface points with those sizes.
SizeField grow_size_field(const TetMesh& mesh, const std::vector<double>& surface_sizes, double gradation);

// Every edge of `mesh` once, grouped by the depth of its midpoint (the mean of its ends'
// depths) into bands `band_width` wide; the last band collects everything deeper.
std::vector<SizeBand> measure_size_bands(const TetMesh& mesh, const SizeField& field, double band_width,
                                         std::size_t band_count);

}  // namespace anatomesh::volume_detail
