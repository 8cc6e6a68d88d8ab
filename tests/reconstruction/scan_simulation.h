// Simulated range scans of real surfaces for the reconstruction tests: random points on the
// triangles (area-weighted), thinned to an uneven density along one axis and moved by Gaussian
// noise, all from a seed so that every run sees the same cloud.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/reconstruction/point_cloud.h"

namespace anatomesh::testing {

struct ScanSimulation {
  std::size_t point_count = 20000;  // before thinning
  // Density falls linearly along x from 1 to this fraction (a scanner seeing one side better).
  double far_side_density = 0.3;
  double noise_relative = 0.0005;  // standard deviation, as a fraction of the bounding-box diagonal
  unsigned seed = 1;
};

inline PointCloud simulate_scan(const SurfaceMesh& mesh, const ScanSimulation& simulation) {
  std::vector<double> cumulative_area;
  std::vector<std::uint32_t> triangles;
  double total = 0.0;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    total += mesh.triangle_area(TriangleId(t));
    cumulative_area.push_back(total);
    triangles.push_back(t);
  }
  const auto box = mesh.bounding_box();
  const double sigma = simulation.noise_relative * mesh.bounding_box_diagonal();
  std::mt19937_64 random(simulation.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, sigma);
  PointCloud cloud;
  cloud.source = "simulated scan";
  for (std::size_t i = 0; i < simulation.point_count; ++i) {
    const double pick = uniform(random) * total;
    const auto at = std::lower_bound(cumulative_area.begin(), cumulative_area.end(), pick) - cumulative_area.begin();
    const auto v = mesh.triangle(TriangleId(triangles[static_cast<std::size_t>(std::min<std::ptrdiff_t>(at, static_cast<std::ptrdiff_t>(triangles.size()) - 1))]));
    double a = uniform(random), b = uniform(random);
    if (a + b > 1.0) {
      a = 1.0 - a;
      b = 1.0 - b;
    }
    const Vector3& p0 = mesh.position(VertexId(v[0]));
    const Vector3 p = p0 + a * (mesh.position(VertexId(v[1])) - p0) + b * (mesh.position(VertexId(v[2])) - p0);
    const double along = (p.x - box[0].x) / std::max(1e-300, box[1].x - box[0].x);
    const double keep = 1.0 - (1.0 - simulation.far_side_density) * along;
    if (uniform(random) > keep) continue;
    cloud.positions.push_back(p + Vector3{noise(random), noise(random), noise(random)});
  }
  return cloud;
}

}  // namespace anatomesh::testing
