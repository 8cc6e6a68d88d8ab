// Thick-slice volumes resampled between slices: shape-based (signed distance) for label maps, linear for grey levels.
#include "anatomesh/contours/slice_interpolation.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "anatomesh/core/error.h"
#include "distance_transform.h"

namespace anatomesh {

InterpolatedSlices interpolate_thick_slices(const Image& image, const ExtractionOptions& inside,
                                            const SliceInterpolationOptions& options) {
  validate_image(image, "interpolate_thick_slices input");
  if (!(options.max_anisotropy > 1.0)) throw Error("interpolate_thick_slices: max_anisotropy must be above 1");
  const bool label_mode = !inside.labels.empty();
  if (label_mode == inside.threshold.has_value()) {
    throw Error("interpolate_thick_slices: give labels or a threshold, not both or neither");
  }
  InterpolatedSlices result;
  const double in_plane = std::min(image.spacing.x, image.spacing.y);
  const double ratio = image.spacing.z / in_plane;
  if (ratio <= options.max_anisotropy || image.size[2] < 2) {
    result.image = image;
    result.inside = inside;
    return result;
  }
  const std::size_t substeps = static_cast<std::size_t>(std::lround(ratio));
  const std::size_t width = image.size[0], height = image.size[1], slices = image.size[2];
  const std::size_t plane = width * height;

  // The per-slice values that are interpolated: grey levels, or signed distances of the mask.
  std::vector<float> source;
  if (label_mode) {
    const std::set<std::int32_t> wanted(inside.labels.begin(), inside.labels.end());
    std::size_t inside_count = 0;
    source.resize(image.voxel_count());
    // Far beyond any slice: an empty slice must not pull the neighbouring boundary toward it
    // more than the in-plane size of the image allows.
    const auto outside_value = static_cast<float>(std::hypot(width * image.spacing.x, height * image.spacing.y));
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, slices), [&](const tbb::blocked_range<std::size_t>& range) {
      std::vector<unsigned char> mask(plane);
      for (std::size_t k = range.begin(); k != range.end(); ++k) {
        for (std::size_t n = 0; n < plane; ++n) {
          const float value = image.values[k * plane + n];
          mask[n] = value == std::floor(value) && std::abs(value) < 2147483647.0f &&
                            wanted.count(static_cast<std::int32_t>(value))
                        ? 1
                        : 0;
        }
        const std::vector<float> field =
            contours_detail::signed_distance_map(mask, width, height, image.spacing.x, image.spacing.y, outside_value);
        std::copy(field.begin(), field.end(), source.begin() + static_cast<long>(k * plane));
      }
    });
    for (const float value : source) inside_count += value < 0.0f ? 1 : 0;
    // An empty slice next to the object's last slice: the object ends half way between them,
    // as marching cubes on the mask puts it (the flat cap of the voxel case). The field there
    // is the neighbour's |distance|, so the interpolation crosses zero at the middle under the
    // neighbour's inside and nowhere else; at least half a pixel, so the cap's rim is not a
    // vertical wall of zeros.
    std::vector<char> empty(slices, 0);
    for (std::size_t k = 0; k < slices; ++k) {
      empty[k] = std::none_of(source.begin() + static_cast<long>(k * plane), source.begin() + static_cast<long>((k + 1) * plane),
                              [](float value) { return value < 0.0f; });
    }
    const auto half_pixel = static_cast<float>(0.5 * in_plane);
    for (std::size_t k = 0; k < slices; ++k) {
      if (!empty[k]) continue;
      const bool below = k > 0 && !empty[k - 1];
      const bool above = k + 1 < slices && !empty[k + 1];
      if (!below && !above) continue;
      float* target = &source[k * plane];
      for (std::size_t n = 0; n < plane; ++n) {
        float value = outside_value;
        if (below) value = std::min(value, std::abs(source[(k - 1) * plane + n]));
        if (above) value = std::min(value, std::abs(source[(k + 1) * plane + n]));
        target[n] = std::max(value, half_pixel);
      }
    }
    if (inside_count == 0) throw Error("interpolate_thick_slices: none of the selected labels is present in the image");
    result.inside.threshold = 0.0;
    result.inside.inside = InsideSide::kBelow;
    result.inside.largest_component = inside.largest_component;
  } else {
    source = image.values;
    result.inside = inside;
  }

  Image& out = result.image;
  out = image;
  out.size[2] = (slices - 1) * substeps + 1;
  out.spacing.z = image.spacing.z / static_cast<double>(substeps);
  out.values.assign(out.voxel_count(), 0.0f);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size[2]), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t m = range.begin(); m != range.end(); ++m) {
      const std::size_t k = std::min(m / substeps, slices - 2);
      const double t = static_cast<double>(m - k * substeps) / static_cast<double>(substeps);
      const float* lower = &source[k * plane];
      const float* upper = &source[(k + 1) * plane];
      float* target = &out.values[m * plane];
      for (std::size_t n = 0; n < plane; ++n) target[n] = static_cast<float>((1.0 - t) * lower[n] + t * upper[n]);
    }
  });
  if (label_mode) {
    contours_detail::keep_off_zero(out.values, static_cast<float>(1e-3 * std::min(in_plane, out.spacing.z)));
  }
  result.substeps = substeps;
  result.interpolated = true;
  return result;
}

}  // namespace anatomesh
