// Tetrahedralization of real segmented surfaces: the surface is kept and the volume agrees.
#include <gtest/gtest.h>

#include <string>

#include "anatomesh/core/error.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/verification/self_intersection.h"
#include "anatomesh/verification/surface_check.h"
#include "anatomesh/verification/volume_boundary.h"
#include "anatomesh/volume/tetrahedralize.h"
#include "test_support.h"

namespace anatomesh {
namespace {

TEST(VolumeOfRealSurfaces, FemurVolumeKeepsTheBoneSurface) {
  const auto path = testing::shared_data("surfaces/jigsaw_femur.stl");
  if (path.empty()) GTEST_SKIP() << "shared data surfaces/jigsaw_femur.stl is absent";
  const SurfaceMesh femur = read_surface(path);
  VolumeReport report;
  const TetMesh mesh = tetrahedralize_surface(femur, {}, &report);
  EXPECT_EQ(mesh.validate(), "");
  EXPECT_EQ(compare_volume_boundary(mesh, femur), "");
  const double enclosed = check_surface(femur).enclosed_volume_mm3;
  EXPECT_NEAR(report.quality.total_volume_mm3, enclosed, 1e-9 * enclosed);
  EXPECT_GT(report.quality.min_volume_mm3, 0.0);
}

TEST(VolumeOfRealSurfaces, CrossingFootBonesAreRefusedBeforeTetGen) {
  // The coarse foot bones interpenetrate (381 crossing pairs, see the verification
  // tests): the pre-flight check must refuse them and name the first pair.
  const auto path = testing::shared_data("surfaces/vtkdata_footbones.ply");
  if (path.empty()) GTEST_SKIP() << "shared data surfaces/vtkdata_footbones.ply is absent";
  const SurfaceMesh bones = read_surface(path);
  const auto crossings = find_self_intersections(bones, 1);
  ASSERT_FALSE(crossings.pairs.empty());
  try {
    tetrahedralize_surface(bones, {});
    FAIL() << "crossing bones were meshed";
  } catch (const Error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(std::to_string(crossings.intersecting_pair_count) + " pairs of intersecting triangles"),
              std::string::npos) << message;
    EXPECT_NE(message.find(std::to_string(crossings.pairs[0].first) + " and " + std::to_string(crossings.pairs[0].second)),
              std::string::npos) << message;
  }
}

}  // namespace
}  // namespace anatomesh
