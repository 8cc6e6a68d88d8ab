// End-to-end runs of the pipeline on phantoms: outputs, reports, batches with failing cases.
#include <gtest/gtest.h>

#include <fstream>
#include <limits>

#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/mesh_io/volume_io.h"
#include "anatomesh/pipeline/config.h"
#include "anatomesh/pipeline/runner.h"
#include "test_support.h"

namespace anatomesh::pipeline {
namespace {

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream stream(path);
  return nlohmann::json::parse(stream);
}

TEST(Runner, SpherePhantomEndToEnd) {
  testing::TemporaryDirectory folder;
  const Config config = parse_config_text(
      "name: sphere\nphantom: {shape: sphere, size: 20, spacing: [1, 1, 1]}\nsmooth: {iterations: 10}\n"
      "stages: [surface, smooth, simplify, volume]\n"
      "output:\n  surface_files: [surface.vtp, surface.stl]\n  volume_files: [volume.vtu, volume.msh, volume.mesh]\n",
      "inline.yaml", folder.path());
  const CaseResult result = run_case(config.cases[0], null_logger());
  ASSERT_TRUE(result.success) << result.error;
  EXPECT_EQ(result.outputs.size(), 5u);
  const nlohmann::json report = read_json(folder / "anatomesh_output/sphere/report.json");
  EXPECT_TRUE(report["success"].get<bool>());
  ASSERT_EQ(report["stages"].size(), 5u);  // read, surface, smooth, simplify, volume
  const auto& surface = report["stages"][1];
  EXPECT_EQ(surface["stage"], "surface");
  EXPECT_TRUE(surface["checks"]["closed"].get<bool>());
  EXPECT_TRUE(surface["checks"]["outward"].get<bool>());
  EXPECT_EQ(surface["checks"]["euler_characteristic"], 2);
  EXPECT_LE(surface["label_boundary_distance"]["max_mm"].get<double>(), surface["label_boundary_distance"]["bound_mm"].get<double>());
  const auto& smooth = report["stages"][2];
  EXPECT_LT(std::abs(smooth["smoothing"]["volume_change_percent"].get<double>()), 1.0);
  // The thickness bound, measured apart from the smoothing: a sphere 14 mm across has no thin
  // part within the reach of 8 mean edge lengths (7.8 mm).
  EXPECT_TRUE(smooth["promises_kept"].get<bool>());
  EXPECT_EQ(smooth["thickness"]["thin_vertices"].get<std::size_t>(), 0u);
  EXPECT_GT(smooth["thickness"]["search_mm"].get<double>(), 6.0);
  EXPECT_LT(smooth["thickness"]["search_mm"].get<double>(), 10.0);
  EXPECT_EQ(smooth["thickness"]["vertices_over_bound"].get<std::size_t>(), 0u);
  const auto& simplify = report["stages"][3];
  EXPECT_EQ(simplify["stage"], "simplify");
  EXPECT_TRUE(simplify["promises_kept"].get<bool>());
  EXPECT_LE(simplify["hausdorff"]["max_mm"].get<double>(), 1.02 * simplify["hausdorff"]["bound_mm"].get<double>());
  EXPECT_LT(simplify["simplification"]["output_triangles"].get<int>(), simplify["simplification"]["input_triangles"].get<int>());
  const auto& volume = report["stages"][4];
  EXPECT_GT(volume["volume"]["quality"]["tetrahedra"].get<int>(), 100);
  EXPECT_TRUE(volume["boundary_matches_surface"].get<bool>());
  // The outputs are readable and agree with each other.
  const SurfaceMesh written = read_surface(folder / "anatomesh_output/sphere/surface.vtp");
  EXPECT_EQ(written.triangle_count(), simplify["simplification"]["output_triangles"].get<std::uint32_t>());
  const TetMesh tets = read_volume(folder / "anatomesh_output/sphere/volume.msh");
  EXPECT_EQ(tets.boundary_triangles.size(), written.triangle_count());
  EXPECT_EQ(tets.validate(), "");
  // A sphere of radius 7 mm: the tetrahedra fill about its volume.
  double total = 0;
  for (const auto& t : tets.tetrahedra) total += tetrahedron_signed_volume(tets.points[t[0]], tets.points[t[1]], tets.points[t[2]], tets.points[t[3]]);
  EXPECT_NEAR(total, 4.0 / 3.0 * std::acos(-1.0) * 7.0 * 7.0 * 7.0, 0.1 * 1437.0);
}

// With a metric stage before it, the volume stage takes its surface sizes from the metric's field
// (no file in between): the size field's surface sizes are the metric's.
TEST(Runner, VolumeTakesItsSurfaceSizesFromTheMetricStage) {
  testing::TemporaryDirectory folder;
  const Config config = parse_config_text(
      "name: sphere\nphantom: {shape: sphere, size: 20, spacing: [1, 1, 1]}\nsmooth: {iterations: 10}\n"
      "stages: [surface, smooth, metric, volume]\nmetric: {hausdorff: 0.05, h_min: 0.8, h_max: 3}\n",
      "inline.yaml", folder.path());
  const CaseResult result = run_case(config.cases[0], null_logger());
  ASSERT_TRUE(result.success) << result.error;
  const auto& metric = result.report["stages"][3];
  const auto& volume = result.report["stages"][4];
  ASSERT_EQ(metric["stage"], "metric");
  ASSERT_EQ(volume["stage"], "volume");
  EXPECT_EQ(volume["size_source"], "metric stage");
  EXPECT_NEAR(volume["volume"]["size_field"]["surface_size_min_mm"].get<double>(), metric["metric"]["size_min_mm"].get<double>(), 1e-9);
  EXPECT_NEAR(volume["volume"]["size_field"]["surface_size_max_mm"].get<double>(), metric["metric"]["size_max_mm"].get<double>(), 1e-9);
  EXPECT_TRUE(volume["boundary_matches_surface"].get<bool>());
}

TEST(Runner, BatchGoesOnPastAFailingCase) {
  testing::TemporaryDirectory folder;
  const Config config = parse_config_text(
      "stages: [surface]\nphantom: {size: 16, spacing: [1, 1, 1]}\n"
      "cases:\n"
      "  - {name: good, phantom: {shape: sphere}}\n"
      "  - {name: missing, input: does_not_exist.nii.gz, phantom: {}}\n"
      "  - {name: also_good, phantom: {shape: torus}}\n",
      "batch.yaml", folder.path());
  const BatchResult batch = run_batch(config, null_logger());
  ASSERT_EQ(batch.cases.size(), 3u);
  EXPECT_EQ(batch.failure_count(), 1u);
  EXPECT_TRUE(batch.cases[0].success) << batch.cases[0].error;
  EXPECT_FALSE(batch.cases[1].success);
  EXPECT_NE(batch.cases[1].error.find("does_not_exist.nii.gz"), std::string::npos) << batch.cases[1].error;
  EXPECT_TRUE(batch.cases[2].success) << batch.cases[2].error;
  // The failing case has a report saying why, and no mesh outputs.
  const nlohmann::json report = read_json(folder / "anatomesh_output/missing/report.json");
  EXPECT_FALSE(report["success"].get<bool>());
  EXPECT_FALSE(std::filesystem::exists(folder / "anatomesh_output/missing/surface.vtp"));
  // The torus keeps its genus.
  const nlohmann::json torus = read_json(folder / "anatomesh_output/also_good/report.json");
  EXPECT_EQ(torus["stages"][1]["checks"]["genus"], 1);
}

// A case that fails where an earlier run of it succeeded removes that run's meshes: its report
// says there are no outputs, and the old files beside it would pass for this run's.
TEST(Runner, AFailedRunRemovesTheMeshesOfTheRunBefore) {
  testing::TemporaryDirectory folder;
  const std::string common = "name: c\noutput_directory: out\nstages: [surface, smooth]\noutput: {surface_files: [s.vtp, s.stl]}\n";
  const Config good = parse_config_text(common + "phantom: {shape: sphere, size: 10, spacing: [1, 1, 1]}\n", "x.yaml", folder.path());
  ASSERT_TRUE(run_case(good.cases[0], null_logger()).success);
  ASSERT_TRUE(std::filesystem::exists(folder / "out/c/s.vtp"));
  testing::write_text_file(folder / "out/c/notes.txt", "the user's own file in the case folder");
  const Config bad = parse_config_text(common + "input: missing.nii.gz\n", "x.yaml", folder.path());
  const CaseResult failed = run_case(bad.cases[0], null_logger());
  EXPECT_FALSE(failed.success);
  EXPECT_FALSE(std::filesystem::exists(folder / "out/c/s.vtp"));
  EXPECT_FALSE(std::filesystem::exists(folder / "out/c/s.stl"));
  EXPECT_TRUE(std::filesystem::exists(folder / "out/c/notes.txt"));
  ASSERT_TRUE(failed.report.contains("stale_outputs_removed")) << failed.report.dump(1);
  EXPECT_EQ(failed.report["stale_outputs_removed"].size(), 2u);
}

// A re-run that succeeds with fewer outputs removes the earlier run's other files and says so: a
// probe found an earlier run's files left beside a new report. The earlier report goes before the
// first file is written, so that a write stopped half-way (Ctrl-C) leaves no report saying
// success beside files it does not describe.
TEST(Runner, ARunRemovesTheEarlierOutputsItDoesNotWriteAgain) {
  testing::TemporaryDirectory folder;
  const std::string common = "name: c\noutput_directory: out\nstages: [surface, smooth]\nphantom: {shape: sphere, size: 10, spacing: [1, 1, 1]}\n";
  ASSERT_TRUE(run_case(parse_config_text(common + "output: {surface_files: [s.vtp, s.stl]}\n", "x.yaml", folder.path()).cases[0],
                       null_logger()).success);
  ASSERT_TRUE(std::filesystem::exists(folder / "out/c/s.stl"));
  testing::write_text_file(folder / "out/c/notes.txt", "the user's own file in the case folder");
  const CaseResult again =
      run_case(parse_config_text(common + "output: {surface_files: [s.vtp]}\n", "x.yaml", folder.path()).cases[0], null_logger());
  ASSERT_TRUE(again.success) << again.error;
  EXPECT_TRUE(std::filesystem::exists(folder / "out/c/s.vtp"));
  EXPECT_FALSE(std::filesystem::exists(folder / "out/c/s.stl"));
  EXPECT_TRUE(std::filesystem::exists(folder / "out/c/notes.txt"));
  ASSERT_TRUE(again.report.contains("stale_outputs_removed")) << again.report.dump(1);
  ASSERT_EQ(again.report["stale_outputs_removed"].size(), 1u) << again.report.dump(1);
  EXPECT_NE(again.report["stale_outputs_removed"][0].get<std::string>().find("s.stl"), std::string::npos);
  // The report on disk is this run's.
  EXPECT_EQ(read_json(folder / "out/c/report.json")["outputs"].size(), 1u);
}

// The OpenFOAM case's polyMesh of an earlier run went the same way only after a probe found it
// left beside a failed report: the mesh goes, the case's own settings (system/) stay.
TEST(Runner, AFailedRunRemovesTheOpenFoamMeshOfTheRunBefore) {
  testing::TemporaryDirectory folder;
  std::filesystem::create_directories(folder / "out/c/foam/constant/polyMesh");
  std::filesystem::create_directories(folder / "out/c/foam/system");
  testing::write_text_file(folder / "out/c/foam/constant/polyMesh/points", "the mesh of the run before");
  testing::write_text_file(folder / "out/c/foam/system/controlDict", "the user's settings");
  const Config bad = parse_config_text(
      "name: c\noutput_directory: out\nstages: [surface, volume]\ninput: missing.nii.gz\n"
      "output: {volume_files: [v.vtu], openfoam_directory: foam}\n",
      "x.yaml", folder.path());
  const CaseResult failed = run_case(bad.cases[0], null_logger());
  EXPECT_FALSE(failed.success);
  EXPECT_FALSE(std::filesystem::exists(folder / "out/c/foam/constant/polyMesh"));
  EXPECT_TRUE(std::filesystem::exists(folder / "out/c/foam/system/controlDict"));
  ASSERT_TRUE(failed.report.contains("stale_outputs_removed")) << failed.report.dump(1);
  EXPECT_NE(failed.report["stale_outputs_removed"].dump().find("polyMesh"), std::string::npos) << failed.report.dump(1);
}

// An output that cannot be written (a file where the OpenFOAM folder goes, a folder where a mesh
// file goes) fails the case before any stage runs, not after the meshing.
TEST(Runner, UnwritableOutputsFailTheCaseBeforeItsStages) {
  testing::TemporaryDirectory folder;
  std::filesystem::create_directories(folder / "out/c/volume.vtu");
  testing::write_text_file(folder / "out/c/foam", "a file");
  const std::string common = "name: c\noutput_directory: out\nphantom: {shape: sphere, size: 10, spacing: [1, 1, 1]}\n";
  CaseResult result = run_case(parse_config_text(common + "output: {openfoam_directory: foam}\n", "x.yaml", folder.path()).cases[0],
                               null_logger());
  EXPECT_FALSE(result.success);
  EXPECT_NE(result.error.find("not an OpenFOAM case folder"), std::string::npos) << result.error;
  EXPECT_EQ(result.report["failed_stage"], "write");
  EXPECT_EQ(result.report["stages"].size(), 0u);  // no stage ran
  result = run_case(parse_config_text(common, "x.yaml", folder.path()).cases[0], null_logger());
  EXPECT_FALSE(result.success);
  EXPECT_NE(result.error.find("volume.vtu: is a folder"), std::string::npos) << result.error;
  EXPECT_EQ(result.report["stages"].size(), 0u);
}

TEST(Runner, SurfaceStageOnAMeshInputFailsClearly) {
  testing::TemporaryDirectory folder;
  // An .off (or .ply) may be a point cloud, so only the run can tell (a .stl is refused when the
  // config is read: Config.ASurfaceStageForASurfaceMeshInputIsRefused).
  write_surface(testing::make_icosphere(2, 5.0), folder / "ball.off");
  const Config config = parse_config_text("input: ball.off\nstages: [surface, smooth]\n", "x.yaml", folder.path());
  const CaseResult result = run_case(config.cases[0], null_logger());
  EXPECT_FALSE(result.success);
  EXPECT_NE(result.error.find("needs an image"), std::string::npos) << result.error;
}

// Voxels that are not numbers count as outside; the read stage reports how many (and the run
// logs a warning), where they used to pass unseen.
TEST(Runner, NonFiniteVoxelsAreCountedInTheReport) {
  testing::TemporaryDirectory folder;
  testing::write_cube_image_with_three_nans(folder.path(), "f");
  const Config config = parse_config_text("input: f.mhd\nsurface: {threshold: 0.5}\nstages: [surface]\n", "x.yaml", folder.path());
  const CaseResult result = run_case(config.cases[0], null_logger());
  ASSERT_TRUE(result.success) << result.error;
  EXPECT_EQ(result.report["stages"][0]["image"]["non_finite_voxels"].get<std::size_t>(), 3u);
}

TEST(Runner, MeshInputSkipsExtractionByDefault) {
  testing::TemporaryDirectory folder;
  write_surface(testing::make_icosphere(3, 5.0), folder / "ball.stl");
  const Config config = parse_config_text("input: ball.stl\nsmooth: {iterations: 5}\n", "x.yaml", folder.path());
  const CaseResult result = run_case(config.cases[0], null_logger());
  ASSERT_TRUE(result.success) << result.error;
  EXPECT_TRUE(std::filesystem::exists(folder / "anatomesh_output/case/volume.vtu"));
  EXPECT_FALSE(result.report["inputs"][0]["sha256"].get<std::string>().empty());
}

}  // namespace
}  // namespace anatomesh::pipeline

