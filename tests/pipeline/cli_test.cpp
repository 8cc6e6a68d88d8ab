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
