// Tests of config parsing: defaults, batches, and errors that name the file, line and key.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sstream>

#include "anatomesh/core/error.h"
#include "anatomesh/pipeline/config.h"
#include "anatomesh/pipeline/runner.h"
#include "test_support.h"

namespace anatomesh::pipeline {
namespace {

Config parse(const std::string& text) { return parse_config_text(text, "case.yaml", "/data"); }

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const Error& error) {
    return error.what();
  }
  return "no error";
}

TEST(Config, DefaultsFillEveryKey) {
  const Config config = parse("input: scan.nii.gz\n");
  ASSERT_EQ(config.cases.size(), 1u);
  const CaseConfig& one = config.cases[0];
  EXPECT_EQ(one.get_string("input"), "scan.nii.gz");
  EXPECT_EQ(one.get_integer("smooth.iterations"), 50);
  EXPECT_DOUBLE_EQ(one.get_real("smooth.lambda"), 0.33);
  EXPECT_DOUBLE_EQ(one.get_real("smooth.mu"), -0.34);
  EXPECT_FALSE(one.is_set("smooth.iterations"));
  EXPECT_TRUE(one.is_set("input"));
  EXPECT_EQ(resolve_path(one, "scan.nii.gz"), std::filesystem::path("/data/scan.nii.gz"));
  EXPECT_EQ(one.to_json()["smooth"]["iterations"], 50);
}

// The geometric mesh of a case that also remeshes gets the higher shape floor, unless the config
// gives one; a case that only simplifies keeps the smallest geometric mesh's floor.
TEST(Config, RemeshedGeometricMeshGetsTheHigherShapeFloor) {
  const CaseConfig remeshed = parse("input: s.stl\nstages: [simplify, remesh]\n").cases[0];
  EXPECT_DOUBLE_EQ(remeshed.get_real("simplify.min_quality"), 0.5);
  EXPECT_FALSE(remeshed.is_set("simplify.min_quality"));
  const CaseConfig given = parse("input: s.stl\nstages: [simplify, remesh]\nsimplify: {min_quality: 0.2}\n").cases[0];
  EXPECT_DOUBLE_EQ(given.get_real("simplify.min_quality"), 0.2);
  const CaseConfig geometric_only = parse("input: s.stl\nstages: [simplify]\n").cases[0];
  EXPECT_DOUBLE_EQ(geometric_only.get_real("simplify.min_quality"), 0.2);
  EXPECT_DOUBLE_EQ(simplify_options(remeshed).min_quality, 0.5);
  // The key's help (docs/config.md, --help) states the floor the config gets; the two are written
  // in different files.
  std::ostringstream floor;
  floor << remeshed.get_real("simplify.min_quality");
  EXPECT_NE(find_key("simplify", "min_quality")->help.find("also remesh: " + floor.str() + ","), std::string_view::npos)
      << find_key("simplify", "min_quality")->help;
}

// Outputs stay in the case folder: "../../x.vtp" or an absolute path let a case write anywhere,
// and two cases of a batch overwrite each other's files.
TEST(Config, OutputFilesArePlainNamesInTheCaseFolder) {
  for (const char* bad : {"output: {surface_files: [../../escape.vtp]}", "output: {surface_files: [/tmp/abs.vtp]}",
                          "output: {volume_files: [sub/volume.vtu]}", "output: {openfoam_directory: ../foam}"}) {
    testing::expect_error([&] { parse(std::string("input: s.stl\n") + bad + "\n"); }, {"case.yaml", "must be a plain"});
  }
  EXPECT_NO_THROW(parse("input: s.stl\noutput: {surface_files: [a.vtp, b.stl], openfoam_directory: foam}\n"));
}

// An output no writer knows, and a volume gradation inside the key's range but below 1, passed
// `validate` and failed the case only after every stage had run (with TetGen's time spent).
TEST(Config, OutputFormatsAndGradationAreCheckedWhenRead) {
  EXPECT_NE(error_of("input: a.nii\noutput:\n  volume_files: [volume.stl]\n").find("case.yaml:3: output.volume_files: 'volume.stl'"),
            std::string::npos);
  EXPECT_NE(error_of("input: a.nii\noutput:\n  surface_files: [s.xyz]\n").find(".vtp"), std::string::npos);
  EXPECT_NE(error_of("input: a.nii\nvolume:\n  volume_gradation: 0.5\n").find("case.yaml:3: volume.volume_gradation (0.5)"),
            std::string::npos);
  EXPECT_NO_THROW(parse("input: a.nii\nvolume: {volume_gradation: 0}\noutput: {surface_files: [S.STL, s.Mesh], volume_files: [v.MSH]}\n"));
}

