// Reconstruction on analytic shapes (every method), the report, and the bad inputs that must
// fail with a clear message.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <thread>

#include "anatomesh/reconstruction/reconstruct.h"
#include "anatomesh/verification/hausdorff.h"
#include "anatomesh/verification/surface_check.h"
#include "scan_simulation.h"
#include "test_support.h"

namespace anatomesh {
namespace {

using testing::expect_error;

// Sampling both surfaces every 0.25% of the diagonal resolves a 1% bound with room to spare.
double hausdorff(const SurfaceMesh& a, const SurfaceMesh& b) {
  return measure_hausdorff(a, b, {.sample_spacing_mm = 0.0025 * b.bounding_box_diagonal()}).max_mm;
}

PointCloud sphere_scan(std::size_t count, unsigned seed = 3) {
  return testing::simulate_scan(testing::make_icosphere(5, 20.0), {.point_count = count, .noise_relative = 0.0002, .seed = seed});
}

TEST(Reconstruct, MethodNamesRoundTrip) {
  for (const auto method : {ReconstructionMethod::kAdvancingFront, ReconstructionMethod::kScaleSpace, ReconstructionMethod::kPoisson}) {
    EXPECT_EQ(parse_reconstruction_method(reconstruction_method_name(method)), method);
  }
  EXPECT_FALSE(parse_reconstruction_method("marching-cubes").has_value());
}

TEST(Reconstruct, AdvancingFrontOnASphereScanIsManifoldAndClose) {
  const SurfaceMesh truth = testing::make_icosphere(5, 20.0);
  ReconstructionReport report;
  const SurfaceMesh mesh = reconstruct_surface(sphere_scan(6000), {.fill_holes = true}, &report);
  EXPECT_EQ(mesh.validate(), "");
  const SurfaceCheckReport checks = check_surface(mesh);
  EXPECT_TRUE(checks.manifold);
  EXPECT_TRUE(checks.closed) << checks.boundary_edge_count << " boundary edges";
  EXPECT_TRUE(checks.outward);
  EXPECT_EQ(checks.genus, 0);
  EXPECT_TRUE(report.closed);
  EXPECT_EQ(report.method, "advancing-front");
  EXPECT_GT(report.points_used, 3000u);
  EXPECT_GT(report.raw_triangles, 2 * report.points_used - 100);
  // The points interpolate a sphere of radius 20 with 0.01 mm noise: within 1% of the diagonal.
  EXPECT_LT(hausdorff(mesh, truth), 0.01 * truth.bounding_box_diagonal());
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) EXPECT_EQ(mesh.label(TriangleId(t)), 1);
}

TEST(Reconstruct, ScaleSpaceOnASphereScanIsManifoldAndClose) {
  const SurfaceMesh truth = testing::make_icosphere(5, 20.0);
  ReconstructionReport report;
  const SurfaceMesh mesh = reconstruct_surface(sphere_scan(6000, 4), {.method = ReconstructionMethod::kScaleSpace, .label = 7}, &report);
  const SurfaceCheckReport checks = check_surface(mesh);
  EXPECT_TRUE(checks.manifold);
  EXPECT_TRUE(checks.consistently_oriented);
  EXPECT_EQ(report.method, "scale-space");
  EXPECT_EQ(mesh.label(TriangleId(0)), 7);
  EXPECT_LT(hausdorff(mesh, truth), 0.01 * truth.bounding_box_diagonal());
}

TEST(Reconstruct, PoissonOnATorusScanIsClosedWithGenusOne) {
  const SurfaceMesh truth = testing::make_torus(96, 48, 20.0, 7.0);
  const PointCloud cloud = testing::simulate_scan(truth, {.point_count = 12000, .noise_relative = 0.0002, .seed = 5});
  ReconstructionReport report;
  const SurfaceMesh mesh = reconstruct_surface(cloud, {.method = ReconstructionMethod::kPoisson, .poisson_distance_spacing_factor = 0.25}, &report);
  std::cout << "torus poisson: " << report.triangles << " triangles, Hausdorff " << hausdorff(mesh, truth) << ", times "
            << report.seconds_preprocessing << " " << report.seconds_reconstruction << " " << report.seconds_repair << "\n";
  const SurfaceCheckReport checks = check_surface(mesh);
  EXPECT_TRUE(checks.closed);
  EXPECT_TRUE(checks.manifold);
  EXPECT_TRUE(checks.outward);
  EXPECT_EQ(checks.genus, 1);
  EXPECT_TRUE(report.normals_estimated);
  EXPECT_TRUE(report.holes.empty());
  EXPECT_LT(hausdorff(mesh, truth), 0.01 * truth.bounding_box_diagonal());
}

// Points spread evenly over a sphere of radius 10 (a Fibonacci lattice), with outward normals.
PointCloud fibonacci_sphere(std::size_t count) {
  PointCloud cloud;
  cloud.source = "fibonacci.xyz";
  for (std::size_t i = 0; i < count; ++i) {
    const double z = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(count);
    const double r = std::sqrt(1.0 - z * z), angle = 2.399963 * static_cast<double>(i);
    const Vector3 normal{r * std::cos(angle), r * std::sin(angle), z};
    cloud.positions.push_back(10.0 * normal);
    cloud.normals.push_back(normal);
  }
  return cloud;
}

// Where CGAL's surface mesher finds no level set, or only a scrap of one: on these clouds
// CGAL's one-call Poisson function crashed (segmentation fault on an empty complex: 1000 points)
// or returned a single triangle (100 points without normals). Each is now an error naming the
// cloud; 3000 points are enough.
TEST(Reconstruct, PoissonThatFindsNoClosedSurfaceIsAnErrorNotACrash) {
  for (const std::size_t count : {100, 1000}) {
    for (const bool with_normals : {true, false}) {
      PointCloud cloud = fibonacci_sphere(count);
      if (!with_normals) cloud.normals.clear();
      const std::string message =
          testing::error_message([&] { reconstruct_surface(cloud, {.method = ReconstructionMethod::kPoisson}); });
      EXPECT_NE(message.find("fibonacci.xyz: "), std::string::npos) << count << " points: '" << message << "'";
      EXPECT_TRUE(message.find("found no surface") != std::string::npos || message.find("not closed") != std::string::npos)
          << count << " points: '" << message << "'";
    }
  }
  ReconstructionReport report;
  const SurfaceMesh mesh = reconstruct_surface(fibonacci_sphere(3000), {.method = ReconstructionMethod::kPoisson}, &report);
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(check_surface(mesh).closed);
}

// CGAL's default random generator is seeded from the clock; two runs a second apart used to give
// different Poisson surfaces (the torus above measured 0.58-0.78 mm run to run).
TEST(Reconstruct, SameCloudGivesTheSameSurfaceOnEveryRun) {
  const PointCloud cloud = sphere_scan(3000);
  const ReconstructionOptions options{.method = ReconstructionMethod::kPoisson};
  const SurfaceMesh first = reconstruct_surface(cloud, options);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  const SurfaceMesh second = reconstruct_surface(cloud, options);
  ASSERT_EQ(first.vertex_count(), second.vertex_count());
  ASSERT_EQ(first.triangle_count(), second.triangle_count());
  for (std::uint32_t v = 0; v < first.vertex_slot_count(); ++v) EXPECT_EQ(first.position(VertexId(v)), second.position(VertexId(v)));
}

TEST(Reconstruct, ScaleConvertsMetresToMillimetres) {
  PointCloud cloud = sphere_scan(3000);
  for (Vector3& p : cloud.positions) p *= 0.001;  // the scan in metres
  const SurfaceMesh mesh = reconstruct_surface(cloud, {.scale = 1000.0});
  EXPECT_NEAR(mesh.bounding_box_diagonal(), testing::make_icosphere(5, 20.0).bounding_box_diagonal(), 0.5);
}

TEST(Reconstruct, OutliersAreRemovedAndGridThins) {
  PointCloud cloud = sphere_scan(6000);
  const std::size_t clean = cloud.positions.size();
  // 30 far points scattered around the sphere, e.g. dust seen by the scanner.
  for (int i = 0; i < 30; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / 30.0;
    cloud.positions.push_back({35.0 * std::cos(angle), 35.0 * std::sin(angle), 5.0 * (i % 7)});
  }
  ReconstructionReport report;
  const SurfaceMesh mesh = reconstruct_surface(cloud, {.grid_cell_mm = 1.5}, &report);
  EXPECT_GE(report.outliers_removed, 30u);
  EXPECT_LE(report.outliers_removed, 30u + clean / 100);  // a clean point is rarely judged an outlier
  EXPECT_GT(report.simplification_removed, 0u);
  EXPECT_LT(mesh.bounding_box_diagonal(), 2.0 * 20.0 * std::sqrt(3.0) * 1.02);
}

TEST(Reconstruct, HolesAreReportedAndFilled) {
  // A sphere scan with a cap missing (z > 14): the reconstruction has one hole of perimeter
  // about 2 pi sqrt(20^2 - 14^2) = 89.7 mm.
  PointCloud cloud = sphere_scan(8000);
  std::erase_if(cloud.positions, [](const Vector3& p) { return p.z > 14.0; });
  ReconstructionReport open_report;
  const SurfaceMesh open = reconstruct_surface(cloud, {}, &open_report);
  ASSERT_GE(open_report.holes.size(), 1u);
  double largest = 0.0;
  for (const HoleReport& hole : open_report.holes) largest = std::max(largest, hole.perimeter_mm);
  EXPECT_NEAR(largest, 2.0 * std::numbers::pi * std::sqrt(400.0 - 196.0), 10.0);
  EXPECT_FALSE(open_report.closed);
  EXPECT_FALSE(check_surface(open).closed);

  ReconstructionReport filled_report;
  const SurfaceMesh filled = reconstruct_surface(cloud, {.fill_holes = true}, &filled_report);
  EXPECT_EQ(filled_report.holes_filled, filled_report.holes.size());
  EXPECT_GT(filled_report.hole_triangles_added, 0u);
  const SurfaceCheckReport checks = check_surface(filled);
  EXPECT_TRUE(checks.closed && checks.manifold && checks.outward);
  EXPECT_EQ(checks.genus, 0);
}

// ----- bad inputs ---------------------------------------------------------------------------
TEST(ReconstructBadInput, EmptyCloud) {
  PointCloud cloud;
  cloud.source = "empty.xyz";
  expect_error([&] { reconstruct_surface(cloud); }, {"empty.xyz", "empty"});
}

TEST(ReconstructBadInput, TooFewPoints) {
  PointCloud cloud;
  cloud.source = "few.xyz";
  for (int i = 0; i < 10; ++i) cloud.positions.push_back({double(i % 3), double(i % 5), double(i % 7)});
  expect_error([&] { reconstruct_surface(cloud); }, {"few.xyz", "too few points: 10", "at least 20"});
}

TEST(ReconstructBadInput, CollinearPoints) {
  PointCloud cloud;
  cloud.source = "line.xyz";
  for (int i = 0; i < 100; ++i) cloud.positions.push_back({0.1 * i, 0.2 * i, -0.3 * i});
  expect_error([&] { reconstruct_surface(cloud); }, {"line.xyz", "collinear"});
}

TEST(ReconstructBadInput, CoplanarPoints) {
  PointCloud cloud;
  cloud.source = "plane.xyz";
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 30; ++j) cloud.positions.push_back({double(i), double(j), 0.5 * i - 0.25 * j + 3.0});
  }
  expect_error([&] { reconstruct_surface(cloud); }, {"plane.xyz", "coplanar"});
}

