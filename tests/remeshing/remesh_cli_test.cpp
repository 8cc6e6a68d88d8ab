// The `anatomesh remesh` subcommand and the pipeline's remesh stage, run as a user would.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace anatomesh