// yaml-cpp kept one of two equal keys without a word: `input` given twice meshed the second file.
TEST(Config, ARepeatedKeyIsAnErrorWithItsLine) {
  testing::expect_error([] { parse("input: a.stl\ninput: b.stl\n"); }, {"case.yaml:2", "'input' appears twice"});
  testing::expect_error([] { parse("input: a.stl\nsmooth:\n  iterations: 5\n  iterations: 6\n"); }, {"case.yaml:4", "'iterations'"});
  // In a case, the case is invalid (the batch runs the others).
  EXPECT_NE(parse("cases:\n  - {name: a, input: a.stl, name: b}\n").cases[0].invalid.find("'name' appears twice"), std::string::npos);
}

TEST(Config, SectionsAndListsParse) {
  const Config config = parse(
      "input: a.nii\n"
      "surface:\n  labels: [1, 3]\n  largest_component: true\n"
      "smooth: {iterations: 12, weighting: inverse_distance}\n"
      "volume:\n  max_volume: 2.5\n"
      "output:\n  volume_files: [v.vtu]\n");
  const CaseConfig& one = config.cases[0];
  EXPECT_EQ(one.get_integer_list("surface.labels"), (std::vector<std::int64_t>{1, 3}));
  EXPECT_TRUE(one.get_bool("surface.largest_component"));
  EXPECT_EQ(one.get_integer("smooth.iterations"), 12);
  EXPECT_EQ(one.get_string("smooth.weighting"), "inverse_distance");
  EXPECT_DOUBLE_EQ(one.get_real("volume.max_volume"), 2.5);
  EXPECT_EQ(one.get_string_list("output.volume_files"), (std::vector<std::string>{"v.vtu"}));
}

