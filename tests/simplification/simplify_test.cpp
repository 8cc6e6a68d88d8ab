// Property tests of the simplifier: the two-sided Hausdorff bound measured by brute force,
// topology, labels and features kept, shapes above the floor.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "anatomesh/core/error.h"
#include "anatomesh/core/topology.h"
#include "anatomesh/simplification/simplify.h"
#include "test_support.h"

namespace anatomesh {
namespace {

// Exact point-triangle distance by projection onto the plane and the three edges: written
// separately from the simplifier's kernel so the test does not trust the code it checks.
double point_triangle_distance(const Vector3& p, const Vector3& a, const Vector3& b, const Vector3& c) {
  const Vector3 n = normalized(cross(b - a, c - a));
  const Vector3 q = p - dot(p - a, n) * n;
  const double s0 = dot(cross(b - a, q - a), n), s1 = dot(cross(c - b, q - b), n), s2 = dot(cross(a - c, q - c), n);
  if (s0 >= 0 && s1 >= 0 && s2 >= 0) return std::abs(dot(p - a, n));
  double best = 1e300;
  for (auto [s, e] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
    const double t = std::clamp(dot(p - s, e - s) / squared_norm(e - s), 0.0, 1.0);
    best = std::min(best, norm(p - (s + t * (e - s))));
  }
  return best;
}

// One-sided: max over dense samples of `from` of the distance to `to` (brute force).
double one_sided_distance(const SurfaceMesh& from, const SurfaceMesh& to, int divisions) {
  double worst = 0;
  for (std::uint32_t t = 0; t < from.triangle_slot_count(); ++t) {
    if (!from.is_triangle_alive(TriangleId(t))) continue;
    const auto v = from.triangle(TriangleId(t));
    const Vector3 a = from.position(VertexId(v[0])), b = from.position(VertexId(v[1])), c = from.position(VertexId(v[2]));
    for (int i = 0; i <= divisions; ++i) {
      for (int j = 0; i + j <= divisions; ++j) {
        const Vector3 p = (i * a + j * b + (divisions - i - j) * c) / static_cast<double>(divisions);
        double best = 1e300;
        for (std::uint32_t u = 0; u < to.triangle_slot_count(); ++u) {
          const auto w = to.triangle(TriangleId(u));
          best = std::min(best, point_triangle_distance(p, to.position(VertexId(w[0])), to.position(VertexId(w[1])), to.position(VertexId(w[2]))));
        }
        worst = std::max(worst, best);
      }
    }
  }
  return worst;
}

long euler(const SurfaceMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    const auto v = mesh.triangle(TriangleId(t));
    for (int i = 0; i < 3; ++i) edges[std::minmax(v[i], v[(i + 1) % 3])]++;
  }
  return static_cast<long>(mesh.vertex_count()) - static_cast<long>(edges.size()) + static_cast<long>(mesh.triangle_count());
}

double min_quality(const SurfaceMesh& mesh) {
  double worst = 1;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    const double area = mesh.triangle_area(TriangleId(t));
    const auto v = mesh.triangle(TriangleId(t));
    double sum = 0;
    for (int i = 0; i < 3; ++i) sum += squared_norm(mesh.position(VertexId(v[i])) - mesh.position(VertexId(v[(i + 1) % 3])));
    worst = std::min(worst, 4.0 * std::sqrt(3.0) * area / sum);
  }
  return worst;
}

TEST(Simplify, SphereStaysWithinTheTwoSidedBound) {
  const SurfaceMesh input = testing::make_icosphere(4, 10.0);
  SurfaceMesh mesh = input;
  const double epsilon = 0.05;
  const SimplifyReport report = simplify(mesh, {.hausdorff = epsilon});
  ASSERT_EQ(mesh.validate(), "");
  // Chords of 2·sqrt(2ερ) ≈ 1.8 mm at the working tolerance, against 0.8 mm input edges.
  EXPECT_LT(report.output_triangle_count, input.triangle_count() * 2 / 5) << "a 0.05 mm bound on a 10 mm sphere allows far fewer triangles";
  EXPECT_EQ(report.output_triangle_count, mesh.triangle_count());
  EXPECT_LE(one_sided_distance(mesh, input, 4), epsilon * 1.02);
  EXPECT_LE(one_sided_distance(input, mesh, 2), epsilon * 1.02);
  EXPECT_EQ(euler(mesh), 2);
  EXPECT_GE(min_quality(mesh), 0.2);
}

TEST(Simplify, RelativeToleranceAndTorusGenus) {
  const SurfaceMesh input = testing::make_torus(60, 24, 10.0, 3.0);
  SurfaceMesh mesh = input;
  const SimplifyReport report = simplify(mesh, {.hausdorff_relative = 0.005});
  EXPECT_NEAR(report.hausdorff_mm, 0.005 * input.bounding_box_diagonal(), 1e-12);
  ASSERT_EQ(mesh.validate(), "");
  EXPECT_LT(mesh.triangle_count(), input.triangle_count());
  EXPECT_EQ(euler(mesh), 0) << "genus 1 kept";
  EXPECT_LE(one_sided_distance(mesh, input, 3), report.hausdorff_mm * 1.02);
  EXPECT_LE(one_sided_distance(input, mesh, 1), report.hausdorff_mm * 1.02);
}

