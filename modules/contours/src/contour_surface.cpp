// Joining slice contours: per-slice signed distance rasters, linear interpolation between slices, capped ends, flying edges.
#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "anatomesh/contours/contours.h"
#include "anatomesh/core/error.h"
#include "distance_transform.h"

namespace anatomesh {
namespace {

// The automatic raster: 128 pixels over the larger extent resolves smooth anatomical contours
// to well under 1% of their size; at most 512, so that a slice costs at most a quarter million
// distance evaluations per segment group.
constexpr double kAutoPixelsAcross = 128.0;
constexpr double kFinestPixelsAcross = 512.0;
// A contour narrower than this many pixels would lose its shape (or vanish) on the raster.
constexpr double kPixelsAcrossNarrowest = 4.0;
constexpr std::size_t kMaxFieldVoxels = std::size_t{1} << 28;

struct Raster {
  double x0 = 0.0, y0 = 0.0, pixel = 1.0;
  std::size_t width = 0, height = 0;
};

double segment_distance_squared(double px, double py, const ContourPoint& a, const ContourPoint& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double length2 = dx * dx + dy * dy;
  double t = length2 > 0.0 ? ((px - a.x) * dx + (py - a.y) * dy) / length2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = a.x + t * dx - px, ey = a.y + t * dy - py;
  return ex * ex + ey * ey;
}

// Signed distance (mm, negative inside by the even-odd rule) of every pixel centre to the
// slice's contours: exact distance to the nearest segment, sign from a scanline crossing count.
std::vector<float> slice_field(const ContourSlice& slice, const Raster& raster) {
  std::vector<std::pair<ContourPoint, ContourPoint>> segments;
  for (const Contour& contour : slice.contours) {
    for (std::size_t n = 0; n < contour.points.size(); ++n) {
      segments.emplace_back(contour.points[n], contour.points[(n + 1) % contour.points.size()]);
    }
  }
  std::vector<float> field(raster.width * raster.height);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, raster.height), [&](const tbb::blocked_range<std::size_t>& rows) {
    std::vector<double> crossings;
    std::vector<double> best;
    for (std::size_t j = rows.begin(); j != rows.end(); ++j) {
      const double y = raster.y0 + static_cast<double>(j) * raster.pixel;
      crossings.clear();
      for (const auto& [a, b] : segments) {
        // Half-open rule: a vertex exactly on the scanline is counted once.
        if ((a.y > y) != (b.y > y)) crossings.push_back(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
      }
      std::sort(crossings.begin(), crossings.end());
      best.assign(raster.width, std::numeric_limits<double>::max());
      for (const auto& [a, b] : segments) {
        for (std::size_t i = 0; i < raster.width; ++i) {
          const double x = raster.x0 + static_cast<double>(i) * raster.pixel;
          best[i] = std::min(best[i], segment_distance_squared(x, y, a, b));
        }
      }
      std::size_t crossed = 0;
      for (std::size_t i = 0; i < raster.width; ++i) {
        const double x = raster.x0 + static_cast<double>(i) * raster.pixel;
        while (crossed < crossings.size() && crossings[crossed] < x) ++crossed;
        const double distance = std::sqrt(best[i]);
        field[j * raster.width + i] = static_cast<float>(crossed % 2 == 1 ? -distance : distance);
      }
    }
  });
  return field;
}

}  // namespace

ExtractionOptions distance_field_inside() {
  ExtractionOptions inside;
  inside.threshold = 0.0;
  inside.inside = InsideSide::kBelow;
  return inside;
}

