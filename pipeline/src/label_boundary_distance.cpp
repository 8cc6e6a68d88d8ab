// Distance of surface vertices to the voxel faces separating inside from outside voxels.
#include "anatomesh/pipeline/label_boundary_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace anatomesh::pipeline {

LabelBoundaryDistance measure_label_boundary_distance(const SurfaceMesh& surface, const Image& image,
                                                      const ExtractionOptions& options) {
  auto is_inside_value = [&](float value) {
    if (options.threshold) return options.inside == InsideSide::kAbove ? value > *options.threshold : value < *options.threshold;
    if (options.labels.empty()) return value != 0.0f;
    return std::find(options.labels.begin(), options.labels.end(), static_cast<std::int32_t>(std::lround(value))) != options.labels.end();
  };
  // Voxels outside the image count as outside: the extractor pads with background.
  auto inside = [&](long i, long j, long k) {
    if (i < 0 || j < 0 || k < 0 || i >= static_cast<long>(image.size[0]) || j >= static_cast<long>(image.size[1]) ||
        k >= static_cast<long>(image.size[2])) {
      return false;
    }
    return is_inside_value(image.at(static_cast<std::size_t>(i), static_cast<std::size_t>(j), static_cast<std::size_t>(k)));
  };
  const double bound = 0.5 * image.voxel_diagonal();
  const double spacing[3] = {image.spacing.x, image.spacing.y, image.spacing.z};
  // Two voxels either way reach every face within one voxel diagonal of the vertex.
  constexpr long kWindow = 2;
  LabelBoundaryDistance result;
  double sum = 0.0;
  std::size_t count = 0;
  for (std::uint32_t v = 0; v < surface.vertex_slot_count(); ++v) {
    const VertexId vertex(v);
    if (!surface.is_vertex_alive(vertex)) continue;
    const Vector3 q = image.physical_to_index(surface.position(vertex));
    const long base[3] = {static_cast<long>(std::floor(q.x)), static_cast<long>(std::floor(q.y)), static_cast<long>(std::floor(q.z))};
    double best_squared = std::numeric_limits<double>::infinity();
    for (long k = base[2] - kWindow; k <= base[2] + kWindow; ++k) {
      for (long j = base[1] - kWindow; j <= base[1] + kWindow; ++j) {
        for (long i = base[0] - kWindow; i <= base[0] + kWindow; ++i) {
          const bool here = inside(i, j, k);
          const long cell[3] = {i, j, k};
          for (int axis = 0; axis < 3; ++axis) {
            long neighbour[3] = {i, j, k};
            ++neighbour[axis];
            if (inside(neighbour[0], neighbour[1], neighbour[2]) == here) continue;
            // The shared face: index coordinate cell[axis]+0.5 along axis, ±0.5 across.
            double squared = 0.0;
            for (int b = 0; b < 3; ++b) {
              const double offset = b == axis ? q[b] - (cell[b] + 0.5) : std::max(0.0, std::abs(q[b] - cell[b]) - 0.5);
              squared += offset * offset * spacing[b] * spacing[b];
            }
            best_squared = std::min(best_squared, squared);
          }
        }
      }
    }
    const double distance_mm = std::isfinite(best_squared) ? std::sqrt(best_squared) : kWindow * std::min({spacing[0], spacing[1], spacing[2]});
    result.max_distance_mm = std::max(result.max_distance_mm, distance_mm);
    if (!std::isfinite(best_squared) || distance_mm > bound) ++result.vertices_over_bound;
    sum += distance_mm;
    ++count;
  }
  result.mean_distance_mm = count ? sum / count : 0.0;
  return result;
}

}  // namespace anatomesh::pipeline
