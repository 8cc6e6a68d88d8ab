// Tests of the triangle and tetrahedron quality measures on shapes with known values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "anatomesh/verification/quality.h"
#include "test_support.h"

namespace anatomesh {
namespace {

SurfaceMesh single_triangle(const Vector3& a, const Vector3& b, const Vector3& c) {
  return SurfaceMesh::from_triangles({a, b, c}, {{0, 1, 2}});
}

// A regular tetrahedron of edge sqrt(8), positively oriented.
TetMesh regular_tetrahedron() {
  TetMesh mesh;
  mesh.points = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  mesh.tetrahedra = {{0, 1, 2, 3}};
  if (tetrahedron_signed_volume(mesh.points[0], mesh.points[1], mesh.points[2], mesh.points[3]) < 0) {
    std::swap(mesh.tetrahedra[0][2], mesh.tetrahedra[0][3]);
  }
  mesh.region_labels = {7};
  mesh.boundary_triangles = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  mesh.boundary_labels = {1, 1, 2, 2};
  return mesh;
}

TEST(TriangleQuality, EquilateralTriangleHasQualityOne) {
  const auto report = measure_triangle_quality(single_triangle({0, 0, 0}, {2, 0, 0}, {1, std::sqrt(3.0), 0}));
  EXPECT_NEAR(report.min_quality, 1.0, 1e-12);
  EXPECT_NEAR(report.mean_quality, 1.0, 1e-12);
  EXPECT_NEAR(report.min_angle_deg, 60.0, 1e-9);
  EXPECT_NEAR(report.max_angle_deg, 60.0, 1e-9);
  ASSERT_EQ(report.quality.counts.size(), 10u);
  EXPECT_EQ(report.quality.counts.back(), 1u);  // q = 1 falls into the last bin
}

TEST(TriangleQuality, RightIsoscelesTriangle) {
  const auto report = measure_triangle_quality(single_triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}));
  // 4·sqrt(3)·(1/2) / (1 + 1 + 2) = sqrt(3)/2.
  EXPECT_NEAR(report.min_quality, std::sqrt(3.0) / 2.0, 1e-12);
  EXPECT_NEAR(report.min_angle_deg, 45.0, 1e-9);
  EXPECT_NEAR(report.max_angle_deg, 90.0, 1e-9);
  EXPECT_EQ(report.quality.counts[8], 1u);  // 0.866 in [0.8, 0.9)
}

TEST(TriangleQuality, IcosphereStatistics) {
  const auto mesh = testing::make_icosphere(3);
  const auto report = measure_triangle_quality(mesh);
  EXPECT_GT(report.min_quality, 0.8);
  EXPECT_LE(report.min_quality, report.mean_quality);
  EXPECT_LT(report.mean_quality, 1.0);
  EXPECT_LT(report.min_angle_deg, 60.0);
  EXPECT_GT(report.max_angle_deg, 60.0);
  const auto total = std::accumulate(report.quality.counts.begin(), report.quality.counts.end(), std::size_t{0});
  EXPECT_EQ(total, mesh.triangle_count());
}

TEST(TetQuality, RegularTetrahedron) {
  const auto report = measure_tet_quality(regular_tetrahedron());
  const double dihedral = std::acos(1.0 / 3.0) * 180.0 / std::acos(-1.0);  // 70.5288°
  EXPECT_EQ(report.tetrahedron_count, 1u);
  EXPECT_EQ(report.point_count, 4u);
  EXPECT_NEAR(report.min_dihedral_deg, dihedral, 1e-9);
  EXPECT_NEAR(report.max_dihedral_deg, dihedral, 1e-9);
  EXPECT_NEAR(report.mean_dihedral_deg, dihedral, 1e-9);
  EXPECT_NEAR(report.max_radius_edge_ratio, std::sqrt(6.0) / 4.0, 1e-12);
  EXPECT_NEAR(report.mean_radius_edge_ratio, std::sqrt(6.0) / 4.0, 1e-12);
  // Edge a = sqrt(8): volume a³/(6·sqrt(2)) = 8/3.
  EXPECT_NEAR(report.min_volume_mm3, 8.0 / 3.0, 1e-12);
  EXPECT_NEAR(report.total_volume_mm3, 8.0 / 3.0, 1e-12);
  ASSERT_EQ(report.volume_per_region_mm3.size(), 1u);
  EXPECT_NEAR(report.volume_per_region_mm3.at(7), 8.0 / 3.0, 1e-12);
  // Each face: sqrt(3)/4 · 8 = 2·sqrt(3).
  EXPECT_NEAR(report.boundary_area_per_label_mm2.at(1), 4.0 * std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(report.boundary_area_per_label_mm2.at(2), 4.0 * std::sqrt(3.0), 1e-12);
  ASSERT_EQ(report.dihedral_deg.counts.size(), 18u);
  EXPECT_EQ(report.dihedral_deg.counts[7], 6u);  // 70.5° in [70, 80)
}

TEST(TetQuality, CornerTetrahedronAndInversion) {
  TetMesh mesh;
  mesh.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.tetrahedra = {{0, 1, 2, 3}, {0, 2, 1, 3}};
  mesh.region_labels = {1, 2};
  const auto report = measure_tet_quality(mesh);
  // The corner tetrahedron has three right dihedral angles at the origin and
  // acos(1/sqrt(3)) = 54.7356° at the others.
  EXPECT_NEAR(report.max_dihedral_deg, 90.0, 1e-9);
  EXPECT_NEAR(report.min_dihedral_deg, std::acos(1.0 / std::sqrt(3.0)) * 180.0 / std::acos(-1.0), 1e-9);
  EXPECT_NEAR(report.min_volume_mm3, -1.0 / 6.0, 1e-15);
  EXPECT_NEAR(report.total_volume_mm3, 0.0, 1e-15);
  EXPECT_NEAR(report.volume_per_region_mm3.at(1), 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(report.volume_per_region_mm3.at(2), -1.0 / 6.0, 1e-15);
  // Circumcentre (1/2, 1/2, 1/2): R = sqrt(3)/2 over the shortest edge 1.
  EXPECT_NEAR(report.max_radius_edge_ratio, std::sqrt(3.0) / 2.0, 1e-12);
}

TEST(TetQuality, SliverHasExtremeAngles) {
  TetMesh mesh;
  // Four points nearly on a square: a flat sliver.
  mesh.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 1e-3}, {0, 1, 0}};
  mesh.tetrahedra = {{0, 1, 2, 3}};
  mesh.region_labels = {0};
  const auto report = measure_tet_quality(mesh);
  EXPECT_LT(report.min_dihedral_deg, 1.0);
  EXPECT_GT(report.max_dihedral_deg, 179.0);
  EXPECT_GT(report.max_radius_edge_ratio, 0.7);  // R ≈ sqrt(2)/2 · ... over edge 1
}

