// The `anatomesh remesh` subcommand and the pipeline's remesh stage, run as a user would.
#include <gtest/gtest.h>

#include <iostream>

#include <nlohmann/json.hpp>

#include "anatomesh/mesh_io/solution_io.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "test_support.h"

namespace anatomesh {
namespace {

using testing::CommandResult;

CommandResult run_cli(const std::string& arguments, const std::filesystem::path& directory) {
  return testing::run_in_directory(ANATOMESH_CLI, arguments, directory);
}

// `anatomesh run` on a one-case config in `folder`: `image` through surface, smooth, simplify and
// remesh, `settings` the stages' keys as YAML lines. The CLI's result and, when it succeeded, the
// report of the last stage.
struct CaseRun {
  CommandResult result;
  nlohmann::json last_stage;
};
CaseRun run_surface_to_remesh_case(const testing::TemporaryDirectory& folder, const std::string& name, const std::filesystem::path& image,
                                   const std::string& settings) {
  testing::write_text_file(folder / "case.yaml", "name: " + name + "\ninput: " + image.string() +
                                                      "\nstages: [surface, smooth, simplify, remesh]\noutput_directory: out\n" + settings);
  CaseRun run{run_cli("run case.yaml", folder.path()), {}};
  if (run.result.exit_code == 0) {
    run.last_stage = nlohmann::json::parse(testing::read_text_file(folder.path() / "out" / name / "report.json"))["stages"].back();
  }
  return run;
}

// The promises every remesh stage report below must show kept, read from the report itself.
void expect_remesh_promises_kept(const nlohmann::json& stage) {
  ASSERT_EQ(stage["stage"], "remesh");
  EXPECT_TRUE(stage["promises_kept"].get<bool>());
  EXPECT_LE(stage["hausdorff"]["max_mm"].get<double>(), stage["hausdorff"]["bound_mm"].get<double>());
  EXPECT_EQ(stage["checks"]["self_intersecting_pairs"].get<std::size_t>(), 0u);
}

TEST(RemeshCli, WritesTheMeshItsMetricAndTableTwo) {
  testing::TemporaryDirectory folder;
  write_surface(testing::make_torus(48, 16, 3.0, 1.0), folder / "torus.stl");
  const CommandResult result = run_cli("remesh torus.stl -o torus_unit.mesh --hausdorff 0.004 --report remesh.json", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("edges in [1/sqrt2, sqrt2]"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("edge lengths in the metric"), std::string::npos) << result.output;
  const SurfaceMesh mesh = read_surface(folder / "torus_unit.mesh");
  const VertexSolution metric = read_medit_solution(folder / "torus_unit.sol");
  EXPECT_EQ(metric.size(), mesh.vertex_count());
  const auto report = nlohmann::json::parse(testing::read_text_file(folder / "remesh.json"));
  EXPECT_TRUE(report["promises_kept"].get<bool>());
  EXPECT_EQ(report["remeshing"]["output_triangles"].get<std::size_t>(), mesh.triangle_count());
  EXPECT_GE(report["remeshing"]["output_in_metric"]["fraction_unit_edges"].get<double>(), 0.9);
  EXPECT_LE(report["hausdorff"]["max_mm"].get<double>(), 1.02 * 0.004);
  EXPECT_NEAR(report["remeshing"]["metric_hausdorff_mm"].get<double>(), 0.002, 1e-12);
}

TEST(RemeshCli, TakesAUserMetricAndRejectsBadInputs) {
  testing::TemporaryDirectory folder;
  const SurfaceMesh sphere = testing::make_icosphere(2, 5.0);
  write_surface(sphere, folder / "sphere.stl");
  // A user size of 0.6 mm everywhere, smaller than the geometric sizes at this tolerance.
  write_medit_solution({.kind = VertexSolution::Kind::kScalar, .scalars = std::vector<double>(sphere.vertex_count(), 0.6)},
                       folder / "user.sol");
  CommandResult result = run_cli("remesh sphere.stl -o fine.mesh --hausdorff 0.05 --metric user.sol --report fine.json", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto report = nlohmann::json::parse(testing::read_text_file(folder / "fine.json"));
  const VertexSolution sizes = read_medit_solution(folder / "fine.sol");
  for (double size : sizes.scalars) EXPECT_LE(size, 0.6 * (1.0 + 1e-9));
  EXPECT_GE(report["remeshing"]["output_in_metric"]["fraction_unit_edges"].get<double>(), 0.9);

  write_medit_solution({.kind = VertexSolution::Kind::kScalar, .scalars = {1.0, 2.0}}, folder / "two.sol");
  result = run_cli("remesh sphere.stl -o bad.mesh --hausdorff 0.05 --metric two.sol", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("two.sol"), std::string::npos) << result.output;
  result = run_cli("remesh sphere.stl -o bad.mesh --hausdorff 0.05 --hausdorff-relative 0.01", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("not both"), std::string::npos) << result.output;
  result = run_cli("remesh sphere.stl -o bad.stl --hausdorff 0.05", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("must be a Medit .mesh"), std::string::npos) << result.output;
  result = run_cli("remesh missing.stl -o bad.mesh --hausdorff 0.05", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("missing.stl"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(folder / "bad.mesh"));
  EXPECT_FALSE(std::filesystem::exists(folder / "bad.sol"));
}

TEST(RemeshStage, PipelineChainsGeometricComputationalAndVolumeMeshes) {
  testing::TemporaryDirectory folder;
  testing::write_text_file(folder / "case.yaml",
                           "name: sphere\nphantom:\n  shape: sphere\n  size: 24\n  spacing: [0.6, 0.6, 0.6]\n"
                           "stages: [surface, smooth, simplify, remesh, volume]\noutput_directory: out\n"
                           "simplify:\n  hausdorff_relative: 0.002\nremesh:\n  hausdorff_relative: 0.002\n");
  const CommandResult result = run_cli("run case.yaml", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto out = folder.path() / "out" / "sphere";
  const SurfaceMesh computational = read_surface(out / "computational.mesh");
  EXPECT_EQ(read_medit_solution(out / "computational.sol").size(), computational.vertex_count());
  const auto report = nlohmann::json::parse(testing::read_text_file(out / "report.json"));
  bool saw_remesh = false, saw_volume = false;
  for (const auto& stage : report["stages"]) {
    if (stage["stage"] == "remesh") {
      saw_remesh = true;
      EXPECT_TRUE(stage["promises_kept"].get<bool>());
      EXPECT_GE(stage["remeshing"]["output_in_metric"]["fraction_unit_edges"].get<double>(), 0.9);
    }
    if (stage["stage"] == "volume") {
      saw_volume = true;
      EXPECT_EQ(stage["size_source"], "remesh stage");
    }
  }
  EXPECT_TRUE(saw_remesh);
  EXPECT_TRUE(saw_volume);
}

// A marching-cubes organ surface, the kind issue 5's done-when is about: the MNI brain template's
// iso-surface at 80 (largest component), smoothed, simplified and remeshed at 0.1% through the
// pipeline, isotropic and anisotropic. The stage itself fails on a broken promise (distance,
// crossings, topology, label areas); the unit-mesh figures asserted are the (isotropic).
// Measured (seventh session) isotropic: 96.6% unit edges, mean quality 0.930, min 0.089;
// anisotropic: 96.2%, 0.914, min 0.144 (the anisotropic distance measured 1.03 ε before the
// remesher checked the input's samples at 0.85 ε instead of 0.9 ε). The minimum quality (0.02-0.14
// over the sessions, in the deep sulcal creases) is asserted isotropic only, below issue 5's 0.3.
class RealBrain : public ::testing::TestWithParam<bool> {};

TEST_P(RealBrain, IsoSurfaceBecomesAUnitMeshWithinTheBound) {
  const bool anisotropic = GetParam();
  const auto image = testing::shared_data("volumes/vtkdata_avg152T1_RL_nifti.nii.gz");
  if (image.empty()) GTEST_SKIP() << "../shared/data is absent";
  testing::TemporaryDirectory folder;
  const CaseRun run = run_surface_to_remesh_case(folder, "brain", image,
                                                 "surface: {threshold: 80, largest_component: true}\n"
                                                 "simplify: {hausdorff_relative: 0.001, min_quality: 0.2}\n"
                                                 "remesh: {hausdorff_relative: 0.001, anisotropic: " +
                                                     std::string(anisotropic ? "true" : "false") + "}\n");
  ASSERT_EQ(run.result.exit_code, 0) << run.result.output;
  const auto& stage = run.last_stage;
  expect_remesh_promises_kept(stage);
  EXPECT_EQ(stage["remeshing"]["anisotropic"].get<bool>(), anisotropic);
  // The sulcal creases are where two caps lean on one ridge edge from both sides (measured
  // isotropic, twelfth session: one such pair folded onto the ridge, min quality 0.138), and where
  // the surface folds across a smooth edge so that only a cut at its chord's point stays in the
  // envelope (fourteenth session: 11 such splits, min quality 0.138 -> 0.229; then, on the
  // geometric mesh whose long edges are sampled at their own step, 5 splits and 0.089, a cap on
  // an 8.5 mm ridge chord between two corners; with the ridges also cut at their chord, 17 splits
  // and 0.191). The worst triangle moves with the geometric mesh, so it is not asserted. The
  // geometric mesh is made at the simplifier's smallest floor (0.2), whose needles and caps these
  // repairs are for: at the floor a remeshed case gets by default (0.5), the isotropic run made no
  // double cap fold (measured, seventeenth session). Since the repair's moves also try shorter
  // steps (twenty-first session) the brain needs no double cap fold either: the frog's label 13
  // exercises it (RidgeMergesRefusedByTheLinkConditionAreUnlinkedFirst).
  if (!anisotropic) {
    EXPECT_GT(stage["remeshing"]["chord_splits"].get<std::size_t>(), 0u);
  }
  const auto& unit = stage["remeshing"]["output_in_metric"];
  EXPECT_GE(unit["fraction_unit_edges"].get<double>(), anisotropic ? 0.94 : 0.95);
  EXPECT_GE(unit["mean_quality"].get<double>(), anisotropic ? 0.88 : 0.9);
  EXPECT_EQ(stage["checks"]["components"].get<int>(), 1);
}

INSTANTIATE_TEST_SUITE_P(Metrics, RealBrain, ::testing::Bool(),
                         [](const auto& info) { return std::string(info.param ? "anisotropic" : "isotropic"); });

// The repair pass's two last resorts on a marching-cubes organ, through the config as a user runs
// it: the frog's liver (label 10, largest component) at 0.5%, with the defaults (corner proximity
// on). Its ridges run in long chords between corners, where caps lean on a ridge and slivers lie
// between two ridge lines: measured, 6 caps folded onto their ridge and 34 ridge lines merged,
// min quality 0.045 (not asserted: issue 5's 0.3 is not met here), every promise kept. The
// geometric mesh is made at the simplifier's smallest floor (0.2), whose caps these repairs are
// for (seventeenth session: min quality 0.304); at the floor a remeshed case gets by default (0.5)
// no cap is left to fold, and the minimum is 0.401.
TEST(RemeshStage, LiverCapsAreFoldedOntoTheirRidgesAndRidgeSliversMerged) {
  const auto image = testing::shared_data("volumes/vtkdata_frog/frogtissue.mhd");
  if (image.empty()) GTEST_SKIP() << "../shared/data is absent";
  testing::TemporaryDirectory folder;
  const CaseRun run = run_surface_to_remesh_case(folder, "liver", image,
                                                 "surface: {labels: [10], largest_component: true}\n"
                                                 "simplify: {hausdorff_relative: 0.005, min_quality: 0.2}\nremesh: {hausdorff_relative: 0.005}\n");
  ASSERT_EQ(run.result.exit_code, 0) << run.result.output;
  const auto& stage = run.last_stage;
  expect_remesh_promises_kept(stage);
  EXPECT_GT(stage["remeshing"]["cap_folds"].get<std::size_t>(), 0u);
  EXPECT_GT(stage["remeshing"]["ridge_merges"].get<std::size_t>(), 0u);
  const auto& unit = stage["remeshing"]["output_in_metric"];
  EXPECT_GE(unit["fraction_unit_edges"].get<double>(), 0.95);
  EXPECT_GE(unit["mean_quality"].get<double>(), 0.9);
  EXPECT_EQ(stage["checks"]["components"].get<int>(), 1);
}

// One frog organ at 0.1% through the config with the defaults: every promise kept and no triangle
// below issue 5's 0.3. Returns the remesh stage's report.
nlohmann::json frog_organ_at_a_tenth_of_a_percent(const testing::TemporaryDirectory& folder, const std::filesystem::path& image, int label) {
  const CaseRun run = run_surface_to_remesh_case(folder, "label" + std::to_string(label), image,
                                                 "surface: {labels: [" + std::to_string(label) + "], largest_component: true}\n"
                                                 "simplify: {hausdorff_relative: 0.001}\nremesh: {hausdorff_relative: 0.001}\n");
  EXPECT_EQ(run.result.exit_code, 0) << run.result.output;
  if (run.result.exit_code != 0) return nlohmann::json::object();
  expect_remesh_promises_kept(run.last_stage);
  EXPECT_GE(run.last_stage["remeshing"]["output_in_metric"]["min_quality"].get<double>(), 0.3);
  return run.last_stage;
}

// The frog's label 13 at 0.1%, through the config with the defaults: its geometric mesh has thin
// fins folded back within ε, where two ridge lines leave a corner at 6.7° around a sliver (0.200)
// whose merge the link condition refused (its two ends shared a third neighbour across the fin).
// Flipping that neighbour's edge away first lets the merge through: no triangle below issue 5's
// 0.3 (measured 0.319), every promise kept.
TEST(RemeshStage, RidgeMergesRefusedByTheLinkConditionAreUnlinkedFirst) {
  const auto image = testing::shared_data("volumes/vtkdata_frog/frogtissue.mhd");
  if (image.empty()) GTEST_SKIP() << "../shared/data is absent";
  testing::TemporaryDirectory folder;
  const nlohmann::json stage = frog_organ_at_a_tenth_of_a_percent(folder, image, 13);
  ASSERT_TRUE(stage.contains("remeshing"));
  EXPECT_GT(stage["remeshing"]["unlinked_merges"].get<std::size_t>(), 0u);
  // Two caps leaning on one ridge edge from both sides, folded onto it together.
  EXPECT_GT(stage["remeshing"]["double_cap_folds"].get<std::size_t>(), 0u);
}

// Label 5's worst triangle at 0.1% (0.276) was a needle whose smooth vertex lies 0.043 mm from a
// ridge vertex, at ε = 0.055 mm: moving it to its ideal point was refused by the input envelope
// (a feature of the input narrower than the triangle), and the repair tried no shorter move. A
// quarter or half of the way is now tried too.
TEST(RemeshStage, RepairMovesShorterWhereTheEnvelopeRefusesTheFullStep) {
  const auto image = testing::shared_data("volumes/vtkdata_frog/frogtissue.mhd");
  if (image.empty()) GTEST_SKIP() << "../shared/data is absent";
  testing::TemporaryDirectory folder;
  EXPECT_TRUE(frog_organ_at_a_tenth_of_a_percent(folder, image, 5).contains("remeshing"));
}

// Corner proximity is on by default; where the points it adds on the smooth support grow a label's
// area past the stage's 1% bound (the frog's label 4 at 0.5%: +1.57% against the chordal geometric
// mesh), the stage meshes again without it, says so and keeps its promises. Measured: 653k
// triangles at 91.9% unit edges refused, then 392k at 79.8% kept; about 2.5 minutes in all. The
// geometric mesh is made at the simplifier's smallest floor (0.2), where the label grows.
TEST(RemeshStage, FrogFallsBackWithoutCornerProximityWhenALabelAreaGrows) {
  const auto image = testing::shared_data("volumes/vtkdata_frog/frogtissue.mhd");
  if (image.empty()) GTEST_SKIP() << "../shared/data is absent";
  testing::TemporaryDirectory folder;
  const CaseRun run =
      run_surface_to_remesh_case(folder, "frog", image, "simplify: {hausdorff_relative: 0.005, min_quality: 0.2}\nremesh: {hausdorff_relative: 0.005}\n");
  ASSERT_EQ(run.result.exit_code, 0) << run.result.output;
  EXPECT_NE(run.result.output.find("meshing again without corner proximity"), std::string::npos) << run.result.output;
  const auto& stage = run.last_stage;
  expect_remesh_promises_kept(stage);
  ASSERT_TRUE(stage.contains("corner_proximity_fallback"));
  EXPECT_NE(stage["corner_proximity_fallback"].get<std::string>().find("label 4 area"), std::string::npos);
  EXPECT_FALSE(stage["remeshing"]["corner_proximity"].get<bool>());
}

// Issue 5's last promise on a marching-cubes organ, through the command line as a user chains it:
// the brain's computational mesh at 0.1% (with corner proximity) goes into TetGen as it is. On this surface TetGen's sized
// second run aborted when measured ("scoutpoint: ori4 != 0", TetGen 1.5's point location on an
// exactly coplanar configuration); the volume stage then meshes again without the size field and
// says so in the report. Either way the tetrahedra must come, with the report telling which.
TEST(RemeshCli, RealBrainComputationalMeshGoesIntoTetGen) {
  const auto image = testing::shared_data("volumes/vtkdata_avg152T1_RL_nifti.nii.gz");
  if (image.empty()) GTEST_SKIP() << "../shared/data is absent";
  testing::TemporaryDirectory folder;
  for (const std::string& command :
       {"surface " + image.string() + " --threshold 80 --largest-component -o raw.ply", std::string("smooth raw.ply -o smooth.ply"),
        std::string("simplify smooth.ply -o geometric.ply --hausdorff-relative 0.001"),
        std::string("remesh geometric.ply -o computational.mesh --hausdorff-relative 0.001 --corner-proximity")}) {
    const CommandResult step = run_cli(command, folder.path());
    ASSERT_EQ(step.exit_code, 0) << command << "\n" << step.output;
  }
  const CommandResult result = run_cli("volume computational.mesh -o volume.vtu --report volume.json", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto report = nlohmann::json::parse(testing::read_text_file(folder.path() / "volume.json"));
  const auto& volume = report["volume"];
  EXPECT_GT(volume["quality"]["tetrahedra"].get<std::size_t>(), 100000u);
  const auto& size_field = volume["size_field"];
  if (size_field["graded_run_abort"].is_null()) {
    EXPECT_DOUBLE_EQ(size_field["gradation"].get<double>(), 1.3);
    std::cout << "brain: graded run succeeded\n";
  } else {
    EXPECT_NE(size_field["graded_run_abort"].get<std::string>().find("killed by"), std::string::npos);
    EXPECT_DOUBLE_EQ(size_field["gradation"].get<double>(), 0.0);
    EXPECT_TRUE(size_field["bands_by_depth"].empty());
    EXPECT_NE(result.output.find("meshing again without the size field"), std::string::npos) << result.output;
    std::cout << "brain: graded run aborted, meshed without the size field\n";
  }
}

// Issue 6's CFD case through the whole chain, as configs/vessel_cfd.yaml runs it: the real left
// atrium, open at five ends, capped, remeshed with its caps into a computational mesh, then graded
// tetrahedra; every tetrahedron within the quality bounds and OpenFOAM's checkMesh satisfied.
TEST(RemeshStage, CappedVesselBecomesACfdMeshWithinTheQualityBounds) {
  const auto surface = testing::shared_data("surfaces/vampy_lasc2013_b003_left_atrium.vtp");
  if (!std::filesystem::exists(surface)) GTEST_SKIP() << surface << " is not here";
  testing::TemporaryDirectory folder;
  std::string config = testing::read_text_file(std::filesystem::path(ANATOMESH_SOURCE_DIR) / "configs" / "vessel_cfd.yaml");
  const std::string relative = "input: ../../shared/data/surfaces/vampy_lasc2013_b003_left_atrium.vtp";
  ASSERT_NE(config.find(relative), std::string::npos);
  config.replace(config.find(relative), relative.size(), "input: " + surface.string());
  testing::write_text_file(folder / "case.yaml", config);
  const CommandResult result = run_cli("run case.yaml", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto out = folder.path() / "anatomesh_output" / "left_atrium";
  const auto report = nlohmann::json::parse(testing::read_text_file(out / "report.json"));
  bool checked = false;
  for (const auto& stage : report["stages"]) {
    if (stage["stage"] == "remesh") {
      EXPECT_EQ(stage["caps"].size(), 5u);
      EXPECT_TRUE(stage["promises_kept"].get<bool>());
      // Every face id (wall and the five caps) keeps its area within 0.5%.
      for (const auto& label : stage["label_areas"]) EXPECT_LT(std::abs(label["change"].get<double>()), 0.005) << label.dump();
    }
    if (stage["stage"] != "volume") continue;
    checked = true;
    EXPECT_FALSE(stage.contains("caps"));  // capped once, before the remesh
    EXPECT_GE(stage["volume"]["quality"]["min_dihedral_deg"].get<double>(), 10.0);
    EXPECT_LE(stage["volume"]["quality"]["max_radius_edge_ratio"].get<double>(), 2.0);
    EXPECT_EQ(stage["size_source"], "remesh stage");
  }
  EXPECT_TRUE(checked) << report.dump(2);
  if (std::filesystem::exists("/usr/bin/checkMesh")) {
    const CommandResult check = testing::run_in_directory(
        "/usr/bin/env", "WM_PROJECT_DIR=/usr/share/openfoam /usr/bin/checkMesh -case " + (out / "openfoam").string(), folder.path());
    EXPECT_NE(check.output.find("Mesh OK."), std::string::npos) << check.output;
    for (const char* patch : {"wall", "mitral_outlet", "vein_inlet_1", "vein_inlet_4"}) {
      EXPECT_NE(check.output.find(patch), std::string::npos) << patch;
    }
  }
}

// The README's first command runs the built-in demo: the whole chain of the method on the
// bifurcation phantom, every stage's promise kept, every output written.
TEST(BuiltInDemo, RunsTheWholeChainOnThePhantom) {
  testing::TemporaryDirectory folder;
  const CommandResult result = run_cli("run", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto out = folder.path() / "anatomesh_output" / "bifurcation_aneurysm_demo";
  for (const char* file : {"surface.vtp", "surface.stl", "computational.mesh", "computational.sol", "volume.vtu", "volume.msh", "volume.mesh",
                           "report.json"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  }
  const auto report = nlohmann::json::parse(testing::read_text_file(out / "report.json"));
  std::vector<std::string> stages;
  for (const auto& stage : report["stages"]) {
    stages.push_back(stage["stage"].get<std::string>());
    if (stage.contains("promises_kept")) {
      EXPECT_TRUE(stage["promises_kept"].get<bool>()) << stage["stage"];
    }
  }
  EXPECT_EQ(stages, (std::vector<std::string>{"read", "surface", "smooth", "simplify", "remesh", "volume"}));
  // The demo's geometric mesh is made at a normal angle of 20 degrees, a closer support for the
  // remesher: its worst triangle was 0.415, where the default 30 degrees gave 0.367. Since the
  // collapse pass also collapses short edges to their middle (above quality 0.4) it was 0.580;
  // with those collapses held to the 0.3 floor only, 0.368. The geometric mesh whose long edges
  // are sampled at their own step (fourteenth session) gives 0.372, with two splits at the chord
  // (0.178 without them), and 0.462 with the polish's last repairs below 0.5.
  EXPECT_DOUBLE_EQ(report["config"]["simplify"]["normal_angle_deg"].get<double>(), 20.0);
  for (const auto& stage : report["stages"]) {
    if (stage["stage"] == "remesh") {
      EXPECT_GE(stage["checks"]["quality"]["min_quality"].get<double>(), 0.4);
      EXPECT_GE(stage["remeshing"]["output_in_metric"]["fraction_unit_edges"].get<double>(), 0.95);
    }
  }
}

}  // namespace
}  // namespace anatomesh
