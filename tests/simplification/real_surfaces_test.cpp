// The geometric mesh of real scanned surfaces (../shared/data, skipped when absent), checked by
// the verification module: within ε both ways, no crossing, and the shape promise of the
// geometric-mesh issue (quality ≥ 0.1, no angle below 3°), which rests on the closing repair pass
// merging the ridge lines that leave a corner at a very small angle on noisy scans.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <tuple>
#include <utility>

#include "anatomesh/extraction/extract_surface.h"
#include "anatomesh/image_io/image_io.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/simplification/simplify.h"
#include "anatomesh/smoothing/taubin_smoothing.h"
#include "anatomesh/verification/hausdorff.h"
#include "anatomesh/verification/quality.h"
#include "anatomesh/verification/self_intersection.h"
#include "test_support.h"

namespace anatomesh {
namespace {

long euler_characteristic(const SurfaceMesh& mesh) {
  std::size_t edges = 0;
  for (std::uint32_t c = 0; c < 3 * mesh.triangle_slot_count(); ++c) {
    if (!mesh.is_triangle_alive(SurfaceMesh::triangle_of(Corner(c)))) continue;
    const Corner o = mesh.opposite(Corner(c));
    edges += !o.valid() || o.index() > c;
  }
  return static_cast<long>(mesh.vertex_count()) - static_cast<long>(edges) + static_cast<long>(mesh.triangle_count());
}

// A surface of ../shared/data/surfaces simplified with `options` and measured against its input;
// empty when the file is absent.
struct SimplifiedScan {
  SurfaceMesh input, mesh;
  SimplifyReport report;
  HausdorffReport measured;
};
std::optional<SimplifiedScan> simplify_shared_surface(const std::string& name, const SimplifyOptions& options) {
  const auto path = testing::shared_data("surfaces/" + name);
  if (path.empty() || !std::filesystem::exists(path)) return std::nullopt;
  SimplifiedScan scan;
  scan.mesh = read_surface(path);
  scan.mesh.compact();
  scan.input = scan.mesh;
  scan.report = simplify(scan.mesh, options);
  scan.measured = measure_hausdorff(scan.mesh, scan.input, {.tolerance_mm = scan.report.hausdorff_mm});
  return scan;
}

class RealGeometricMesh : public ::testing::TestWithParam<std::tuple<std::string, double>> {};

TEST_P(RealGeometricMesh, StaysWithinEpsilonWithoutSlivers) {
  const auto& [name, relative] = GetParam();
  const auto scan = simplify_shared_surface(name, {.hausdorff_relative = relative});
  if (!scan) GTEST_SKIP() << "../shared/data/surfaces/" << name << " is absent";
  const auto& [input, mesh, report, measured] = *scan;
  EXPECT_LT(report.output_triangle_count, report.input_triangle_count / 5);
  EXPECT_LE(measured.max_mm, 1.02 * report.hausdorff_mm);
  const TriangleQualityReport quality = measure_triangle_quality(mesh);
  EXPECT_GE(quality.min_quality, 0.1);
  EXPECT_GE(quality.min_angle_deg, 3.0);
  EXPECT_EQ(find_self_intersections(mesh, 1).intersecting_pair_count, 0u);
  EXPECT_EQ(euler_characteristic(mesh), euler_characteristic(input));
  EXPECT_EQ(mesh.validate(), "");
}

INSTANTIATE_TEST_SUITE_P(Scans, RealGeometricMesh,
                         ::testing::Combine(::testing::Values("nefertiti.obj", "stanford_bunny_zipper.ply"), ::testing::Values(0.001, 0.005)),
                         [](const auto& info) {
                           std::string name = std::get<0>(info.param);
                           name = name.substr(0, name.find('.'));
                           return name + (std::get<1>(info.param) < 0.002 ? "_0_1_percent" : "_0_5_percent");
                         });

// A tighter normal cone (20°, the built-in demo's, a closer support for the remesher) leaves
// slivers between ridges that the ordinary passes may not remove; the closing repair takes them at
// its own, wider cone. The bunny at 0.1% kept one at 0.014 before the repair had that cone.
TEST(RealGeometricMesh, RepairKeepsTheQualityFloorUnderATightNormalCone) {
  const auto scan = simplify_shared_surface("stanford_bunny_zipper.ply", {.hausdorff_relative = 0.001, .normal_angle_deg = 20.0});
  if (!scan) GTEST_SKIP() << "../shared/data/surfaces/stanford_bunny_zipper.ply is absent";
  const auto& [input, mesh, report, measured] = *scan;
  const TriangleQualityReport quality = measure_triangle_quality(mesh);
  EXPECT_GE(quality.min_quality, 0.1);
  EXPECT_GE(quality.min_angle_deg, 3.0);
  EXPECT_LE(measured.max_mm, 1.02 * report.hausdorff_mm);
  EXPECT_EQ(find_self_intersections(mesh, 1).intersecting_pair_count, 0u);
  EXPECT_EQ(mesh.validate(), "");
}

// The result-to-input check samples each new edge at its own step of at most the working ε: the
// distance from the result to the input peaks on the result's edges, and on the grid of at most 8
// divisions a long edge was sampled up to 2.5 ε apart. Measured with that grid: the foot bones at
// 0.5% 0.996 ε, the hip at 0.1% 0.967 ε; with the edges at their own step 0.870 ε and 0.891 ε.
// Held to 0.92 ε: the checks work to 0.85 ε, and what the samples miss stays small.
TEST(RealGeometricMesh, LongEdgesAreSampledAtTheirOwnStep) {
  for (const auto& [name, relative] : {std::pair<std::string, double>{"vtkdata_footbones.ply", 0.005}, {"jigsaw_hip.stl", 0.001}}) {
    const auto scan = simplify_shared_surface(name, {.hausdorff_relative = relative});
    if (!scan) GTEST_SKIP() << "../shared/data/surfaces/" << name << " is absent";
    EXPECT_LE(scan->measured.from_first_max_mm, 0.92 * scan->report.hausdorff_mm) << name;
    EXPECT_LE(scan->measured.max_mm, 0.92 * scan->report.hausdorff_mm) << name;
  }
}

// A marching-cubes organ (the frog's liver, label 10, largest component, smoothed with the
// defaults): 151,840 triangles on 1 × 1 × 1.5 mm voxels, the surface of Table I that comes closest
// to its bound — at 0.1% the result's side measured 0.993 ε (in a bulge between the nodes of a
// new triangle's grid, which is checked at 0.85 ε), 0.945 ε since the collapse queue holds each
// edge once. Within ε with no sampling slack.
TEST(RealGeometricMesh, MarchingCubesLiverStaysWithinEpsilon) {
  const auto path = testing::shared_data("volumes/vtkdata_frog/frogtissue.mhd");
  if (path.empty() || !std::filesystem::exists(path)) GTEST_SKIP() << "../shared/data/volumes/vtkdata_frog/frogtissue.mhd is absent";
  const Image image = read_image(path);
  SurfaceMesh mesh = extract_surface(image, {.labels = {10}, .largest_component = true});
  smooth_taubin(mesh, {});
  mesh.compact();
  const SurfaceMesh input = mesh;
  const SimplifyReport report = simplify(mesh, {.hausdorff_relative = 0.001});
  const HausdorffReport measured = measure_hausdorff(mesh, input, {.tolerance_mm = report.hausdorff_mm});
  std::cout << "liver: " << report.input_triangle_count << " -> " << report.output_triangle_count << " triangles, result side "
            << measured.from_first_max_mm / report.hausdorff_mm << " eps, input side " << measured.from_second_max_mm / report.hausdorff_mm
            << " eps\n";
  EXPECT_LT(report.output_triangle_count, report.input_triangle_count / 3);
  EXPECT_LE(measured.max_mm, report.hausdorff_mm);
  EXPECT_EQ(find_self_intersections(mesh, 1).intersecting_pair_count, 0u);
  EXPECT_EQ(euler_characteristic(mesh), euler_characteristic(input));
}

}  // namespace
}  // namespace anatomesh
