// Two-sided Hausdorff distance between two surfaces, measured by dense sampling of both with
// exact point-triangle distances through CGAL's AABB tree: deliberately a different code path
// from the simplifier's own envelope bookkeeping, so it can catch that bookkeeping's mistakes.
#pragma once

#include <cstddef>

#include "anatomesh/core/surface_mesh.h"

namespace anatomesh {

struct HausdorffOptions {
  // Distance between samples on each triangle, mm; each triangle gets a barycentric grid with
  // ceil(longest edge / spacing) divisions (at least 2, so edge midpoints and the centroid
  // region are always sampled). 0 = a quarter of the tolerance, or 0.1% of the larger
  // bounding-box diagonal when no tolerance is given.
  double sample_spacing_mm = 0.0;
  double tolerance_mm = 0.0;  // ε: the report counts the samples farther than this; 0 = none
  // Upper bound on samples per side, so a huge mesh cannot take unbounded time; the spacing
  // grows to fit and the report says which spacing was used. Never below six per triangle.
  std::size_t max_samples_per_side = 3'000'000;
};

struct HausdorffReport {
  double max_mm = 0.0;              // max of both one-sided distances
  double from_first_max_mm = 0.0;   // sup over the first surface of the distance to the second
  double from_second_max_mm = 0.0;  // and the other way
  // Where each one-sided maximum was measured (a sample of the first / second surface, mm): where
  // the bound is tightest, or broken.
  Vector3 from_first_worst_point, from_second_worst_point;
  double mean_mm = 0.0;             // over all samples of both sides
  std::size_t sample_count = 0;
  std::size_t samples_over_tolerance = 0;
  double fraction_over_tolerance = 0.0;
  double sample_spacing_mm = 0.0;   // the spacing actually used
  double seconds = 0.0;
};

HausdorffReport measure_hausdorff(const SurfaceMesh& first, const SurfaceMesh& second, const HausdorffOptions& options = {});

}  // namespace anatomesh
