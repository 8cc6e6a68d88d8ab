// Felzenszwalb-Huttenlocher lower envelopes of parabolas, one axis after the other.
#include "distance_transform.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace anatomesh::contours_detail {
namespace {

// Large but finite, so that the parabola intersections below stay finite.
constexpr double kFar = 1e20;

// In place: f[n] <- min_m f[m] + (spacing (n - m))^2 over a line of `count` samples.
void transform_line(double* f, std::size_t stride, std::size_t count, double spacing, std::vector<double>& values,
                    std::vector<std::size_t>& vertices, std::vector<double>& bounds) {
  const double s2 = spacing * spacing;
  values.resize(count);
  vertices.resize(count);
  bounds.resize(count + 1);
  for (std::size_t n = 0; n < count; ++n) values[n] = f[n * stride];
  std::size_t k = 0;
  vertices[0] = 0;
  bounds[0] = -std::numeric_limits<double>::infinity();
  bounds[1] = std::numeric_limits<double>::infinity();
  for (std::size_t q = 1; q < count; ++q) {
    double s = 0.0;
    while (true) {
      const std::size_t v = vertices[k];
      const double qd = static_cast<double>(q), vd = static_cast<double>(v);
      // Intersection of the parabolas rooted at q and v, in sample units.
      s = ((values[q] + s2 * qd * qd) - (values[v] + s2 * vd * vd)) / (2.0 * s2 * (qd - vd));
      if (s <= bounds[k] && k > 0) {
        --k;
        continue;
      }
      break;
    }
    if (s <= bounds[k]) {
      // k == 0 and the new parabola is lower everywhere.
      vertices[0] = q;
      bounds[0] = -std::numeric_limits<double>::infinity();
      bounds[1] = std::numeric_limits<double>::infinity();
      continue;
    }
    ++k;
    vertices[k] = q;
    bounds[k] = s;
    bounds[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (std::size_t q = 0; q < count; ++q) {
    while (bounds[k + 1] < static_cast<double>(q)) ++k;
    const double d = static_cast<double>(q) - static_cast<double>(vertices[k]);
    f[q * stride] = s2 * d * d + values[vertices[k]];
  }
}

}  // namespace

std::vector<double> squared_distance_map(const std::vector<unsigned char>& feature, std::size_t width, std::size_t height,
                                         double spacing_x, double spacing_y) {
  std::vector<double> f(width * height);
  for (std::size_t n = 0; n < f.size(); ++n) f[n] = feature[n] ? 0.0 : kFar;
  std::vector<double> values, bounds;
  std::vector<std::size_t> vertices;
  for (std::size_t y = 0; y < height; ++y) transform_line(&f[y * width], 1, width, spacing_x, values, vertices, bounds);
  for (std::size_t x = 0; x < width; ++x) transform_line(&f[x], width, height, spacing_y, values, vertices, bounds);
  return f;
}

std::vector<float> signed_distance_map(const std::vector<unsigned char>& inside, std::size_t width, std::size_t height,
                                       double spacing_x, double spacing_y, float outside_value) {
  const std::size_t count = width * height;
  const std::size_t inside_count = static_cast<std::size_t>(std::count(inside.begin(), inside.end(), 1));
  if (inside_count == 0) return std::vector<float>(count, outside_value);
  if (inside_count == count) return std::vector<float>(count, -outside_value);
  std::vector<unsigned char> outside(count);
  for (std::size_t n = 0; n < count; ++n) outside[n] = inside[n] ? 0 : 1;
  const std::vector<double> to_inside = squared_distance_map(inside, width, height, spacing_x, spacing_y);
  const std::vector<double> to_outside = squared_distance_map(outside, width, height, spacing_x, spacing_y);
  const double half_pixel = 0.5 * std::min(spacing_x, spacing_y);
  std::vector<float> field(count);
  for (std::size_t n = 0; n < count; ++n) {
    field[n] = inside[n] ? static_cast<float>(half_pixel - std::sqrt(to_outside[n]))
                         : static_cast<float>(std::sqrt(to_inside[n]) - half_pixel);
  }
  return field;
}

void keep_off_zero(std::vector<float>& values, float margin) {
  for (float& value : values) {
    if (std::abs(value) < margin) value = value < 0.0f ? -margin : margin;
  }
}

}  // namespace anatomesh::contours_detail