TEST(Simplify, FlatGridKeepsBoundaryAndLabelInterface) {
  const SurfaceMesh input = testing::make_grid(12, 12);  // labels 1 | 2 split at x = 6
  SurfaceMesh mesh = input;
  simplify(mesh, {.hausdorff = 0.01});
  ASSERT_EQ(mesh.validate(), "");
  EXPECT_LT(mesh.triangle_count(), input.triangle_count() / 4) << "a plane needs few triangles";
  // Areas per label and the outline are unchanged.
  std::map<std::int32_t, double> area_in, area_out;
  for (std::uint32_t t = 0; t < input.triangle_slot_count(); ++t) area_in[input.label(TriangleId(t))] += input.triangle_area(TriangleId(t));
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) area_out[mesh.label(TriangleId(t))] += mesh.triangle_area(TriangleId(t));
  EXPECT_NEAR(area_out[1], area_in[1], 1e-9);
  EXPECT_NEAR(area_out[2], area_in[2], 1e-9);
  // Every triangle of label 1 is left of the interface.
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    const auto v = mesh.triangle(TriangleId(t));
    for (int i = 0; i < 3; ++i) {
      const double x = mesh.position(VertexId(v[i])).x;
      if (mesh.label(TriangleId(t)) == 1) {
        EXPECT_LE(x, 6.0 + 1e-12);
      } else {
        EXPECT_GE(x, 6.0 - 1e-12);
      }
    }
  }
}

TEST(Simplify, CubeCornersAndRidgesSurvive) {
  // A cube whose faces are split finely (longest edges first), so there is much to remove while
  // its 12 ridges and 8 corners must stay exactly.
  SurfaceMesh cube = testing::make_cube(4.0);
  for (std::uint32_t t = 0; t < cube.triangle_slot_count(); ++t) cube.set_label(TriangleId(t), 0);
  for (int round = 0; round < 600; ++round) {
    Corner longest;
    double longest_length = 0;
    for (std::uint32_t c = 0; c < 3 * cube.triangle_slot_count(); ++c) {
      const Corner corner(c);
      const double length = squared_norm(cube.position(cube.vertex(SurfaceMesh::next(corner))) - cube.position(cube.vertex(SurfaceMesh::prev(corner))));
      if (length > longest_length) {
        longest_length = length;
        longest = corner;
      }
    }
    split_edge(cube, longest, 0.5 * (cube.position(cube.vertex(SurfaceMesh::next(longest))) + cube.position(cube.vertex(SurfaceMesh::prev(longest)))));
  }
  ASSERT_EQ(cube.validate(), "");
  const std::uint32_t fine_count = cube.triangle_count();
  const SimplifyReport report = simplify(cube, {.hausdorff = 0.01});
  ASSERT_EQ(cube.validate(), "");
  EXPECT_EQ(cube.triangle_count(), 12u) << "a cube needs two triangles per face";
  EXPECT_EQ(report.features.ridge_edge_count > 0, true);
  EXPECT_LT(cube.triangle_count(), fine_count / 4);
  EXPECT_EQ(report.collapse_count, (fine_count - 12) / 2);
  int corners_found = 0;
  double volume = 0;
  for (std::uint32_t v = 0; v < cube.vertex_slot_count(); ++v) {
    const Vector3 p = cube.position(VertexId(v));
    // Every vertex is on the surface of the cube [0,4]^3.
    const double on_face = std::min({std::abs(p.x), std::abs(p.x - 4), std::abs(p.y), std::abs(p.y - 4), std::abs(p.z), std::abs(p.z - 4)});
    EXPECT_LT(on_face, 1e-9);
    const bool corner = (std::abs(p.x) < 1e-12 || std::abs(p.x - 4) < 1e-12) && (std::abs(p.y) < 1e-12 || std::abs(p.y - 4) < 1e-12) &&
                        (std::abs(p.z) < 1e-12 || std::abs(p.z - 4) < 1e-12);
    corners_found += corner;
  }
  for (std::uint32_t t = 0; t < cube.triangle_slot_count(); ++t) {
    const auto v = cube.triangle(TriangleId(t));
    volume += dot(cube.position(VertexId(v[0])), cross(cube.position(VertexId(v[1])), cube.position(VertexId(v[2])))) / 6.0;
  }
  EXPECT_EQ(corners_found, 8);
  EXPECT_NEAR(volume, 64.0, 1e-9);
}

TEST(Simplify, RejectsAmbiguousTolerance) {
  SurfaceMesh mesh = testing::make_icosphere(1);
  EXPECT_THROW(simplify(mesh, {}), Error);
  EXPECT_THROW(simplify(mesh, {.hausdorff = 0.1, .hausdorff_relative = 0.01}), Error);
  EXPECT_THROW(simplify(mesh, {.hausdorff = -1.0}), Error);
  EXPECT_THROW(simplify(mesh, {.hausdorff_relative = 2.0}), Error);
}

}  // namespace
}  // namespace anatomesh