TEST(TetQuality, EmptyMesh) {
  const auto report = measure_tet_quality(TetMesh{});
  EXPECT_EQ(report.tetrahedron_count, 0u);
  EXPECT_EQ(report.total_volume_mm3, 0.0);
}

}  // namespace
}  // namespace anatomesh

#include "anatomesh/core/triangle_geometry.h"
#include "anatomesh/verification/hausdorff.h"

namespace anatomesh {
namespace {

// Regression: a sample budget below six samples per triangle made the spacing grow forever.
TEST(Hausdorff, TinyBudgetStillTerminatesAndMeasures) {
  const SurfaceMesh fine = testing::make_icosphere(3, 1.0);
  SurfaceMesh scaled = fine;
  for (std::uint32_t v = 0; v < scaled.vertex_slot_count(); ++v) scaled.set_position(VertexId(v), 1.1 * scaled.position(VertexId(v)));
  const HausdorffReport report = measure_hausdorff(fine, scaled, {.tolerance_mm = 0.05, .max_samples_per_side = 10});
  EXPECT_NEAR(report.max_mm, 0.1, 0.01);  // the spheres are 0.1 apart along every normal
  EXPECT_EQ(report.fraction_over_tolerance, 1.0);
}

TEST(Hausdorff, IdenticalSurfacesAreAtZeroAndShiftedOnesAtTheShift) {
  const SurfaceMesh a = testing::make_torus(30, 12, 3.0, 1.0);
  EXPECT_LT(measure_hausdorff(a, a, {.sample_spacing_mm = 0.05}).max_mm, 1e-12);
  SurfaceMesh b = a;
  for (std::uint32_t v = 0; v < b.vertex_slot_count(); ++v) b.set_position(VertexId(v), b.position(VertexId(v)) + Vector3{0, 0, 0.2});
  const HausdorffReport shifted = measure_hausdorff(a, b, {.sample_spacing_mm = 0.05, .tolerance_mm = 0.1});
  EXPECT_GT(shifted.max_mm, 0.15);
  EXPECT_LE(shifted.max_mm, 0.2 + 1e-9);
  EXPECT_GT(shifted.samples_over_tolerance, 0u);
}

// The measurement against brute force: the same barycentric grid on every triangle of each side,
// each sample's distance the minimum over every triangle of the other side. CGAL's search with
// the hints of the previous samples must find the same maximum and mean.
double brute_force_side(const SurfaceMesh& from, const SurfaceMesh& to, double spacing, double& sum, std::size_t& count) {
  double worst = 0.0;
  for (std::uint32_t t = 0; t < from.triangle_slot_count(); ++t) {
    const auto v = from.triangle(TriangleId(t));
    const Vector3 a = from.position(VertexId(v[0])), b = from.position(VertexId(v[1])), c = from.position(VertexId(v[2]));
    const double longest = std::sqrt(std::max({squared_norm(b - a), squared_norm(c - b), squared_norm(a - c)}));
    const int n = std::max(2, static_cast<int>(std::ceil(longest / spacing)));
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        const int k = n - i - j;
        const Vector3 p = (double(i) / n) * a + (double(j) / n) * b + (double(k) / n) * c;
        double nearest = std::numeric_limits<double>::infinity();
        for (std::uint32_t u = 0; u < to.triangle_slot_count(); ++u) {
          const auto w = to.triangle(TriangleId(u));
          nearest = std::min(nearest, squared_distance_to_triangle(p, to.position(VertexId(w[0])), to.position(VertexId(w[1])),
                                                                   to.position(VertexId(w[2]))));
        }
        worst = std::max(worst, std::sqrt(nearest));
        sum += std::sqrt(nearest);
        ++count;
      }
    }
  }
  return worst;
}

