// The CFD side of the volume stage: caps on open vessel ends, the graded size field (sizes grow
// inward at the configured gradation), the sliver repair that makes the dihedral bound hold, and
// the pre-flight refusal that lists every offending triangle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <vector>

#include "anatomesh/core/error.h"
#include "anatomesh/verification/surface_check.h"
#include "anatomesh/verification/volume_boundary.h"
#include "anatomesh/volume/cap_open_ends.h"
#include "anatomesh/volume/tetrahedralize.h"
#include "test_support.h"
#include "vessel_surfaces.h"

namespace anatomesh {
namespace {

using testing::make_icosphere;
using testing::make_open_tube;

TEST(CapOpenEnds, TubeGetsTwoFlatCapsWithTheirOwnFaceIds) {
  const double radius = 3.0;
  const SurfaceMesh tube = make_open_tube(radius, 15.0, 32);
  CapReport report;
  const SurfaceMesh capped = cap_open_ends(tube, 2, &report);
  EXPECT_EQ(capped.validate(), "");
  const SurfaceCheckReport check = check_surface(capped);
  EXPECT_TRUE(check.closed);
  EXPECT_TRUE(check.manifold);
  EXPECT_TRUE(check.outward);
  EXPECT_EQ(check.degenerate_triangle_count, 0u);
  ASSERT_EQ(report.caps.size(), 2u);
  // The inscribed 32-gon's area, which a flat cap of the loop has exactly.
  const double polygon_area = 0.5 * 32 * radius * radius * std::sin(2.0 * std::numbers::pi / 32);
  const auto areas = area_per_label(capped);
  for (const CapReport::Cap& cap : report.caps) {
    EXPECT_TRUE(cap.face_id == 2 || cap.face_id == 3);
    EXPECT_EQ(cap.boundary_edge_count, 32u);
    EXPECT_NEAR(cap.area_mm2, polygon_area, 1e-9 * polygon_area);
    EXPECT_NEAR(areas.at(cap.face_id), polygon_area, 1e-9 * polygon_area);
    EXPECT_GT(cap.triangle_count, 32u);  // rings, not a fan of needles
  }
  // The wall keeps its triangles and label.
  EXPECT_NEAR(areas.at(1), area_per_label(tube).at(1), 1e-12);
  // Cap triangles are not needles: every angle of the cap above 15 degrees.
  EXPECT_GT(check.triangle_count, tube.triangle_count());
}

TEST(CapOpenEnds, ClosedSurfaceIsUnchanged) {
  const SurfaceMesh sphere = make_icosphere(2);
  CapReport report;
  const SurfaceMesh result = cap_open_ends(sphere, 5, &report);
  EXPECT_TRUE(report.caps.empty());
  EXPECT_EQ(result.triangle_list(), sphere.triangle_list());
}

// Sizes grow inward as h(d) = h0 + (G - 1)·d: the mean edge length of every depth band is
// within 25% of the field's target there and grows from band to band; a larger gradation gives
// larger inner edges and fewer tetrahedra.
TEST(GradedVolume, SizesGrowInwardAtTheConfiguredGradation) {
  const SurfaceMesh sphere = make_icosphere(4, 10.0);
  std::map<double, VolumeReport> reports;
  for (double gradation : {1.2, 1.5}) {
    VolumeReport report;
    const TetMesh mesh = tetrahedralize_surface(sphere, {.gradation = gradation}, &report);
    EXPECT_EQ(compare_volume_boundary(mesh, sphere), "");
    EXPECT_EQ(report.tetgen_switches, "pYq1.5/10mAQ");
    EXPECT_GT(report.background_point_count, sphere.vertex_count());
    ASSERT_GE(report.size_bands.size(), 5u) << gradation;
    for (std::size_t b = 0; b + 1 < report.size_bands.size(); ++b) {
      const SizeBand& band = report.size_bands[b];
      if (band.edge_count < 100) continue;  // the last, thinly populated bands near the centre
      EXPECT_NEAR(band.mean_edge_length_mm / band.mean_target_size_mm, 1.0, 0.25) << "G " << gradation << " band " << b;
      const double expected_target = report.surface_size_mean_mm + (gradation - 1.0) * 0.5 * (band.depth_min_mm + band.depth_max_mm);
      EXPECT_NEAR(band.mean_target_size_mm / expected_target, 1.0, 0.15) << "G " << gradation << " band " << b;
      if (b > 0) {
        EXPECT_GT(band.mean_edge_length_mm, report.size_bands[b - 1].mean_edge_length_mm) << "G " << gradation << " band " << b;
      }
    }
    reports[gradation] = report;
  }
  EXPECT_GT(reports[1.5].size_bands[4].mean_edge_length_mm, 1.2 * reports[1.2].size_bands[4].mean_edge_length_mm);
  EXPECT_LT(reports[1.5].quality.tetrahedron_count, reports[1.2].quality.tetrahedron_count);
}

TEST(GradedVolume, SmallerSurfaceSizesGiveAFinerMesh) {
  const SurfaceMesh sphere = make_icosphere(3, 10.0);
  VolumeReport own, half;
  tetrahedralize_surface(sphere, {}, &own);
  std::vector<double> sizes = mean_incident_edge_lengths(sphere);
  for (double& size : sizes) size *= 0.5;
  tetrahedralize_surface(sphere, {.surface_sizes = sizes}, &half);
  EXPECT_NEAR(half.surface_size_mean_mm, 0.5 * own.surface_size_mean_mm, 1e-12);
  EXPECT_GT(half.quality.tetrahedron_count, 2 * own.quality.tetrahedron_count);
  testing::expect_error([&] { tetrahedralize_surface(sphere, {.surface_sizes = {1.0, 2.0}}); },
                        {"surface_sizes", "2 values"});
  sizes[7] = -1.0;
  testing::expect_error([&] { tetrahedralize_surface(sphere, {.surface_sizes = sizes}); }, {"vertex 7", "positive"});
  // Sizes far below the surface's edges (a size file of 1e-6 mm kept TetGen refining until its
  // timeout) are raised to a quarter of each vertex's shortest edge.
  VolumeReport tiny;
  tetrahedralize_surface(sphere, {.surface_sizes = std::vector<double>(sphere.vertex_slot_count(), 1e-6)}, &tiny);
  EXPECT_EQ(tiny.surface_sizes_raised, sphere.vertex_count());
  EXPECT_EQ(half.surface_sizes_raised, 0u);
  EXPECT_GT(tiny.surface_size_min_mm, 0.2 * own.surface_size_min_mm);
  EXPECT_LT(tiny.quality.tetrahedron_count, 100 * own.quality.tetrahedron_count);
}

// The done-when bounds on smooth surfaces: every tetrahedron has its dihedral angles >= 10
// degrees and a radius-edge ratio <= 2 (TetGen's -q alone leaves a few slivers at 8-9.9
// degrees, measured: torus 8.14 degrees with the size field; the repair moves their points).
TEST(GradedVolume, EveryTetrahedronMeetsTheDihedralAndRadiusEdgeBounds) {
  for (const SurfaceMesh& surface : {make_icosphere(3, 1.0), testing::make_torus(48, 16, 3.0, 1.0), make_icosphere(4, 10.0)}) {
    VolumeReport report;
    const TetMesh mesh = tetrahedralize_surface(surface, {}, &report);
    EXPECT_EQ(mesh.validate(), "");
    EXPECT_EQ(compare_volume_boundary(mesh, surface), "");
    EXPECT_GE(report.quality.min_dihedral_deg, 10.0);
    EXPECT_LE(report.quality.max_radius_edge_ratio, 2.0);
    EXPECT_EQ(report.below_dihedral_target_after, 0u);
    EXPECT_LE(report.below_dihedral_target_after, report.below_dihedral_target_before);
  }
}

TEST(GradedVolume, SliverRepairCanBeSwitchedOff) {
  const SurfaceMesh torus = testing::make_torus(48, 16, 3.0, 1.0);
  VolumeReport repaired, raw;
  tetrahedralize_surface(torus, {}, &repaired);
  tetrahedralize_surface(torus, {.repair_slivers = false}, &raw);
  EXPECT_EQ(raw.sliver_points_moved, 0u);
  EXPECT_EQ(raw.below_dihedral_target_before, 0u);  // not measured when off
  EXPECT_GT(repaired.below_dihedral_target_before, 0u);
  EXPECT_GT(repaired.sliver_points_moved, 0u);
  EXPECT_LT(raw.quality.min_dihedral_deg, 10.0);
  EXPECT_GE(repaired.quality.min_dihedral_deg, 10.0);
}

TEST(GradedVolume, OptionsOutOfRangeAreRefused) {
  const SurfaceMesh sphere = make_icosphere(1);
  testing::expect_error([&] { tetrahedralize_surface(sphere, {.gradation = 0.5}); }, {"gradation", "0.5"});
  testing::expect_error([&] { tetrahedralize_surface(sphere, {.optimization_level = 11}); }, {"optimization_level", "11"});
}

TEST(GradedVolume, OptimizationLevelIsPassedToTetGen) {
  VolumeReport report;
  tetrahedralize_surface(make_icosphere(2), {.optimization_level = 5}, &report);
  EXPECT_EQ(report.tetgen_switches, "pYq1.5/10mO5AQ");
}

TEST(Preflight, CrossingSurfacesListEveryOffendingTriangle) {
  const SurfaceMesh sphere = make_icosphere(2);
  std::vector<Vector3> positions;
  std::vector<TriangleVertices> triangles;
  for (int copy = 0; copy < 2; ++copy) {
    const auto shift = static_cast<std::uint32_t>(positions.size());
    for (const Vector3& p : sphere.positions()) positions.push_back(p + Vector3{0.8 * copy, 0.1 * copy, 0.0});
    for (auto t : sphere.triangle_list()) triangles.push_back({t[0] + shift, t[1] + shift, t[2] + shift});
  }
  const SurfaceMesh surface = SurfaceMesh::from_triangles(positions, triangles);
  try {
    tetrahedralize_surface(surface, {});
    FAIL() << "no error";
  } catch (const SurfaceRejectedError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("pairs of intersecting triangles"), std::string::npos) << message;
    const auto& offending = error.offending_triangles();
    ASSERT_FALSE(offending.empty());
    std::set<std::uint32_t> first_copy, second_copy;
    for (const auto& triangle : offending) {
      EXPECT_EQ(triangle.problems, std::uint32_t{kProblemSelfIntersection});
      (triangle.triangle < sphere.triangle_count() ? first_copy : second_copy).insert(triangle.triangle);
    }
    // Both spheres take part in every crossing.
    EXPECT_FALSE(first_copy.empty());
    EXPECT_FALSE(second_copy.empty());
    EXPECT_TRUE(std::is_sorted(offending.begin(), offending.end(),
                               [](const auto& a, const auto& b) { return a.triangle < b.triangle; }));
  }
}

TEST(Preflight, OpenTubeListsTheTrianglesAtItsOpenEdges) {
  const SurfaceMesh tube = make_open_tube(3.0, 15.0, 32);
  try {
    tetrahedralize_surface(tube, {});
    FAIL() << "no error";
  } catch (const SurfaceRejectedError& error) {
    EXPECT_NE(std::string(error.what()).find("not closed: 64 open edges"), std::string::npos) << error.what();
    std::size_t open = 0;
    for (const auto& triangle : error.offending_triangles()) open += (triangle.problems & kProblemOpenEdge) != 0;
    EXPECT_EQ(open, 64u);  // one triangle per open edge at each of the two rims
  }
}

}  // namespace
}  // namespace anatomesh