namespace anatomesh::pipeline {
namespace {

// A real MRI template whose direction matrix is not the identity (LPS: diag(-1, -1, 1)):
// the extracted surface must be closed, manifold, outward and on the voxels' boundary in
// physical coordinates, and the whole chain must keep its promises.
TEST(RealImages, BrainTemplateWithFlippedDirection) {
  const auto input = testing::shared_data("volumes/vtkdata_avg152T1_RL_nifti.nii.gz");
  if (input.empty()) GTEST_SKIP() << "../shared/data is absent";
  testing::TemporaryDirectory folder;
  const Config config = parse_config_text("name: brain\ninput: " + input.string() +
                                              "\nstages: [surface, smooth, simplify]\n"
                                              "surface: {threshold: 100, largest_component: true}\n"
                                              "simplify: {hausdorff_relative: 0.002}\n",
                                          "brain.yaml", folder.path());
  const CaseResult result = run_case(config.cases[0], null_logger());
  ASSERT_TRUE(result.success) << result.error;
  const auto& surface = result.report["stages"][1];
  EXPECT_TRUE(surface["checks"]["closed"].get<bool>());
  EXPECT_TRUE(surface["checks"]["manifold"].get<bool>());
  EXPECT_TRUE(surface["checks"]["outward"].get<bool>());
  EXPECT_EQ(surface["checks"]["self_intersecting_pairs"], 0);
  EXPECT_EQ(surface["label_boundary_distance"]["vertices_over_bound"], 0);
  EXPECT_GT(surface["checks"]["triangles"].get<int>(), 10000);
  // The template spans x in [-90, 90] mm (LPS: x = -(i*2) + 90), so the head is centred near x = 0.
  const SurfaceMesh written = read_surface(folder / "anatomesh_output/brain/surface.vtp");
  const auto box = written.bounding_box();
  EXPECT_LT(std::abs(0.5 * (box[0].x + box[1].x)), 10.0);
  EXPECT_GT(box[1].x - box[0].x, 100.0);
  const auto& simplify = result.report["stages"][3];
  EXPECT_LE(simplify["hausdorff"]["max_mm"].get<double>(), 1.02 * simplify["hausdorff"]["bound_mm"].get<double>());
}

}  // namespace
}  // namespace anatomesh::pipeline

namespace anatomesh::pipeline {
namespace {

TEST(RealImages, ReportHashesTheDetachedDataFilesOfAHeader) {
  const auto input = testing::shared_data("slices/vtkdata_headsq/quarter.nhdr");
  if (input.empty()) GTEST_SKIP() << "../shared/data is absent";
  testing::TemporaryDirectory folder;
  const Config config = parse_config_text("name: head\ninput: " + input.string() +
                                              "\nstages: [surface]\nsurface: {threshold: 1150, largest_component: true}\n",
                                          "head.yaml", folder.path());
  const CaseResult result = run_case(config.cases[0], null_logger());
  ASSERT_TRUE(result.success) << result.error;
  ASSERT_EQ(result.report["inputs"].size(), 94u);  // the header and its 93 slices
  EXPECT_NE(result.report["inputs"][93]["path"].get<std::string>().find("quarter.93"), std::string::npos);
  EXPECT_EQ(result.report["inputs"][1]["sha256"].get<std::string>().size(), 64u);
  EXPECT_TRUE(result.report["stages"][1]["checks"]["closed"].get<bool>());
}

}  // namespace
}  // namespace anatomesh::pipeline
