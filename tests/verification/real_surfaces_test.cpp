// The checks on real scanned and segmented surfaces, against the topology measured in shared/data/README.md.
#include <gtest/gtest.h>

#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/verification/quality.h"
#include "anatomesh/verification/self_intersection.h"
#include "anatomesh/verification/surface_check.h"
#include "test_support.h"

namespace anatomesh {
namespace {

// Reads shared/data/<relative>, or skips the test when the data folder is absent.
#define READ_SHARED_SURFACE(variable, relative)                                  \
  const auto variable##_path = testing::shared_data(relative);                   \
  if (variable##_path.empty()) GTEST_SKIP() << "shared data " << relative << " is absent"; \
  const SurfaceMesh variable = read_surface(variable##_path)

TEST(VerificationOnRealSurfaces, FemurIsAClosedSphereWithoutCrossings) {
  READ_SHARED_SURFACE(femur, "surfaces/jigsaw_femur.stl");
  const auto report = check_surface(femur);
  EXPECT_EQ(report.vertex_count, 3954u);
  EXPECT_EQ(report.triangle_count, 7904u);
  EXPECT_EQ(report.euler_characteristic, 2);
  EXPECT_EQ(report.genus, 0);
  EXPECT_TRUE(report.closed && report.manifold && report.consistently_oriented);
  EXPECT_EQ(report.degenerate_triangle_count, 0u);
  EXPECT_EQ(report.duplicate_triangle_count, 0u);
  EXPECT_EQ(find_self_intersections(femur).intersecting_pair_count, 0u);
  EXPECT_GT(measure_triangle_quality(femur).min_quality, 0.0);
}

TEST(VerificationOnRealSurfaces, HipBoneHasGenusTwo) {
  READ_SHARED_SURFACE(hip, "surfaces/jigsaw_hip.stl");
  const auto report = check_surface(hip);
  EXPECT_EQ(report.euler_characteristic, -2);
  EXPECT_EQ(report.genus, 2);
  EXPECT_TRUE(report.closed && report.manifold);
  EXPECT_EQ(report.component_count, 1u);
}

TEST(VerificationOnRealSurfaces, LeftAtriumHasFiveOpenings) {
  READ_SHARED_SURFACE(atrium, "surfaces/vampy_lasc2013_b003_left_atrium.vtp");
  const auto report = check_surface(atrium);
  EXPECT_FALSE(report.closed);
  EXPECT_EQ(report.euler_characteristic, -3);
  EXPECT_EQ(report.genus, 0);  // chi = 2 - 2g - b with b = 5 openings
  EXPECT_GT(report.boundary_edge_count, 151u);  // the mitral orifice alone has 151
  EXPECT_FALSE(report.outward);              // no closed component
}

TEST(VerificationOnRealSurfaces, FootBonesAreTwentySixSpheres) {
  READ_SHARED_SURFACE(bones, "surfaces/vtkdata_footbones.ply");
  const auto report = check_surface(bones);
  EXPECT_EQ(report.component_count, 26u);
  EXPECT_EQ(report.euler_characteristic, 52);
  EXPECT_EQ(report.genus, 0);
  EXPECT_TRUE(report.closed);
  // The coarse bones interpenetrate.  An independent exact check (rational arithmetic,
  // all box-overlapping pairs) found the same 379 crossing pairs without a shared vertex;
  // the other 2 share a vertex and cross beyond it.
  EXPECT_EQ(find_self_intersections(bones).intersecting_pair_count, 381u);
}

}  // namespace
}  // namespace anatomesh
