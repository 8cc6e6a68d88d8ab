// Prints, for real surfaces, the build time of the G1 geometric support and its query rates:
// patch evaluation, edge points, closest point from a global search and from a nearby triangle;
// and checks of the surface: the largest tangent-plane jump across a smooth edge (G1: ~1e-13),
// the corners whose normal is over 90° from their triangle's (the patch folds there) and the share
// of patch samples whose normal faces away from their flat triangle.
// Usage: support_bench FILE...   (features are detected first with the project's default angle)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <random>
#include <vector>

#include "anatomesh/core/timer.h"
#include "anatomesh/features/detect_features.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/support/geometric_support.h"

int main(int argc, char** argv) {
  using namespace anatomesh;
  if (argc < 2) {
    std::fprintf(stderr, "usage: support_bench FILE...\n");
    return 2;
  }
  std::printf("| surface | triangles | creases | build (ms) | evaluate (M/s) | edge point (M/s) | closest, global (k/s) | closest, from neighbour (k/s) | mean steps | max tangent-plane jump (rad) | folded corners | folded samples (%%) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int i = 1; i < argc; ++i) {
    try {
      SurfaceMesh mesh = read_surface(argv[i]);
      mesh.compact();
      detect_features(mesh, {});
      const Stopwatch build_clock;
      const GeometricSupport support = GeometricSupport::build(mesh);
      const double build_seconds = build_clock.seconds();

      std::mt19937 random(1);
      std::uniform_real_distribution<double> uniform(0.0, 1.0);
      std::uniform_int_distribution<std::uint32_t> pick(0, mesh.triangle_slot_count() - 1);
      const int count = 200000;
      std::vector<std::pair<std::uint32_t, std::array<double, 3>>> locations(count);
      for (auto& [t, lambda] : locations) {
        t = pick(random);
        lambda = {uniform(random), uniform(random), uniform(random)};
        const double sum = lambda[0] + lambda[1] + lambda[2];
        for (double& value : lambda) value /= sum;
      }
      double checksum = 0.0;
      const Stopwatch evaluate_clock;
      for (const auto& [t, lambda] : locations) checksum += support.evaluate(TriangleId(t), lambda).position.x;
      const double evaluate_rate = count / evaluate_clock.seconds();
      const Stopwatch edge_clock;
      for (const auto& [t, lambda] : locations) checksum += support.edge_point(Corner(3 * t), lambda[0]).position.y;
      const double edge_rate = count / edge_clock.seconds();

      // Closest-point queries: points on the support moved off it by 2% of the mean edge length.
      const double offset = 0.02 * mesh.bounding_box_diagonal() / std::sqrt(static_cast<double>(mesh.triangle_count()));
      const int query_count = 20000;
      std::vector<Vector3> queries;
      std::vector<std::uint32_t> hints;
      for (int q = 0; q < query_count; ++q) {
        const auto& [t, lambda] = locations[q];
        const SupportPoint point = support.evaluate(TriangleId(t), lambda);
        queries.push_back(point.position + ((q % 2) ? offset : -offset) * point.normal);
        const Corner across = support.mesh().opposite(Corner(3 * t));
        hints.push_back(across.valid() ? SurfaceMesh::triangle_of(across).index() : t);
      }
      long steps = 0;
      const Stopwatch global_clock;
      for (const Vector3& q : queries) {
        const ClosestPoint found = support.closest_point(q);
        steps += found.steps;
        checksum += found.distance;
      }
      const double global_rate = query_count / global_clock.seconds();
      const Stopwatch local_clock;
      for (int q = 0; q < query_count; ++q) checksum += support.closest_point(queries[q], TriangleId(hints[q])).distance;
      const double local_rate = query_count / local_clock.seconds();
      double worst_jump = 0.0;
      for (std::uint32_t c = 0; c < 3 * mesh.triangle_slot_count(); ++c) {
        const Corner across = mesh.opposite(Corner(c));
        if (!across.valid() || across.index() < c || (mesh.edge_tags(Corner(c)) & kEdgeRidge)) continue;
        for (int k = 1; k <= 9; ++k) {
          const EdgePoint point = support.edge_point(Corner(c), 0.1 * k);
          // Unoriented: at a fold the two sides share the plane with opposite normals.
          worst_jump = std::max(worst_jump, std::atan2(norm(cross(point.normal, point.opposite_normal)),
                                                       std::abs(dot(point.normal, point.opposite_normal))));
        }
      }
      long folded = 0, samples = 0;
      for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
        const Vector3 flat = normalized(mesh.triangle_normal_unnormalized(TriangleId(t)));
        for (int a = 1; a < 6; ++a)
          for (int b = 1; a + b < 6; ++b) {
            ++samples;
            if (dot(support.evaluate(TriangleId(t), {a / 6.0, b / 6.0, 1.0 - (a + b) / 6.0}).normal, flat) < 0.0) ++folded;
          }
      }
      std::printf("| %s | %u | %zu | %.1f | %.2f | %.2f | %.0f | %.0f | %.1f | %.1e | %zu | %.3f |\n", argv[i], mesh.triangle_count(),
                  support.report().crease_edge_count, 1e3 * build_seconds, evaluate_rate / 1e6, edge_rate / 1e6,
                  global_rate / 1e3, local_rate / 1e3, static_cast<double>(steps) / query_count, worst_jump,
                  support.report().folded_corner_count, 100.0 * folded / samples);
      if (checksum == 42.0) std::printf("\n");  // keeps the loops from being optimised away
    } catch (const std::exception& error) {
      std::printf("| %s | failed: %s |\n", argv[i], error.what());
    }
  }
  return 0;
}
