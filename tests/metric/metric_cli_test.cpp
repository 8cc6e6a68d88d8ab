// The `anatomesh metric` subcommand and the pipeline's metric stage, run as a user would.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "anatomesh/mesh_io/solution_io.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "test_support.h"

namespace anatomesh {
namespace {

using testing::CommandResult;

CommandResult run_cli(const std::string& arguments, const std::filesystem::path& directory) {
  return testing::run_in_directory(ANATOMESH_CLI, arguments, directory);
}

TEST(MetricCli, WritesSizesAndTensorsThatReadBack) {
  testing::TemporaryDirectory folder;
  const SurfaceMesh torus = testing::make_torus(96, 32, 3.0, 1.0);
  write_surface(torus, folder / "torus.stl");
  CommandResult result = run_cli("metric torus.stl -o sizes.sol --hausdorff 0.005 --h-min 0.05 --h-max 0.5 --report metric.json", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("sizes"), std::string::npos) << result.output;
  const VertexSolution sizes = read_medit_solution(folder / "sizes.sol");
  EXPECT_EQ(sizes.kind, VertexSolution::Kind::kScalar);
  ASSERT_EQ(sizes.size(), torus.vertex_count());
  // Around the tube (radius 1) the chord size for 0.005 mm is 2·sqrt(0.005·1.995) ≈ 0.1998 mm,
  // the smaller size everywhere on this torus: every size is that, within 5%.
  for (double size : sizes.scalars) EXPECT_NEAR(size, 0.1998, 0.05 * 0.1998);
  const auto report = nlohmann::json::parse(testing::read_text_file(folder / "metric.json"));
  EXPECT_NEAR(report["metric"]["hausdorff_mm"].get<double>(), 0.005, 1e-12);

  result = run_cli("metric torus.stl -o tensors.sol --hausdorff-relative 0.001 --anisotropic --mesh-output torus.mesh", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const VertexSolution tensors = read_medit_solution(folder / "tensors.sol");
  EXPECT_EQ(tensors.kind, VertexSolution::Kind::kTensor);
  EXPECT_EQ(tensors.size(), torus.vertex_count());
  EXPECT_EQ(read_surface(folder / "torus.mesh").vertex_count(), tensors.size());
}

TEST(MetricCli, BadInputsFailCleanly) {
  testing::TemporaryDirectory folder;
  write_surface(testing::make_icosphere(2, 1.0), folder / "sphere.stl");
  CommandResult result = run_cli("metric sphere.stl -o out.sol --hausdorff 0.01 --h-min 1 --h-max 0.1", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("exceeds metric.h_max"), std::string::npos) << result.output;
  result = run_cli("metric sphere.stl -o out.sol --hausdorff 0", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("metric.hausdorff"), std::string::npos) << result.output;
  result = run_cli("metric sphere.stl -o out.sol --hausdorff 0.01 --hausdorff-relative 0.01", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("not both"), std::string::npos) << result.output;
  write_medit_solution({.kind = VertexSolution::Kind::kScalar, .scalars = {1.0, 2.0, 3.0}}, folder / "three.sol");
  result = run_cli("metric sphere.stl -o out.sol --hausdorff 0.01 --size-file three.sol", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("three.sol"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("has 3 values but the surface has 162 vertices"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(folder / "out.sol"));
}

TEST(MetricStage, PipelineWritesTheMetricAndItsSurface) {
  testing::TemporaryDirectory folder;
  write_surface(testing::make_torus(64, 24, 3.0, 1.0), folder / "torus.stl");
  // A user size file: 0.08 mm everywhere, smaller than the geometric sizes.
  std::vector<double> user(64 * 24, 0.08);
  write_medit_solution({.kind = VertexSolution::Kind::kScalar, .scalars = user}, folder / "user.sol");
  testing::write_text_file(folder / "case.yaml",
                           "name: torus\ninput: torus.stl\nstages: [metric]\noutput_directory: out\n"
                           "metric:\n  hausdorff_relative: 0.001\n  anisotropic: true\n  gradation: 1.5\n  size_file: user.sol\n");
  const CommandResult result = run_cli("run case.yaml", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto out = folder.path() / "out" / "torus";
  const VertexSolution metric = read_medit_solution(out / "metric.sol");
  EXPECT_EQ(metric.kind, VertexSolution::Kind::kTensor);
  EXPECT_EQ(metric.size(), read_surface(out / "metric.mesh").vertex_count());
  for (const SymmetricMatrix3& m : metric.tensors) {
    // No direction is longer than the user's 0.08 mm: vᵀMv >= 1/0.08² for unit v.
    for (const Vector3& v : {Vector3{1, 0, 0}, Vector3{0, 1, 0}, Vector3{0, 0, 1}}) EXPECT_GE(m.quadratic_form(v), (1 - 1e-6) / (0.08 * 0.08));
  }
  const auto report = nlohmann::json::parse(testing::read_text_file(out / "report.json"));
  bool found = false;
  for (const auto& stage : report["stages"]) {
    if (stage["stage"] != "metric") continue;
    found = true;
    EXPECT_LE(stage["metric"]["size_max_mm"].get<double>(), 0.08 * (1 + 1e-6));
    EXPECT_GT(stage["metric"]["size_min_mm"].get<double>(), 0.0);
    EXPECT_GE(stage["metric"]["anisotropy_mean"].get<double>(), 1.0);
    EXPECT_TRUE(stage["metric"].contains("curvature_seconds"));
  }
  EXPECT_TRUE(found) << report.dump(2);
}

}  // namespace
}  // namespace anatomesh
