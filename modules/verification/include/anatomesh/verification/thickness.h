// Thin parts before and after a stage that moves vertices but keeps the mesh's vertices and
// triangles (the smoothing), measured by ray shooting through CGAL's AABB tree: a different code
// path from the smoothing's own grid walk, so it can catch that bound's mistakes (it caught the
// tangential relaxation undoing it, docs/benchmarks.md).
#pragma once

#include <cstddef>

#include "anatomesh/core/surface_mesh.h"

namespace anatomesh {

struct ThicknessCheckOptions {
  // The width a thin part is promised to keep, as a fraction of its width before: each vertex
  // may have moved inward (along its outward unit normal on the first surface, area-weighted) by
  // at most (1 − fraction) / 2 of the thickness behind it.
  double fraction = 0.5;
  // How far behind a vertex the far side is looked for, mm; 0 = eight mean edge lengths of the
  // first surface (the smoothing's own reach: a part thicker than that is not thin).
  double search_mm = 0.0;
};

struct ThicknessReport {
  double search_mm = 0.0;  // the reach used
  double bound = 0.0;      // (1 − fraction) / 2
  // Vertices of the first surface whose far side, along the inward vertex normal through the
  // first surface, lies within the reach: the thin parts.
  std::size_t thin_vertex_count = 0;
  // Over those: inward motion over thickness, its largest value, and the vertices above the bound
  // (by more than a relative 1e-6, rounding).
  double max_inward_ratio = 0.0;
  std::size_t vertices_over_bound = 0;
  Vector3 worst_point;  // the second surface's vertex with the largest ratio
  // The width after (from the same vertex of the second surface, the same direction, through the
  // second surface) over the width before: a rough figure, since the ray may leave a rounded
  // edge sideways. Its first percentile over the thin vertices; a far side no longer within the
  // reach counts as 1.
  double first_percentile_width_ratio = 1.0;
  double thinnest_before_mm = 0.0;  // the smallest width found on each surface (0: no thin part)
  double thinnest_after_mm = 0.0;
  double seconds = 0.0;
};

// `before` and `after` must have the same vertex and triangle slots (only positions differ).
// Throws Error otherwise, or when the fraction is outside [0, 1].
ThicknessReport measure_thickness_kept(const SurfaceMesh& before, const SurfaceMesh& after, const ThicknessCheckOptions& options = {});

}  // namespace anatomesh
