// Edge lengths and qualities in a metric, measured apart from the remesher: lengths by Gauss
// quadrature of the interpolated metric (the remesher uses the closed form), so a mistake in one
// does not hide in the other.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "anatomesh/core/error.h"
#include "anatomesh/metric/metric_operations.h"
#include "anatomesh/remeshing/remesh.h"

namespace anatomesh {

UnitMeshReport measure_unit_mesh(const SurfaceMesh& mesh, const MetricField& metric) {
  if (metric.metrics.size() != mesh.vertex_slot_count()) {
    throw Error("unit-mesh report: the metric has " + std::to_string(metric.metrics.size()) + " tensors for " +
                std::to_string(mesh.vertex_slot_count()) + " vertex slots");
  }
  UnitMeshReport report;
  report.min_edge_length = std::numeric_limits<double>::infinity();
  report.min_quality = std::numeric_limits<double>::infinity();
  double length_sum = 0.0, quality_sum = 0.0, gradation_sum = 0.0;
  std::size_t unit_edges = 0;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    const auto v = mesh.triangle(TriangleId(t));
    const Vector3 p[3] = {mesh.position(VertexId(v[0])), mesh.position(VertexId(v[1])), mesh.position(VertexId(v[2]))};
    const SymmetricMatrix3* m[3] = {&metric.metrics[v[0]], &metric.metrics[v[1]], &metric.metrics[v[2]]};
    const double quality = triangle_quality(p[0], p[1], p[2], *m[0], *m[1], *m[2]);
    ++report.triangle_count;
    quality_sum += quality;
    report.min_quality = std::min(report.min_quality, quality);
    ++report.quality_histogram[std::min<std::size_t>(9, static_cast<std::size_t>(std::max(0.0, quality) * 10.0))];
    for (int i = 0; i < 3; ++i) {
      // Each edge once: from its triangle with the smaller slot, or its only triangle.
      const Corner c = SurfaceMesh::corner(TriangleId(t), (i + 2) % 3);
      const Corner across = mesh.opposite(c);
      if (across.valid() && across.index() < c.index()) continue;
      const int j = (i + 1) % 3;
      const double l = edge_length_quadrature(p[i], p[j], *m[i], *m[j]);
      const Vector3 direction = normalized(p[j] - p[i]);
      if (l > 0.0 && direction != Vector3{}) {
        const double size_i = directional_size(*m[i], direction), size_j = directional_size(*m[j], direction);
        const double gradation = std::pow(std::max(size_i / size_j, size_j / size_i), 1.0 / l);
        report.max_gradation = std::max(report.max_gradation, gradation);
        gradation_sum += gradation;
      }
      ++report.edge_count;
      length_sum += l;
      report.min_edge_length = std::min(report.min_edge_length, l);
      report.max_edge_length = std::max(report.max_edge_length, l);
      const auto& edges = UnitMeshReport::kLengthBinEdges;
      const std::size_t bin = static_cast<std::size_t>(std::upper_bound(edges.begin(), edges.end(), l) - edges.begin());
      ++report.length_histogram[bin];
      if (l >= edges[2] && l <= edges[5]) ++unit_edges;
    }
  }
  if (report.triangle_count == 0) {
    report.min_edge_length = report.min_quality = 0.0;
    return report;
  }
  report.mean_edge_length = length_sum / static_cast<double>(report.edge_count);
  report.mean_quality = quality_sum / static_cast<double>(report.triangle_count);
  report.fraction_unit_edges = static_cast<double>(unit_edges) / static_cast<double>(report.edge_count);
  report.mean_gradation = gradation_sum / static_cast<double>(report.edge_count);
  return report;
}

}  // namespace anatomesh
