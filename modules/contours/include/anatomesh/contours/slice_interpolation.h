// Thick slices: a volume whose slices (index axis k) lie much farther apart than its pixels is
// resampled between slices before iso-surfacing, so the surface has no ledges one slice tall.
//
// Label maps use shape-based interpolation (Raya and Udupa, IEEE TMI 9(1), 1990): each slice's
// mask of the selected labels becomes a 2D signed Euclidean distance map (mm, negative inside;
// Felzenszwalb and Huttenlocher's exact transform, "Distance transforms of sampled functions",
// Theory of Computing 8, 2012), and the maps are interpolated linearly between slices. The
// zero level set of the result moves smoothly from one slice's boundary to the next, where
// marching cubes on the mask would step. Grey images are interpolated linearly; their threshold
// keeps its meaning.
#pragma once

#include <cstddef>

#include "anatomesh/core/image.h"
#include "anatomesh/extraction/extract_surface.h"

namespace anatomesh {

struct SliceInterpolationOptions {
  // Interpolate only when the slice spacing exceeds this many times the finer in-plane
  // spacing, > 1. Below 1.5 the voxels are near enough to cubes that marching cubes' own
  // staircase, removed by smoothing, is the larger error.
  double max_anisotropy = 1.5;
};

struct InterpolatedSlices {
  Image image;                // the resampled volume (or the input, when nothing was done)
  ExtractionOptions inside;   // what is inside `image`: threshold 0 below for a label map
  std::size_t substeps = 1;   // samples per slice gap; 1 when the input was kept
  bool interpolated = false;
};

// Returns the volume resampled along k to substeps = round(slice spacing / in-plane spacing)
// samples per gap (origin, direction and in-plane spacing kept, the last slice kept exactly),
// with the extraction options that select the same object: for a label map (inside.labels) the
// union of the labels becomes the signed distance image with threshold 0, inside below
// (triangle labels are then all 1); a grey image keeps inside.threshold. Keeps the input when
// the slices are not thick (see max_anisotropy). Throws Error for options that select nothing
// or invalid images.
InterpolatedSlices interpolate_thick_slices(const Image& image, const ExtractionOptions& inside,
                                            const SliceInterpolationOptions& options = {});

}  // namespace anatomesh