TEST(ReconstructBadInput, CoincidentPoints) {
  PointCloud cloud;
  cloud.positions.assign(50, Vector3{1, 2, 3});
  expect_error([&] { reconstruct_surface(cloud); }, {"coincide"});
}

TEST(ReconstructBadInput, NanCoordinatesNameThePoint) {
  PointCloud cloud = sphere_scan(500);
  cloud.source = "scan.xyz";
  cloud.positions[17].y = std::numeric_limits<double>::quiet_NaN();
  expect_error([&] { reconstruct_surface(cloud); }, {"scan.xyz", "point 17", "non-finite"});
}

TEST(ReconstructBadInput, NanInAFileNamesThePoint) {
  testing::TemporaryDirectory folder;
  std::string text;
  for (int i = 0; i < 40; ++i) text += std::to_string(i % 4) + " " + std::to_string(i % 5) + " " + std::to_string(i % 3) + "\n";
  text += "1 nan 2\n";
  testing::write_text_file(folder / "nan.xyz", text);
  expect_error([&] { reconstruct_surface(read_point_cloud(folder / "nan.xyz")); }, {"nan.xyz", "point 40", "non-finite"});
}

TEST(ReconstructBadInput, PoissonNeedsNonZeroNormals) {
  PointCloud cloud = sphere_scan(500);
  cloud.normals.assign(cloud.positions.size(), Vector3{0, 0, 1});
  cloud.normals[3] = {};
  expect_error([&] { reconstruct_surface(cloud, {.method = ReconstructionMethod::kPoisson}); }, {"point 3", "zero or non-finite normal"});
}

TEST(ReconstructBadInput, OptionsOutOfRange) {
  expect_error([&] { reconstruct_surface(sphere_scan(500), {.neighbors = 2}); }, {"neighbors"});
  expect_error([&] { reconstruct_surface(sphere_scan(500), {.scale = -1.0}); }, {"scale"});
}

TEST(ReconstructBadInput, EverythingRemovedByTheGrid) {
  // A grid cell larger than the object leaves one point per cell: too few to reconstruct.
  expect_error([&] { reconstruct_surface(sphere_scan(500), {.grid_cell_mm = 100.0}); },
               {"too few points after outlier removal and simplification"});
}

}  // namespace
}  // namespace anatomesh
