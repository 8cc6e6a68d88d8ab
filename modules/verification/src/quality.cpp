// Element quality measures: triangle shape and angles; tetrahedron dihedral angles, radius-edge
// ratios, volumes per region and boundary areas per label.
#include "anatomesh/verification/quality.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "mesh_arrays.h"

namespace anatomesh {
namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

Histogram make_histogram(double lower, double upper, std::size_t bins) {
  return {lower, upper, std::vector<std::size_t>(bins, 0)};
}

void add_to_histogram(Histogram& histogram, double value) {
  const auto bins = static_cast<double>(histogram.counts.size());
  const double scaled = (value - histogram.lower) / (histogram.upper - histogram.lower) * bins;
  const double clamped = std::clamp(std::isfinite(scaled) ? scaled : 0.0, 0.0, bins - 1.0);
  ++histogram.counts[static_cast<std::size_t>(clamped)];
}

// Angle between two vectors, in radians; atan2 keeps it accurate near 0 and π.
double angle_between(const Vector3& a, const Vector3& b) { return std::atan2(norm(cross(a, b)), dot(a, b)); }

}  // namespace

TriangleQualityReport measure_triangle_quality(const SurfaceMesh& mesh) {
  TriangleQualityReport report;
  report.quality = make_histogram(0.0, 1.0, 10);
  const auto live = verification_detail::live_triangles(mesh);
  if (live.ids.empty()) return report;
  report.min_quality = std::numeric_limits<double>::infinity();
  report.min_angle_deg = 180.0;
  report.max_angle_deg = 0.0;
  double quality_sum = 0.0;
  for (const auto& t : live.vertices) {
    const Vector3 p[3] = {mesh.position(VertexId(t[0])), mesh.position(VertexId(t[1])), mesh.position(VertexId(t[2]))};
    const double area = 0.5 * norm(cross(p[1] - p[0], p[2] - p[0]));
    const double squared_lengths = squared_norm(p[1] - p[0]) + squared_norm(p[2] - p[1]) + squared_norm(p[0] - p[2]);
    const double quality = squared_lengths > 0.0 ? 4.0 * std::sqrt(3.0) * area / squared_lengths : 0.0;
    report.min_quality = std::min(report.min_quality, quality);
    quality_sum += quality;
    add_to_histogram(report.quality, quality);
    for (int i = 0; i < 3; ++i) {
      const double angle = angle_between(p[(i + 1) % 3] - p[i], p[(i + 2) % 3] - p[i]) * kDegreesPerRadian;
      report.min_angle_deg = std::min(report.min_angle_deg, angle);
      report.max_angle_deg = std::max(report.max_angle_deg, angle);
    }
  }
  report.mean_quality = quality_sum / static_cast<double>(live.ids.size());
  return report;
}

TetQualityReport measure_tet_quality(const TetMesh& mesh) {
  TetQualityReport report;
  report.tetrahedron_count = mesh.tetrahedra.size();
  report.point_count = mesh.points.size();
  report.dihedral_deg = make_histogram(0.0, 180.0, 18);
  for (std::size_t b = 0; b < mesh.boundary_triangles.size(); ++b) {
    const auto& t = mesh.boundary_triangles[b];
    const double area = 0.5 * norm(cross(mesh.points[t[1]] - mesh.points[t[0]], mesh.points[t[2]] - mesh.points[t[0]]));
    const std::int32_t label = b < mesh.boundary_labels.size() ? mesh.boundary_labels[b] : 0;
    report.boundary_area_per_label_mm2[label] += area;
  }
  if (mesh.tetrahedra.empty()) return report;

  report.min_dihedral_deg = 180.0;
  report.max_dihedral_deg = 0.0;
  report.min_volume_mm3 = std::numeric_limits<double>::infinity();
  report.max_volume_mm3 = -std::numeric_limits<double>::infinity();
  double dihedral_sum = 0.0, ratio_sum = 0.0;
  // Face f of a tetrahedron is the one opposite corner f; the edge (i, j) lies on the two
  // faces opposite the other two corners.
  static constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
    const auto& tet = mesh.tetrahedra[t];
    const Vector3 p[4] = {mesh.points[tet[0]], mesh.points[tet[1]], mesh.points[tet[2]], mesh.points[tet[3]]};
    const double volume = tetrahedron_signed_volume(p[0], p[1], p[2], p[3]);
    report.min_volume_mm3 = std::min(report.min_volume_mm3, volume);
    report.max_volume_mm3 = std::max(report.max_volume_mm3, volume);
    report.total_volume_mm3 += volume;
    const std::int32_t region = t < mesh.region_labels.size() ? mesh.region_labels[t] : 0;
    report.volume_per_region_mm3[region] += volume;

    // Face normals pointing away from the opposite corner, whatever the orientation.
    Vector3 normal[4];
    for (int f = 0; f < 4; ++f) {
      const Vector3& a = p[(f + 1) % 4];
      const Vector3& b = p[(f + 2) % 4];
      const Vector3& c = p[(f + 3) % 4];
      Vector3 n = cross(b - a, c - a);
      if (dot(n, p[f] - a) > 0.0) n = -n;
      normal[f] = n;
    }
    double shortest_squared = std::numeric_limits<double>::infinity();
    for (const auto& edge : kEdges) {
      shortest_squared = std::min(shortest_squared, squared_norm(p[edge[1]] - p[edge[0]]));
      int faces[2], found = 0;
      for (int f = 0; f < 4; ++f) {
        if (f != edge[0] && f != edge[1]) faces[found++] = f;
      }
      // The interior dihedral angle is π minus the angle between the outward normals.
      const double dihedral = (std::numbers::pi - angle_between(normal[faces[0]], normal[faces[1]])) * kDegreesPerRadian;
      report.min_dihedral_deg = std::min(report.min_dihedral_deg, dihedral);
      report.max_dihedral_deg = std::max(report.max_dihedral_deg, dihedral);
      dihedral_sum += dihedral;
      add_to_histogram(report.dihedral_deg, dihedral);
    }

    // Circumcentre relative to p0: (|a|²(b×c) + |b|²(c×a) + |c|²(a×b)) / (2 a·(b×c)).
    const Vector3 a = p[1] - p[0], b = p[2] - p[0], c = p[3] - p[0];
    const double denominator = 2.0 * dot(a, cross(b, c));
    double ratio = std::numeric_limits<double>::infinity();
    if (denominator != 0.0 && shortest_squared > 0.0) {
      const Vector3 centre =
          (squared_norm(a) * cross(b, c) + squared_norm(b) * cross(c, a) + squared_norm(c) * cross(a, b)) / denominator;
      ratio = norm(centre) / std::sqrt(shortest_squared);
    }
    report.max_radius_edge_ratio = std::max(report.max_radius_edge_ratio, ratio);
    ratio_sum += ratio;
  }
  const auto count = static_cast<double>(mesh.tetrahedra.size());
  report.mean_dihedral_deg = dihedral_sum / (6.0 * count);
  report.mean_radius_edge_ratio = ratio_sum / count;
  return report;
}

}  // namespace anatomesh
