// Reconstruction on real data: the merged Stanford bunny range scans against the zipper
// reconstruction of the same scans, and simulated scans (noise, uneven density) of real bone
// and sculpture surfaces against the surfaces they were taken from.
#include <gtest/gtest.h>

#include <iostream>

#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/reconstruction/reconstruct.h"
#include "anatomesh/verification/hausdorff.h"
#include "anatomesh/verification/surface_check.h"
#include "scan_simulation.h"
#include "test_support.h"

namespace anatomesh {
namespace {

#define SHARED_PATH(variable, relative)                           \
  const auto variable = testing::shared_data(relative);           \
  if (variable.empty()) GTEST_SKIP() << "shared data " << relative << " is absent"

void print_distance(const std::string& what, const HausdorffReport& distance, double diagonal) {
  std::cout << what << ": Hausdorff " << distance.max_mm << " (" << 100.0 * distance.max_mm / diagonal
            << "% of the diagonal), reconstruction->reference " << distance.from_first_max_mm << ", reference->reconstruction "
            << distance.from_second_max_mm << ", mean " << distance.mean_mm << ", samples over 1%: " << distance.samples_over_tolerance
            << " of " << distance.sample_count << "\n";
}

// The merged scans are the points the zipper surface was built from.  Grid simplification to
// 0.001 (0.4% of the diagonal) keeps the test to seconds; bench/reconstruct_bench has the rest.
//
// The perimeter bound of 6 spacings keeps the front from bridging the gaps the scanner left (the
// base that sat on the turntable): with 15 spacings those triangles lay 1.39% of the diagonal from
// the zipper, which leaves the same gaps open.  The promise is the issue's, strict and two-sided:
// within 1% of the diagonal.  Measured: 0.89% (reconstruction -> zipper), 0.74% the other way.
TEST(ReconstructRealScans, MergedBunnyScansMatchTheZipperSurface) {
  SHARED_PATH(points_path, "pointclouds/bunny_scans_merged_points.ply");
  SHARED_PATH(zipper_path, "surfaces/stanford_bunny_zipper.ply");
  const SurfaceMesh zipper = read_surface(zipper_path);  // drops the 1,113 unreferenced vertices
  const double diagonal = zipper.bounding_box_diagonal();
  ReconstructionReport report;
  const SurfaceMesh mesh = reconstruct_surface(read_point_cloud(points_path),
                                              {.grid_cell_mm = 0.001, .advancing_front_max_perimeter_spacings = 6.0}, &report);
  const SurfaceCheckReport checks = check_surface(mesh);
  EXPECT_TRUE(checks.manifold);
  EXPECT_TRUE(checks.consistently_oriented);
  EXPECT_EQ(checks.component_count, 1u);
  // Samples every 0.25% of the diagonal: fine enough for a 1% bound, a sixth of the default's cost.
  const HausdorffReport distance =
      measure_hausdorff(mesh, zipper, {.sample_spacing_mm = 0.0025 * diagonal, .tolerance_mm = 0.01 * diagonal});
  std::cout << "bunny: times " << report.seconds_preprocessing << " + " << report.seconds_reconstruction << " + "
            << report.seconds_repair << " s, hausdorff " << distance.seconds << " s\n";
  std::cout << "bunny: " << report.input_points << " points, " << report.outliers_removed << " outliers, " << report.points_used
            << " used, " << report.triangles << " triangles, " << report.holes.size() << " holes\n";
  print_distance("bunny advancing front vs zipper", distance, diagonal);
  EXPECT_LT(distance.max_mm, 0.01 * diagonal);
  EXPECT_EQ(distance.samples_over_tolerance, 0u);
  EXPECT_LT(distance.mean_mm, 0.001 * diagonal);
}

struct RealSurfaceCase {
  const char* file;
  int genus;
  // Samples before thinning: the hip's thin blade and rami need twice the femur's density for the
  // front not to bridge them (at 30000 it adds three handles).
  std::size_t point_count;
};

class ReconstructSimulatedScans : public ::testing::TestWithParam<RealSurfaceCase> {};

TEST_P(ReconstructSimulatedScans, ManifoldClosedAndWithinOnePercent) {
  SHARED_PATH(path, std::string("surfaces/") + GetParam().file);
  const SurfaceMesh truth = read_surface(path);
  const double diagonal = truth.bounding_box_diagonal();
  // 0.05% of the diagonal of noise and a density falling to 30% across the object.
  const PointCloud cloud = testing::simulate_scan(truth, {.point_count = GetParam().point_count, .far_side_density = 0.3,
                                                          .noise_relative = 0.0005, .seed = 11});
  ReconstructionReport report;
  const SurfaceMesh mesh = reconstruct_surface(cloud, {.fill_holes = true}, &report);
  const SurfaceCheckReport checks = check_surface(mesh);
  EXPECT_TRUE(checks.manifold);
  EXPECT_TRUE(checks.closed) << checks.boundary_edge_count << " boundary edges";
  EXPECT_TRUE(checks.outward);
  EXPECT_EQ(checks.genus, GetParam().genus);
  const HausdorffReport distance =
      measure_hausdorff(mesh, truth, {.sample_spacing_mm = 0.0025 * diagonal, .tolerance_mm = 0.01 * diagonal});
  std::cout << GetParam().file << ": " << report.points_used << " points, " << report.triangles << " triangles, "
            << report.holes.size() << " holes filled\n";
  print_distance(GetParam().file, distance, diagonal);
  EXPECT_LT(distance.max_mm, 0.01 * diagonal);
}

INSTANTIATE_TEST_SUITE_P(RealSurfaces, ReconstructSimulatedScans,
                         ::testing::Values(RealSurfaceCase{"jigsaw_femur.stl", 0, 30000}, RealSurfaceCase{"jigsaw_hip.stl", 2, 60000},
                                           RealSurfaceCase{"nefertiti.obj", 0, 30000}),
                         [](const auto& info) { return std::string(info.param.file).substr(0, std::string(info.param.file).find('.')); });

}  // namespace
}  // namespace anatomesh