TEST(Config, UnknownKeyNamesFileLineAndSuggests) {
  const std::string message = error_of("input: a.nii\nsmooth:\n  iteratons: 3\n");
  EXPECT_NE(message.find("case.yaml:3"), std::string::npos) << message;
  EXPECT_NE(message.find("smooth.iteratons"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean 'iterations'"), std::string::npos) << message;
}

TEST(Config, WrongTypeAndRange) {
  std::string message = error_of("input: a.nii\nsmooth:\n  iterations: many\n");
  EXPECT_NE(message.find("case.yaml:3"), std::string::npos) << message;
  EXPECT_NE(message.find("expected an integer"), std::string::npos) << message;
  message = error_of("input: a.nii\nsmooth:\n  lambda: 1.5\n");
  EXPECT_NE(message.find("out of range"), std::string::npos) << message;
  message = error_of("input: a.nii\nsmooth:\n  weighting: cotangent\n");
  EXPECT_NE(message.find("uniform, inverse_distance"), std::string::npos) << message;
  message = error_of("input: a.nii\nvolume: 3\n");
  EXPECT_NE(message.find("must be a map"), std::string::npos) << message;
  message = error_of("input: [a, b]\n");
  EXPECT_NE(message.find("expected one path"), std::string::npos) << message;
}

TEST(Config, CrossKeyRules) {
  EXPECT_NE(error_of("smooth: {iterations: 3}\n").find("exactly one of 'input'"), std::string::npos);
  EXPECT_NE(error_of("input: a.nii\nphantom: {shape: sphere}\n").find("exactly one of"), std::string::npos);
  EXPECT_NE(error_of("input: a.nii\nsurface: {labels: [1], threshold: 3}\n").find("not both"), std::string::npos);
  EXPECT_NE(error_of("input: a.nii\nsmooth: {lambda: 0.5, mu: -0.4}\n").find("shrinks"), std::string::npos);
  EXPECT_NE(error_of("input: a.nii\nstages: [volume, surface]\n").find("order"), std::string::npos);
  EXPECT_NE(error_of("input: a.nii\nstages: [mesh]\n").find("not one of"), std::string::npos);
  EXPECT_NE(error_of("input: a.nii\nsmooth: {iterations: 3\n").find("invalid YAML"), std::string::npos);
  EXPECT_NE(error_of("").find("empty"), std::string::npos);
}

// A rule between keys names the line of the key it blames, as a single key's error does.
TEST(Config, CrossKeyRulesNameTheLine) {
  EXPECT_NE(error_of("input: a.nii\nstages: [volume, surface]\n").find("case.yaml:2: stages must be in the order"), std::string::npos);
  EXPECT_NE(error_of("input: a.nii\nremesh:\n  h_max: 1\n  h_min: 2\n").find("case.yaml:4: remesh.h_min"), std::string::npos);
  EXPECT_NE(error_of("input: a.nii\nsurface:\n  labels: [1]\n  threshold: 3\n").find("case.yaml:4:"), std::string::npos);
  EXPECT_NE(error_of("input: a.nii\nsmooth:\n  lambda: 0.5\n  mu: -0.4\n").find("case.yaml:4:"), std::string::npos);
  EXPECT_NE(error_of("input: a.nii\nsimplify:\n  hausdorff: 1\n  hausdorff_relative: 0.01\n").find("case.yaml:4:"), std::string::npos);
  // In a batch, the line inside the case that gives the key (the case is invalid, the others run).
  const Config batch = parse("cases:\n  - input: a.nii\n  - input: b.nii\n    stages: [volume, surface]\n");
  ASSERT_EQ(batch.cases.size(), 2u);
  EXPECT_NE(batch.cases[1].invalid.find("case.yaml:4: stages must be in the order"), std::string::npos) << batch.cases[1].invalid;
}

TEST(Config, BatchAppliesTopLevelDefaultsAndChecksNames) {
  const Config config = parse(
      "smooth: {iterations: 7}\n"
      "cases:\n"
      "  - {name: a, input: a.nii}\n"
      "  - name: b\n    input: b.nii\n    smooth: {iterations: 9}\n"
      "  - input: c.nii\n");
  ASSERT_EQ(config.cases.size(), 3u);
  EXPECT_EQ(config.cases[0].get_integer("smooth.iterations"), 7);
  EXPECT_EQ(config.cases[1].get_integer("smooth.iterations"), 9);
  EXPECT_EQ(config.cases[2].get_string("name"), "case_3");
  const std::string duplicate = error_of("cases:\n  - {name: a, input: a.nii}\n  - {name: a, input: b.nii}\n");
  EXPECT_NE(duplicate.find("used twice"), std::string::npos) << duplicate;
  // A case with invalid keys of its own is kept, marked invalid, for the batch to report while
  // the others run; top-level keys are every case's, so an error there fails the config.
  const Config with_invalid = parse("cases:\n  - {name: a, input: a.nii}\n  - {name: b, smooth: {mu: 3}}\n");
  ASSERT_EQ(with_invalid.cases.size(), 2u);
  EXPECT_EQ(with_invalid.cases[0].invalid, "");
  EXPECT_EQ(with_invalid.cases[1].get_string("name"), "b");
  EXPECT_NE(with_invalid.cases[1].invalid.find("case.yaml:3"), std::string::npos) << with_invalid.cases[1].invalid;
  EXPECT_NE(with_invalid.cases[1].invalid.find("smooth.mu"), std::string::npos) << with_invalid.cases[1].invalid;
  EXPECT_NE(error_of("smooth: {mu: 3}\ncases:\n  - {name: a, input: a.nii}\n").find("smooth.mu"), std::string::npos);
  // A key given twice in one case fails that case alone (it failed the whole batch).
  const Config repeated = parse("cases:\n  - {name: a, input: a.nii}\n  - name: b\n    input: b.nii\n    input: c.nii\n");
  ASSERT_EQ(repeated.cases.size(), 2u);
  EXPECT_EQ(repeated.cases[0].invalid, "");
  EXPECT_NE(repeated.cases[1].invalid.find("case.yaml:5: key 'input' appears twice"), std::string::npos) << repeated.cases[1].invalid;
  EXPECT_NE(error_of("input: a.nii\ninput: b.nii\n").find("appears twice"), std::string::npos);
}

// A probe found names that made folders no shell lists plainly (a newline, a lone space), and a
// 300-character name that failed only when its folder was made, after the meshing.
TEST(Config, CaseNamesThatMakeNoPlainFolderAreRefusedWithTheirLine) {
  for (const std::string& name : {std::string("\"a\\nb\""), std::string("\" \""), std::string("\" lead\""), std::string(300, 'x')}) {
    const std::string error = error_of("input: scan.nii.gz\nname: " + name + "\n");
    EXPECT_NE(error.find("case.yaml:2"), std::string::npos) << name << ": " << error;
    EXPECT_NE(error.find("plain folder name"), std::string::npos) << error;
  }
  EXPECT_EQ(error_of("input: scan.nii.gz\nname: \"left atrium: case #1\"\n"), "no error");
  const std::string output = error_of("input: scan.nii.gz\noutput:\n  surface_files: [a/b.stl]\n");
  EXPECT_NE(output.find("case.yaml:3"), std::string::npos) << output;
}

// YAML reads a quoted scalar as a string: '5' where a number is asked, or 'false' where a bool is,
// was read through the quotes, though the docs call a wrong type an error.
TEST(Config, QuotedNumbersAndBoolsAreStrings) {
  for (const std::string& text : {std::string("smooth: {iterations: '5'}"), std::string("volume: {preflight: 'false'}"),
                                  std::string("phantom: {spacing: [1, \"1\", 1]}")}) {
    const std::string error = error_of("input: scan.nii.gz\n" + text + "\n");
    EXPECT_NE(error.find("case.yaml:2"), std::string::npos) << text << ": " << error;
    EXPECT_NE(error.find("quoted string"), std::string::npos) << text << ": " << error;
  }
  EXPECT_EQ(error_of("input: scan.nii.gz\nsmooth: {iterations: 5, weighting: 'inverse_distance'}\noutput: {surface_files: ['a.stl']}\n"),
            "no error");
}

// `validate` prints the effective configuration to be used again: a name with ': ' or '#' lost
// its text, the default surface.inside (refused without a threshold) failed it, and six digits cut
// a tolerance.
TEST(Config, EffectiveConfigurationReadsBackTheSame) {
  const Config config = parse("name: 'a: b #1'\ninput: scan.nii.gz\nsimplify: {hausdorff_relative: 0.0012345678}\n");
  const std::string yaml = config.cases[0].to_yaml();
  const Config again = parse(yaml);
  ASSERT_EQ(again.cases.size(), 1u);
  EXPECT_EQ(again.cases[0].get_string("name"), "a: b #1");
  EXPECT_EQ(again.cases[0].get_real("simplify.hausdorff_relative"), 0.0012345678);
  EXPECT_EQ(again.cases[0].to_yaml(), yaml);
}

// The docs' range of min_dihedral_deg was [0, 30], TetGen's options [0, 18]: 25 passed `validate`
// and failed the run after its surface stages.
TEST(Config, MinDihedralAboveWhatTetGenFinishesIsRefused) {
  const std::string error = error_of("input: scan.nii.gz\nvolume: {min_dihedral_deg: 25}\n");
  EXPECT_NE(error.find("case.yaml:2"), std::string::npos) << error;
  EXPECT_NE(error.find("min_dihedral_deg"), std::string::npos) << error;
}

// `validate` passed a surface stage for a surface-mesh input, which the run refused after reading
// the file; a .ply may be a point cloud (reconstructed by that stage), so it is left to the run.
TEST(Config, ASurfaceStageForASurfaceMeshInputIsRefused) {
  const std::string error = error_of("input: femur.stl\nstages: [surface, smooth]\n");
  EXPECT_NE(error.find("case.yaml:2"), std::string::npos) << error;
  EXPECT_NE(error.find("is a surface mesh"), std::string::npos) << error;
  EXPECT_EQ(error_of("input: femur.stl\nstages: [smooth]\n"), "no error");
  EXPECT_EQ(error_of("input: scan.ply\nstages: [surface, smooth]\n"), "no error");
  EXPECT_EQ(error_of("input: femur.stl\n"), "no error");
}

TEST(Config, MissingFile) {
  EXPECT_THROW(load_config("/nonexistent/config.yaml"), Error);
}

TEST(Config, DocsPageMatchesTheTable) {
  const std::string page = testing::read_text_file(std::filesystem::path(ANATOMESH_SOURCE_DIR) / "docs" / "config.md");
  EXPECT_EQ(page, configuration_markdown()) << "regenerate with: anatomesh config-docs > docs/config.md";
}

TEST(Config, EveryExampleConfigValidates) {
  const auto folder = std::filesystem::path(ANATOMESH_SOURCE_DIR) / "configs";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(load_config(entry.path())) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 2);
}

// configs/demo_bifurcation_aneurysm.yaml says it is the built-in demo: every key the same but
// where the outputs go (it once ran three stages where the demo runs five).
TEST(Config, DemoConfigFileIsTheBuiltInDemo) {
  const Config file = load_config(std::filesystem::path(ANATOMESH_SOURCE_DIR) / "configs" / "demo_bifurcation_aneurysm.yaml");
  const Config built_in = demo_config("anatomesh_output");
  ASSERT_EQ(file.cases.size(), 1u);
  nlohmann::json from_file = file.cases[0].to_json(), from_demo = built_in.cases[0].to_json();
  from_file.erase("output_directory");
  from_demo.erase("output_directory");
  EXPECT_EQ(from_file, from_demo) << nlohmann::json::diff(from_file, from_demo).dump(1);
}

TEST(Sha256, KnownDigests) {
  EXPECT_EQ(sha256_bytes("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_bytes(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_bytes(std::string(1000, 'a')), "41edece42d63e8d9bf515a9ba6932e1c20cbc9f5a5d134645adb5db1b9737ea3");
}

}  // namespace
}  // namespace anatomesh::pipeline
