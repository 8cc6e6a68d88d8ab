// Runs of the anatomesh executable: the user interface, exit codes and clean failures.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <sys/wait.h>

#include "test_support.h"

namespace {

using anatomesh::testing::TemporaryDirectory;
using anatomesh::testing::write_text_file;

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

CommandResult run_cli(const std::string& arguments, const std::filesystem::path& directory) {
  const std::string command = "cd '" + directory.string() + "' && '" + ANATOMESH_CLI + "' " + arguments + " 2>&1";
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) result.output += buffer.data();
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

TEST(Cli, HelpListsTheSubcommands) {
  TemporaryDirectory folder;
  const CommandResult result = run_cli("--help", folder.path());
  EXPECT_EQ(result.exit_code, 0);
  for (const char* command : {"run", "validate", "phantom", "surface", "smooth", "simplify", "volume", "info"}) {
    EXPECT_NE(result.output.find(command), std::string::npos) << command;
  }
  const CommandResult smooth_help = run_cli("smooth --help", folder.path());
  EXPECT_NE(smooth_help.output.find("--iterations"), std::string::npos) << smooth_help.output;
  EXPECT_NE(smooth_help.output.find("--lambda"), std::string::npos);
  EXPECT_NE(smooth_help.output.find("--mu"), std::string::npos);
  const CommandResult surface_help = run_cli("surface --help", folder.path());
  EXPECT_NE(surface_help.output.find("--label"), std::string::npos);
  EXPECT_NE(surface_help.output.find("--largest-component"), std::string::npos);
}

TEST(Cli, OneShotChainPhantomSurfaceSmoothVolumeInfo) {
  TemporaryDirectory folder;
  CommandResult result = run_cli("phantom sphere -o sphere.nii.gz --size 20 --spacing 1 1 1", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  result = run_cli("surface sphere.nii.gz -o sphere.stl --label 1 --largest-component --report surface.json", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("closed"), std::string::npos) << result.output;
  result = run_cli("smooth sphere.stl -o smooth.ply --iterations 5 --lambda 0.33 --mu -0.34", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  result = run_cli("volume smooth.ply -o sphere.vtu --quality 1.6 --max-volume 5", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("tetrahedra"), std::string::npos) << result.output;
  result = run_cli("info sphere.vtu", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("\"volume\""), std::string::npos) << result.output;
  result = run_cli("info sphere.nii.gz", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("\"image\""), std::string::npos) << result.output;
}

TEST(Cli, BadInputsFailCleanlyWithoutOutputs) {
  TemporaryDirectory folder;
  write_text_file(folder / "broken.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n");
  CommandResult result = run_cli("smooth broken.stl -o out.stl", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("broken.stl"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(folder / "out.stl"));

  result = run_cli("surface missing.nii.gz -o out.vtp", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("missing.nii.gz"), std::string::npos) << result.output;

  result = run_cli("smooth broken.stl -o out.stl --lambda 2", folder.path());
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.output.find("out of range"), std::string::npos) << result.output;

  result = run_cli("frobnicate", folder.path());
  EXPECT_EQ(result.exit_code, 2);
}

TEST(Cli, ValidateAndRunConfigs) {
  TemporaryDirectory folder;
  write_text_file(folder / "bad.yaml", "phantom:\n  shape: sphere\n  sise: 20\n");
  CommandResult result = run_cli("validate bad.yaml", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("bad.yaml:3"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("phantom.sise"), std::string::npos) << result.output;

  write_text_file(folder / "good.yaml",
                  "stages: [surface, smooth]\nphantom: {size: 16, spacing: [1, 1, 1]}\n"
                  "cases:\n  - {name: ball, phantom: {shape: sphere}}\n  - {name: broken, phantom: {shape: torus}, input: nope.nii}\n");
  result = run_cli("validate good.yaml", folder.path());
  EXPECT_EQ(result.exit_code, 1) << result.output;  // the second case names both input and phantom
  write_text_file(folder / "good.yaml",
                  "stages: [surface, smooth]\nphantom: {size: 16, spacing: [1, 1, 1]}\n"
                  "cases:\n  - {name: ball, phantom: {shape: sphere}}\n  - {name: missing, input: nope.nii, phantom: {}}\n");
  result = run_cli("validate good.yaml", folder.path());
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("iterations: 50"), std::string::npos) << result.output;
  result = run_cli("run good.yaml", folder.path());
  EXPECT_EQ(result.exit_code, 1) << result.output;  // one case fails, the batch reports it
  EXPECT_NE(result.output.find("1 of 2 case(s) succeeded"), std::string::npos) << result.output;
  EXPECT_TRUE(std::filesystem::exists(folder / "anatomesh_output/ball/surface.vtp"));
}

}  // namespace

namespace {

TEST(Cli, SimplifyWritesTableOneAndKeepsItsBound) {
  TemporaryDirectory folder;
  CommandResult result = run_cli("phantom torus -o torus.nii.gz --size 24 --spacing 0.6 0.6 0.6", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  result = run_cli("surface torus.nii.gz -o torus.ply", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  result = run_cli("smooth torus.ply -o smooth.ply --iterations 30 --preserve-ridges --ridge-angle-deg 60 --report smooth.json",
                   folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  result = run_cli("simplify smooth.ply -o geometric.obj --hausdorff 0.05 --normal-angle-deg 30 --ridge-angle-deg 45 --report s.json",
                   folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("| np | ne | epsilon (mm) | npg | neg |"), std::string::npos) << result.output;
  const std::string report = anatomesh::testing::read_text_file(folder / "s.json");
  EXPECT_NE(report.find("\"promises_kept\": true"), std::string::npos) << report;
  // Both tolerance keys at once is an error, not a silent choice.
  result = run_cli("simplify smooth.ply -o other.obj --hausdorff 0.05 --hausdorff-relative 0.01", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("not both"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(folder / "other.obj"));
}

TEST(Cli, VolumeRefusesASelfIntersectingSurfaceWithoutOutputs) {
  TemporaryDirectory folder;
  // Two overlapping tetrahedra written as one OFF surface.
  write_text_file(folder / "crossing.off",
                  "OFF\n8 8 0\n0 0 0\n2 0 0\n0 2 0\n0 0 2\n0.5 0.5 0.5\n2.5 0.5 0.5\n0.5 2.5 0.5\n0.5 0.5 2.5\n"
                  "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n3 4 6 5\n3 4 5 7\n3 4 7 6\n3 5 6 7\n");
  const CommandResult result = run_cli("volume crossing.off -o crossing.vtu", folder.path());
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_NE(result.output.find("intersect"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(folder / "crossing.vtu"));
}

}  // namespace
