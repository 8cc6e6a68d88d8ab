// Slice stacks and contour files through the runner and the CLI: the CT head stack, contour configs, PNG folders, bad inputs.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <sys/wait.h>

#include "anatomesh/image_io/slice_stack.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/phantoms/phantoms.h"
#include "anatomesh/pipeline/config.h"
#include "anatomesh/pipeline/runner.h"
#include "anatomesh/verification/surface_check.h"
#include "test_support.h"

namespace anatomesh::pipeline {
namespace {

namespace fs = std::filesystem;
using testing::TemporaryDirectory;

const fs::path kConfigs = fs::path(ANATOMESH_SOURCE_DIR) / "configs";

Config load_into(const fs::path& config_file, const fs::path& output, const std::vector<std::string>& stages) {
  Config config = load_config(config_file);
  for (CaseConfig& one : config.cases) {
    one.set(*find_key("", "output_directory"), output.string(), true);
    one.set(*find_key("", "stages"), stages, true);
  }
  return config;
}

void expect_closed_manifold_outward(const nlohmann::json& checks) {
  EXPECT_TRUE(checks["closed"].get<bool>());
  EXPECT_TRUE(checks["manifold"].get<bool>());
  EXPECT_TRUE(checks["outward"].get<bool>());
  EXPECT_EQ(checks["self_intersecting_pairs"].get<std::size_t>(), 0u);
}

// The done-when of issue 7: the CT head slice stack (93 raw slices named by a NRRD header) gives
// a closed, smoothed skull, through configs/head_slices.yaml (its first case).
TEST(SliceInput, HeadStackConfigGivesAClosedSkull) {
  if (testing::shared_data("slices/vtkdata_headsq/quarter.nhdr").empty()) GTEST_SKIP() << "../shared/data is absent";
  const TemporaryDirectory folder;
  Config config = load_config(kConfigs / "head_slices.yaml");
  config.cases[0].set(*find_key("", "output_directory"), folder.path().string(), true);
  ASSERT_EQ(config.cases[0].get_string("name"), "head_skull");
  const CaseResult result = run_case(config.cases[0], null_logger());
  ASSERT_TRUE(result.success) << result.error;
  EXPECT_EQ(result.report["inputs"].size(), 94u);  // the header and its 93 slices, each hashed
  const auto& read = result.report["stages"][0];
  EXPECT_EQ(read["slices"]["slices"].get<int>(), 93);
  EXPECT_FALSE(read["slices"]["interpolated"].get<bool>());  // 1.5 mm slices under 3.2 mm pixels are not thick
  expect_closed_manifold_outward(result.report["stages"][1]["checks"]);
  EXPECT_EQ(result.report["stages"][1]["checks"]["components"].get<int>(), 1);
  // Taubin's filter alone made triangles of the one-voxel walls cross, and the guard put them
  // back; after the tangential relaxation (the default) nothing crosses in the first place
  // (measured). Either way the smoothed skull is free of crossings.
  const auto& smoothed = result.report["stages"][2];
  ASSERT_EQ(smoothed["stage"].get<std::string>(), "smooth");
  expect_closed_manifold_outward(smoothed["checks"]);
  EXPECT_EQ(smoothed["checks"]["self_intersecting_pairs"].get<std::size_t>(), 0u);
  EXPECT_EQ(smoothed["smoothing"]["self_intersecting_pairs_after"].get<std::size_t>(), 0u);
  EXPECT_GT(smoothed["smoothing"]["tangential_moves"].get<std::size_t>(), 0u);
  const SurfaceMesh skull = read_surface(folder / "head_skull/skull.vtp");
  const auto box = skull.bounding_box();
  // A skull: well over 100 mm across in the slice plane, and spanning most of the 138 mm stack.
  EXPECT_GT(box[1].x - box[0].x, 100.0);
  EXPECT_GT(box[1].y - box[0].y, 100.0);
  EXPECT_GT(box[1].z - box[0].z, 90.0);
  EXPECT_GT(skull.triangle_count(), 10000u);
}

TEST(SliceInput, BranchingContourConfigGivesAClosedGenusZeroSurface) {
  const TemporaryDirectory folder;
  const Config config = load_into(kConfigs / "contour_branching.yaml", folder.path(), {"surface", "smooth"});
  const CaseResult result = run_case(config.cases[0], null_logger());
  ASSERT_TRUE(result.success) << result.error;
  const auto& read = result.report["stages"][0];
  EXPECT_EQ(read["contours"]["contours_per_slice"][0].get<int>(), 1);
  EXPECT_EQ(read["contours"]["contours_per_slice"][1].get<int>(), 2);
  for (const std::size_t stage : {1u, 2u}) {
    const auto& checks = result.report["stages"][stage]["checks"];
    expect_closed_manifold_outward(checks);
    EXPECT_EQ(checks["genus"].get<int>(), 0);
    EXPECT_EQ(checks["components"].get<int>(), 1);
  }
}

// A thick-slice PNG stack of a label map goes through the interpolation and comes out as the
// sphere it samples.
TEST(SliceInput, ThickPngStackIsInterpolatedAndExtracted) {
  const TemporaryDirectory folder;
  PhantomOptions phantom;
  phantom.shape = PhantomShape::kSphere;
  phantom.size_mm = 20.0;
  phantom.spacing = {0.5, 0.5, 2.0};
  const Image labels = make_phantom(phantom);
  fs::create_directories(folder / "png");
  write_slice_stack(labels, folder / "png" / "label%03d.png", "uint8", 0);
  const Config config = parse_config_text(
      "name: sphere\ninput: png\nstages: [surface]\nslices: {pixel_spacing: [0.5, 0.5], slice_spacing: 2.0}\n"
      "surface: {labels: [1]}\n",
      "sphere.yaml", folder.path());
  const CaseResult result = run_case(config.cases[0], null_logger());
  ASSERT_TRUE(result.success) << result.error;
  const auto& read = result.report["stages"][0];
  EXPECT_EQ(read["slices"]["slices"].get<std::size_t>(), labels.size[2]);
  EXPECT_TRUE(read["slices"]["interpolated"].get<bool>());
  EXPECT_EQ(read["slices"]["samples_per_slice_gap"].get<int>(), 4);
  EXPECT_EQ(result.report["inputs"].size(), labels.size[2]);
  const auto& checks = result.report["stages"][1]["checks"];
  expect_closed_manifold_outward(checks);
  EXPECT_EQ(checks["genus"].get<int>(), 0);
  // Sphere of radius 7 mm: 1437 mm^3; the thick slices lose part of the caps at the poles.
  EXPECT_NEAR(checks["enclosed_volume_mm3"].get<double>(), 4.0 / 3.0 * std::numbers::pi * 343.0, 0.08 * 4.0 / 3.0 * std::numbers::pi * 343.0);
}

TEST(SliceInput, BadSliceInputsFailTheCaseWithTheFileNamed) {
  const TemporaryDirectory folder;
  Image image;
  image.size = {6, 6, 4};
  image.values.assign(image.voxel_count(), 1.0f);
  fs::create_directories(folder / "gap");
  write_slice_stack(image, folder / "gap" / "s%d.png", "uint8", 1);
  fs::remove(folder / "gap" / "s2.png");
  fs::create_directories(folder / "empty");
  testing::write_text_file(folder / "bad.contours", "slice 0\ncontour\n0 0\n1 0\nslice 1\ncontour\n0 0\n1 0\n0 1\n");
  // Two small squares 1000 mm apart: the automatic pixel (the extent over 512) is wider than both.
  std::string far_apart;
  for (const char* z : {"0", "1"}) {
    far_apart += std::string("slice ") + z + "\ncontour\n0 0\n1 0\n1 1\n0 1\ncontour\n1000 0\n1001 0\n1001 1\n1000 1\n";
  }
  testing::write_text_file(folder / "far.contours", far_apart);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"input: gap/s%d.png\nslices: {first_index: 1, last_index: 4}\n", "s2.png"},
      {"input: empty\ninput_kind: slices\n", "holds no slice files"},
      {"input: bad.contours\n", "bad.contours:2"},
      {"input: far.contours\n", "give a smaller contours.pixel_size"},
  };
  for (const auto& [yaml, expected] : cases) {
    const Config config = parse_config_text("name: bad\n" + yaml + "surface: {threshold: 0.5}\n", "bad.yaml", folder.path());
    const CaseResult result = run_case(config.cases[0], null_logger());
    EXPECT_FALSE(result.success) << yaml;
    EXPECT_NE(result.error.find(expected), std::string::npos) << result.error;
    EXPECT_TRUE(result.outputs.empty());
  }
}

