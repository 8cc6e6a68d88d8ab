// Point clouds through the runner: configs/bunny_points.yaml, the done-when of issue 7 for the
// merged Stanford bunny scans, measured against the zipper surface built from the same scans.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/pipeline/config.h"
#include "anatomesh/pipeline/runner.h"
#include "anatomesh/verification/hausdorff.h"
#include "test_support.h"

namespace anatomesh::pipeline {
namespace {

namespace fs = std::filesystem;

TEST(PointInput, BunnyConfigIsWithinOnePercentOfTheZipperSurface) {
  const auto zipper_path = testing::shared_data("surfaces/stanford_bunny_zipper.ply");
  if (zipper_path.empty() || testing::shared_data("pointclouds/bunny_scans_merged_points.ply").empty()) {
    GTEST_SKIP() << "../shared/data is absent";
  }
  const testing::TemporaryDirectory folder;
  Config config = load_config(fs::path(ANATOMESH_SOURCE_DIR) / "configs" / "bunny_points.yaml");
  ASSERT_EQ(config.cases.size(), 1u);
  config.cases[0].set(*find_key("", "output_directory"), folder.path().string(), true);
  const CaseResult result = run_case(config.cases[0], null_logger());
  ASSERT_TRUE(result.success) << result.error;
  // The config scales metres to millimetres; the zipper is in metres.
  SurfaceMesh zipper = read_surface(zipper_path);
  for (Vector3& p : zipper.positions()) p = p * 1000.0;
  const double diagonal = zipper.bounding_box_diagonal();
  const SurfaceMesh smoothed = read_surface(folder / "bunny_points" / "surface.ply");
  const auto& checks = result.report["stages"].back()["checks"];
  EXPECT_EQ(result.report["stages"].back()["stage"].get<std::string>(), "smooth");
  EXPECT_TRUE(checks["manifold"].get<bool>());
  EXPECT_EQ(checks["components"].get<int>(), 1);
  EXPECT_EQ(checks["self_intersecting_pairs"].get<std::size_t>(), 0u);
  const HausdorffReport distance =
      measure_hausdorff(smoothed, zipper, {.sample_spacing_mm = 0.0025 * diagonal, .tolerance_mm = 0.01 * diagonal});
  std::cout << "bunny config: " << smoothed.triangle_count() << " triangles, Hausdorff " << distance.max_mm << " mm ("
            << 100.0 * distance.max_mm / diagonal << "% of " << diagonal << " mm), output->zipper " << distance.from_first_max_mm
            << ", zipper->output " << distance.from_second_max_mm << "\n";
  EXPECT_LT(distance.max_mm, 0.01 * diagonal);
  EXPECT_EQ(distance.samples_over_tolerance, 0u);
}

}  // namespace
}  // namespace anatomesh::pipeline