Image contour_distance_field(const ContourStack& stack, const ContourSurfaceOptions& options, ContourSurfaceReport* report) {
  if (stack.slices.size() < 2) throw Error("contour stack: at least two slices are needed, found " + std::to_string(stack.slices.size()));
  if (!(options.pixel_size_mm >= 0.0) || !(options.z_step_mm >= 0.0) || !std::isfinite(options.pixel_size_mm) ||
      !std::isfinite(options.z_step_mm)) {
    throw Error("contours: pixel_size and z_step must be non-negative millimetres (0 = automatic)");
  }
  double min_x = std::numeric_limits<double>::max(), min_y = min_x;
  double max_x = std::numeric_limits<double>::lowest(), max_y = max_x;
  double narrowest = std::numeric_limits<double>::max();
  std::size_t contour_count = 0, point_count = 0, most = 0, fewest = std::numeric_limits<std::size_t>::max();
  for (const ContourSlice& slice : stack.slices) {
    most = std::max(most, slice.contours.size());
    fewest = std::min(fewest, slice.contours.size());
    for (const Contour& contour : slice.contours) {
      ++contour_count;
      point_count += contour.points.size();
      double cx0 = std::numeric_limits<double>::max(), cy0 = cx0;
      double cx1 = std::numeric_limits<double>::lowest(), cy1 = cx1;
      for (const ContourPoint& p : contour.points) {
        cx0 = std::min(cx0, p.x);
        cx1 = std::max(cx1, p.x);
        cy0 = std::min(cy0, p.y);
        cy1 = std::max(cy1, p.y);
      }
      min_x = std::min(min_x, cx0);
      max_x = std::max(max_x, cx1);
      min_y = std::min(min_y, cy0);
      max_y = std::max(max_y, cy1);
      narrowest = std::min(narrowest, std::min(cx1 - cx0, cy1 - cy0));
    }
  }
  const double extent = std::max(max_x - min_x, max_y - min_y);
  double pixel = options.pixel_size_mm;
  if (pixel == 0.0) {
    pixel = extent / kAutoPixelsAcross;
    if (narrowest < kPixelsAcrossNarrowest * pixel) pixel = std::max(narrowest / kPixelsAcrossNarrowest, extent / kFinestPixelsAcross);
  }
  const double z_first = stack.slices.front().z;
  const double z_last = stack.slices.back().z;
  const double wanted_step = options.z_step_mm > 0.0 ? options.z_step_mm : pixel;
  const double gaps = std::max(1.0, std::round((z_last - z_first) / wanted_step));
  const double z_step = (z_last - z_first) / gaps;

  Raster raster;
  raster.pixel = pixel;
  // Two pixels of margin keep every contour's outside visible on the raster.
  raster.x0 = min_x - 2.0 * pixel;
  raster.y0 = min_y - 2.0 * pixel;
  const double columns = std::ceil((max_x - min_x) / pixel) + 5.0;
  const double rows = std::ceil((max_y - min_y) / pixel) + 5.0;
  const double layers = gaps + 2.0;
  if (columns * rows * layers > static_cast<double>(kMaxFieldVoxels)) {
    throw Error("contours: the distance field would have " + std::to_string(static_cast<long long>(columns * rows * layers)) +
                " voxels (pixel " + std::to_string(pixel) + " mm, z step " + std::to_string(z_step) +
                " mm); choose a larger contours.pixel_size or contours.z_step");
  }
  raster.width = static_cast<std::size_t>(columns);
  raster.height = static_cast<std::size_t>(rows);

  std::vector<std::vector<float>> fields;
  fields.reserve(stack.slices.size());
  for (const ContourSlice& slice : stack.slices) fields.push_back(slice_field(slice, raster));

  Image image;
  image.size = {raster.width, raster.height, static_cast<std::size_t>(layers)};
  image.spacing = {pixel, pixel, z_step};
  // Layer m lies at z_first + (m - 0.5) z_step: no sample on an end slice, so the caps never
  // pass through sample points.
  image.origin = {raster.x0, raster.y0, z_first - 0.5 * z_step};
  image.values.resize(image.voxel_count());
  const std::size_t plane = raster.width * raster.height;
  std::size_t below = 0;  // the slice at or below the current layer
  for (std::size_t m = 0; m < image.size[2]; ++m) {
    const double z = image.origin.z + static_cast<double>(m) * z_step;
    float* out = &image.values[m * plane];
    if (z < z_first || z > z_last) {
      // Beyond an end slice: the object stops at that slice (intersection with a half-space).
      const std::vector<float>& end = z < z_first ? fields.front() : fields.back();
      const auto beyond = static_cast<float>(z < z_first ? z_first - z : z - z_last);
      for (std::size_t n = 0; n < plane; ++n) out[n] = std::max(end[n], beyond);
      continue;
    }
    while (below + 2 < stack.slices.size() && stack.slices[below + 1].z <= z) ++below;
    const double t = std::clamp((z - stack.slices[below].z) / (stack.slices[below + 1].z - stack.slices[below].z), 0.0, 1.0);
    const std::vector<float>& lower = fields[below];
    const std::vector<float>& upper = fields[below + 1];
    for (std::size_t n = 0; n < plane; ++n) out[n] = static_cast<float>((1.0 - t) * lower[n] + t * upper[n]);
  }
  contours_detail::keep_off_zero(image.values, static_cast<float>(1e-3 * std::min(pixel, z_step)));
  if (report) {
    report->slice_count = stack.slices.size();
    report->contour_count = contour_count;
    report->point_count = point_count;
    report->max_contours_per_slice = most;
    report->min_contours_per_slice = fewest;
    report->pixel_size_mm = pixel;
    report->z_step_mm = z_step;
    report->field_size = image.size;
  }
  return image;
}

SurfaceMesh contours_to_surface(const ContourStack& stack, const ContourSurfaceOptions& options, ContourSurfaceReport* report,
                                const Logger& logger) {
  ContourSurfaceReport local;
  ContourSurfaceReport& out = report ? *report : local;
  const Image field = contour_distance_field(stack, options, &out);
  SurfaceMesh mesh = extract_surface(field, distance_field_inside(), &out.extraction, logger);
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (mesh.is_triangle_alive(TriangleId(t))) mesh.set_label(TriangleId(t), options.label);
  }
  return mesh;
}

}  // namespace anatomesh