// ----- the CLI ---------------------------------------------------------------------------------

using testing::CommandResult;

CommandResult run_cli(const std::string& arguments, const fs::path& directory) {
  return testing::run_in_directory(ANATOMESH_CLI, arguments, directory);
}

TEST(SliceInputCli, SurfaceAcceptsContourFilesAndSlicePatterns) {
  const TemporaryDirectory folder;
  CommandResult result = run_cli("surface '" + (kConfigs / "contours/branching.contours").string() +
                                     "' -o branching.stl --pixel-size 0.3 --report branching.json",
                                 folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("closed, manifold, outward"), std::string::npos) << result.output;
  const SurfaceCheckReport check = check_surface(read_surface(folder / "branching.stl"));
  EXPECT_EQ(check.genus, 0);

  PhantomOptions phantom;
  phantom.shape = PhantomShape::kTorus;
  phantom.size_mm = 30.0;
  phantom.spacing = {0.5, 0.5, 0.5};
  write_slice_stack(make_phantom(phantom), folder / "t%03d.png", "uint8", 1);
  result = run_cli("surface 't%03d.png' -o torus.vtp --label 1 --pixel-spacing 0.5 0.5 --slice-spacing 0.5", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(check_surface(read_surface(folder / "torus.vtp")).genus, 1);

  result = run_cli("surface 'u%03d.png' -o none.vtp --label 1", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("matches no file"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(folder / "none.vtp"));
}

}  // namespace
}  // namespace anatomesh::pipeline