TEST(Hausdorff, MatchesBruteForceOnABumpySphere) {
  const SurfaceMesh sphere = testing::make_icosphere(3, 10.0);
  SurfaceMesh bumpy = testing::make_icosphere(2, 10.0);
  for (std::uint32_t v = 0; v < bumpy.vertex_slot_count(); ++v) {
    const Vector3 p = bumpy.position(VertexId(v));
    bumpy.set_position(VertexId(v), (1.0 + 0.03 * std::sin(3.0 * p.x) * std::cos(2.0 * p.y)) * p);
  }
  // Spacings finer than both sides' edges (1.3 and 2.6 mm: the samples measured in tiles), between
  // them, and coarser than both (each sample by the tree's search).
  for (const double spacing : {0.25, 0.7, 2.0, 3.0}) {
    const HausdorffReport report = measure_hausdorff(sphere, bumpy, {.sample_spacing_mm = spacing, .tolerance_mm = 0.2});
    double sum = 0.0;
    std::size_t count = 0;
    const double forward = brute_force_side(sphere, bumpy, spacing, sum, count);
    const double backward = brute_force_side(bumpy, sphere, spacing, sum, count);
    ASSERT_EQ(report.sample_spacing_mm, spacing);
    EXPECT_EQ(report.sample_count, count) << spacing;
    EXPECT_NEAR(report.from_first_max_mm, forward, 1e-9) << spacing;
    EXPECT_NEAR(report.from_second_max_mm, backward, 1e-9) << spacing;
    EXPECT_NEAR(report.mean_mm, sum / static_cast<double>(count), 1e-9) << spacing;
    EXPECT_GT(report.max_mm, 0.1) << spacing;  // the bumps are up to 0.3 mm
  }
}

// Zero-area triangles (collinear corners, as marching cubes can make) are measured too: a sample
// on one is at its segment's distance, never NaN, and the tiled and untiled paths agree with
// brute force.
TEST(Hausdorff, DegenerateTrianglesAreMeasured) {
  std::vector<Vector3> positions = {{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {0, 4, 0}, {1, 1, 0.5}, {2, 2, 0.5}, {3, 3, 0.5}};
  const SurfaceMesh flawed = SurfaceMesh::from_triangles(positions, {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}});
  const SurfaceMesh square = SurfaceMesh::from_triangles({{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {0, 4, 0}}, {{0, 1, 2}, {0, 2, 3}});
  for (const double spacing : {0.1, 10.0}) {
    const HausdorffReport report = measure_hausdorff(flawed, square, {.sample_spacing_mm = spacing});
    EXPECT_NEAR(report.from_first_max_mm, 0.5, 1e-12) << spacing;   // the segment lies 0.5 above the square
    EXPECT_NEAR(report.from_second_max_mm, 0.0, 1e-12) << spacing;  // the square is part of both
    EXPECT_TRUE(std::isfinite(report.mean_mm)) << spacing;
    const HausdorffReport backward = measure_hausdorff(square, flawed, {.sample_spacing_mm = spacing});
    EXPECT_NEAR(backward.from_second_max_mm, 0.5, 1e-12) << spacing;
    EXPECT_TRUE(std::isfinite(backward.mean_mm)) << spacing;
  }
}

// Far apart surfaces: a tile's box, grown by its distance to the other surface, meets hundreds of
// the fine sphere's triangles, and the tile's samples go to the tree's search one by one. Either
// way the figures are brute force's.
TEST(Hausdorff, MatchesBruteForceBetweenFarApartSurfaces) {
  const SurfaceMesh fine = testing::make_icosphere(4, 10.0);
  const SurfaceMesh coarse = testing::make_icosphere(0, 15.0);
  const double spacing = 0.5;
  const HausdorffReport report = measure_hausdorff(coarse, fine, {.sample_spacing_mm = spacing});
  double sum = 0.0;
  std::size_t count = 0;
  const double forward = brute_force_side(coarse, fine, spacing, sum, count);
  const double backward = brute_force_side(fine, coarse, spacing, sum, count);
  EXPECT_EQ(report.sample_count, count);
  EXPECT_NEAR(report.from_first_max_mm, forward, 1e-9);
  EXPECT_NEAR(report.from_second_max_mm, backward, 1e-9);
  EXPECT_NEAR(report.mean_mm, sum / static_cast<double>(count), 1e-9);
  EXPECT_GT(report.max_mm, 4.0);  // the icosahedron's corners are 5 mm out
}

}  // namespace
}  // namespace anatomesh
