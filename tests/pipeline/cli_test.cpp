// Runs of the anatomesh executable: the user interface, exit codes and clean failures.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <set>
#include <string>
#include <vector>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "anatomesh/mesh_io/surface_io.h"
#include "test_support.h"

namespace {

using anatomesh::testing::TemporaryDirectory;
using anatomesh::testing::read_text_file;
using anatomesh::testing::write_text_file;

using anatomesh::testing::CommandResult;

CommandResult run_cli(const std::string& arguments, const std::filesystem::path& directory) {
  return anatomesh::testing::run_in_directory(ANATOMESH_CLI, arguments, directory);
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

// docs/config.md says every key of a section is a flag of its subcommand: the page's flag column
// is checked against each subcommand's --help (remesh.metric_file's --metric-file did not exist).
TEST(Cli, EveryFlagOfTheConfigTableIsASubcommandFlag) {
  TemporaryDirectory folder;
  const CommandResult docs = run_cli("config-docs", folder.path());
  ASSERT_EQ(docs.exit_code, 0) << docs.output;
  const std::map<std::string, std::string> subcommand_of = {
      {"phantom", "phantom"}, {"surface", "surface"}, {"slices", "surface"}, {"contours", "surface"},
      {"smooth", "smooth"},   {"simplify", "simplify"}, {"metric", "metric"}, {"remesh", "remesh"},
      {"volume", "volume"},   {"reconstruct", "reconstruct"}};
  std::map<std::string, std::string> help_of;
  std::size_t checked = 0;
  std::istringstream lines(docs.output);
  for (std::string line; std::getline(lines, line);) {
    // | `section.key` | type | unit | default | range | `--flag` or NAME (positional) | meaning |
    if (line.rfind("| `", 0) != 0) continue;
    const std::string key = line.substr(3, line.find('`', 3) - 3);
    const std::size_t dot = key.find('.');
    if (dot == std::string::npos) continue;
    const auto subcommand = subcommand_of.find(key.substr(0, dot));
    if (subcommand == subcommand_of.end()) continue;
    std::vector<std::string> cells;
    for (std::size_t start = 1, bar; (bar = line.find(" | ", start)) != std::string::npos; start = bar + 3) cells.push_back(line.substr(start, bar - start));
    ASSERT_GE(cells.size(), 6u) << line;
    std::string flag = cells[5];
    if (flag.find("(positional)") != std::string::npos) flag = flag.substr(0, flag.find(' '));
    else flag = flag.substr(1, flag.size() - 2);  // `--flag`
    if (!help_of.count(subcommand->second)) help_of[subcommand->second] = run_cli(subcommand->second + " --help", folder.path()).output;
    EXPECT_NE(help_of[subcommand->second].find(flag), std::string::npos) << key << ": " << flag << " is not in `" << subcommand->second << " --help`";
    ++checked;
  }
  EXPECT_GT(checked, 60u);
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

// Voxels that are not numbers count as outside: `surface` warns and reports how many, and `info`
// counts them apart from the range of the others (a NaN first voxel made the range NaN).
TEST(Cli, NonFiniteVoxelsAreReportedBySurfaceAndInfo) {
  TemporaryDirectory folder;
  anatomesh::testing::write_cube_image_with_three_nans(folder.path(), "f");
  CommandResult result = run_cli("surface f.mhd -o f.stl --threshold 0.5 --report surface.json", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("3 voxels are not numbers"), std::string::npos) << result.output;
  const nlohmann::json report = nlohmann::json::parse(read_text_file(folder / "surface.json"));
  EXPECT_EQ(report["image"]["non_finite_voxels"].get<std::size_t>(), 3u);
  result = run_cli("info f.mhd", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json info = nlohmann::json::parse(result.output);
  EXPECT_EQ(info["non_finite_voxels"].get<std::size_t>(), 3u);
  EXPECT_EQ(info["value_range"][0].get<float>(), 0.0f);
  EXPECT_EQ(info["value_range"][1].get<float>(), 1.0f);
}

// A Medit file holds a surface or a volume: `info` names a file with tetrahedra a volume (the
// surface reader would take its boundary triangles alone and call it a surface).
TEST(Cli, InfoTellsAMeditVolumeFromAMeditSurface) {
  TemporaryDirectory folder;
  ASSERT_EQ(run_cli("phantom sphere -o sphere.nii.gz --size 16 --spacing 1 1 1", folder.path()).exit_code, 0);
  ASSERT_EQ(run_cli("surface sphere.nii.gz -o sphere.mesh --label 1", folder.path()).exit_code, 0);
  ASSERT_EQ(run_cli("volume sphere.mesh -o ball.mesh", folder.path()).exit_code, 0);
  CommandResult result = run_cli("info ball.mesh", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(nlohmann::json::parse(result.output)["kind"], "volume") << result.output;
  result = run_cli("info sphere.mesh", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(nlohmann::json::parse(result.output)["kind"], "surface") << result.output;
}

// `info` reported consistently_oriented, duplicate triangles and non-manifold edges, but a file
// with any of them was refused by the reader before the checks ran (a probe found every one stay
// true). It now checks the file's triangle list and names the fault.
TEST(Cli, InfoChecksASurfaceNoMeshCanHold) {
  TemporaryDirectory folder;
  // A closed tetrahedron, then with one triangle turned round, then with one triangle twice.
  const std::string points = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  write_text_file(folder.path() / "good.off", points + "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  write_text_file(folder.path() / "flipped.off", points + "3 0 1 2\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  std::string doubled = points + "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n3 1 2 3\n";
  doubled.replace(doubled.find("4 4 0"), 5, "4 5 0");
  write_text_file(folder.path() / "doubled.off", doubled);
  CommandResult result = run_cli("info good.off", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  nlohmann::json info = nlohmann::json::parse(result.output);
  EXPECT_TRUE(info["checks"]["consistently_oriented"].get<bool>());
  EXPECT_TRUE(info["checks"]["outward"].get<bool>());
  EXPECT_FALSE(info.contains("topology_error"));
  result = run_cli("info flipped.off", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  info = nlohmann::json::parse(result.output);
  EXPECT_FALSE(info["checks"]["consistently_oriented"].get<bool>()) << result.output;
  EXPECT_NE(info["topology_error"].get<std::string>().find("inconsistent orientation"), std::string::npos) << result.output;
  result = run_cli("info doubled.off", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  info = nlohmann::json::parse(result.output);
  EXPECT_EQ(info["checks"]["duplicate_triangles"].get<int>(), 1) << result.output;
  EXPECT_GT(info["checks"]["non_manifold_edges"].get<int>(), 0) << result.output;
  EXPECT_FALSE(info["checks"]["manifold"].get<bool>()) << result.output;
}

// The unit octahedron, for the small OFF files of the tests below: its corners and its outward
// triangles.
constexpr double kOctahedronCorners[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
constexpr int kOctahedronFaces[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};

std::string point_text(double x, double y, double z) { return std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z) + "\n"; }
std::string triangle_text(int a, int b, int c) { return "3 " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n"; }

// The octahedron as OFF text; `inside_out` turns every triangle round, `unused_vertex` lists a
// seventh vertex that no triangle uses.
std::string octahedron_off(bool inside_out = false, bool unused_vertex = false) {
  std::string text = "OFF\n" + std::to_string(unused_vertex ? 7 : 6) + " 8 0\n";
  for (const auto& corner : kOctahedronCorners) text += point_text(corner[0], corner[1], corner[2]);
  if (unused_vertex) text += point_text(5, 5, 5);
  for (const auto& face : kOctahedronFaces) text += inside_out ? triangle_text(face[0], face[2], face[1]) : triangle_text(face[0], face[1], face[2]);
  return text;
}

// A Medit .sol of `count` vertices of `type` (1: a size; 3: a symmetric tensor), each with `values`.
std::string medit_solution(int count, int type, const std::string& values) {
  std::string text = "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n" + std::to_string(count) + "\n1 " + std::to_string(type) + "\n";
  for (int v = 0; v < count; ++v) text += values + "\n";
  return text + "End\n";
}

// A probe gave the surface stages a triangle soup (no vertex shared: every size went to h_min,
// with no word) and two closed surfaces sharing one vertex (kept, non-manifold in the output, no
// word): both are meshed as they are, and the user is told.
TEST(Cli, SurfaceStagesWarnOfASoupAndOfANonManifoldVertex) {
  TemporaryDirectory folder;
  // The octahedron, each of its 8 triangles with its own three vertices.
  std::string soup = "OFF\n24 8 0\n", shared = "OFF\n11 16 0\n";
  for (const auto& face : kOctahedronFaces) {
    for (const int corner : face) soup += point_text(kOctahedronCorners[corner][0], kOctahedronCorners[corner][1], kOctahedronCorners[corner][2]);
  }
  for (int f = 0; f < 8; ++f) soup += triangle_text(3 * f, 3 * f + 1, 3 * f + 2);
  write_text_file(folder.path() / "soup.off", soup);
  // Two octahedra touching at one vertex: the first's (1, 0, 0) is the second's (-1, 0, 0).
  for (int copy = 0; copy < 2; ++copy) {
    for (int corner = 0; corner < 6; ++corner) {
      if (copy == 1 && corner == 1) continue;
      shared += point_text(kOctahedronCorners[corner][0] + 2.0 * copy, kOctahedronCorners[corner][1], kOctahedronCorners[corner][2]);
    }
  }
  const auto index = [](int copy, int corner) { return copy == 0 ? corner : (corner == 1 ? 0 : 6 + (corner == 0 ? 0 : corner - 1)); };
  for (int copy = 0; copy < 2; ++copy) {
    for (const auto& face : kOctahedronFaces) shared += triangle_text(index(copy, face[0]), index(copy, face[1]), index(copy, face[2]));
  }
  write_text_file(folder.path() / "touching.off", shared);
  CommandResult result = run_cli("metric soup.off -o soup.sol", folder.path());
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("24 of the input's 24 edges are boundary edges, in 8 components"), std::string::npos) << result.output;
  result = run_cli("metric touching.off -o touching.sol", folder.path());
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("1 non-manifold vertex"), std::string::npos) << result.output;
  EXPECT_EQ(result.output.find("triangle soup"), std::string::npos) << result.output;
  // The octahedron turned inside out.
  write_text_file(folder.path() / "inward.off", octahedron_off(true));
  result = run_cli("metric inward.off -o inward.sol", folder.path());
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("face inward"), std::string::npos) << result.output;
}

// h_min gives way to the distance bound; a probe found edges of a tenth of h_min warned of only by
// the unit-edge share. The run names the conflict and the report counts the edges.
TEST(Cli, RemeshNamesTheEdgesTheToleranceKeepsShorterThanHMin) {
  TemporaryDirectory folder;
  ASSERT_EQ(run_cli("phantom sphere -o sphere.nii.gz --size 16 --spacing 1 1 1", folder.path()).exit_code, 0);
  ASSERT_EQ(run_cli("surface sphere.nii.gz -o sphere.vtp", folder.path()).exit_code, 0);
  CommandResult result = run_cli("remesh sphere.vtp -o tight.mesh --h-min 4 --hausdorff 0.01 --report tight.json", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("edges are shorter than h_min/sqrt(2)"), std::string::npos) << result.output;
  const nlohmann::json report = nlohmann::json::parse(read_text_file(folder.path() / "tight.json"));
  EXPECT_GT(report["edges_shorter_than_h_min"].get<int>(), 0) << report.dump(1).substr(0, 2000);
  // A tolerance that lets h_min act: no such warning.
  result = run_cli("remesh sphere.vtp -o loose.mesh --h-min 1 --hausdorff 0.5", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(result.output.find("shorter than h_min"), std::string::npos) << result.output;
}

// A user metric for the input file's own vertex list, unreferenced vertices and all, was refused
// with a count that named neither; and `remesh --metric X.sol -o X.mesh` wrote its OUT.sol over
// the given metric.
TEST(Cli, UserMetricsNameDroppedVerticesAndAreNotOverwritten) {
  TemporaryDirectory folder;
  // An octahedron, and a seventh vertex that no triangle uses.
  write_text_file(folder.path() / "octahedron.off", octahedron_off(false, true));
  write_text_file(folder.path() / "seven.sol", medit_solution(7, 1, "0.5"));
  CommandResult result = run_cli("metric octahedron.off -o out.sol --size-file seven.sol", folder.path());
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_NE(result.output.find("1 of those vertices are used by no triangle"), std::string::npos) << result.output;
  ASSERT_EQ(run_cli("metric octahedron.off -o given.sol", folder.path()).exit_code, 0);
  const std::string given = read_text_file(folder.path() / "given.sol");
  result = run_cli("remesh octahedron.off --metric given.sol -o given.mesh", folder.path());
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_NE(result.output.find("the --metric file itself"), std::string::npos) << result.output;
  EXPECT_EQ(read_text_file(folder.path() / "given.sol"), given);
  EXPECT_FALSE(std::filesystem::exists(folder.path() / "given.mesh"));
  // `info` reads a .sol (a probe found it refused): its values and the sizes they give.
  result = run_cli("info seven.sol", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json sol = nlohmann::json::parse(result.output);
  EXPECT_EQ(sol["kind"], "solution");
  EXPECT_EQ(sol["values"], 7);
  EXPECT_DOUBLE_EQ(sol["size_range_mm"][0].get<double>(), 0.5);
  // Tensors that are not positive definite, refused by metric and remesh, were taken by the volume
  // stage by their smallest eigenvalue's size.
  write_text_file(folder.path() / "six.off", octahedron_off());
  write_text_file(folder.path() / "indefinite.sol", medit_solution(6, 3, "1 0 -1 0 0 -1"));
  result = run_cli("volume six.off -o six.vtu --surface-metric indefinite.sol", folder.path());
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_NE(result.output.find("not positive definite"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(folder.path() / "six.vtu"));
}

// Names that a format would not read back (a line break ends a Gmsh name, a space an OpenFOAM
// word), a name given to two ids, and an OpenFOAM folder that cannot be one are refused before
// TetGen runs, with no output written; `validate` finds the names too.
TEST(Cli, VolumeNamesAndFoldersAreCheckedBeforeTheWork) {
  TemporaryDirectory folder;
  ASSERT_EQ(run_cli("phantom sphere -o sphere.nii.gz --size 12 --spacing 1 1 1", folder.path()).exit_code, 0);
  ASSERT_EQ(run_cli("surface sphere.nii.gz -o sphere.vtp --label 1", folder.path()).exit_code, 0);
  const std::vector<std::string> bad_flags = {"--face-name '1=a\nb'", "--face-name '1=my wall'", "--face-name 1=wall --face-name 2=wall",
                                              "--region-name '1=blood;'", "--face-name 1=" + std::string(200, 'x')};
  for (const std::string& flags : bad_flags) {
    const CommandResult result = run_cli("volume sphere.vtp -o out.msh " + flags, folder.path());
    EXPECT_EQ(result.exit_code, 1) << flags;
    EXPECT_NE(result.output.find("volume."), std::string::npos) << result.output;
    EXPECT_EQ(result.output.find("TetGen"), std::string::npos) << result.output;  // refused before meshing
    EXPECT_FALSE(std::filesystem::exists(folder / "out.msh")) << flags;
  }
  // A name for an id the mesh does not have is kept but warned of (a typo would leave the patch
  // unnamed without a word).
  CommandResult result = run_cli("volume sphere.vtp -o named.vtu --face-name 9=outlet", folder.path());
  EXPECT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("face id 9 ('outlet') is not in the mesh; its face ids are 1"), std::string::npos) << result.output;
  write_text_file(folder / "a_file", "x");
  result = run_cli("volume sphere.vtp -o out.vtu --openfoam a_file", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("not an OpenFOAM case folder"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(folder / "out.vtu"));
  write_text_file(folder / "names.yaml", "input: sphere.vtp\nstages: [volume]\nvolume:\n  face_names: [\"1=in let\"]\n");
  result = run_cli("validate names.yaml", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("names.yaml:4: volume.face_names"), std::string::npos) << result.output;
}

// STL and OFF keep no labels: writing a labelled surface to them warns, and OBJ keeps them.
TEST(Cli, WritingLabelsToAFormatWithoutThemWarns) {
  TemporaryDirectory folder;
  anatomesh::SurfaceMesh sphere = anatomesh::testing::make_icosphere(2, 5.0);
  for (std::uint32_t t = 0; t < sphere.triangle_slot_count(); ++t) {
    sphere.set_label(anatomesh::TriangleId(t), sphere.position(anatomesh::VertexId(sphere.triangle(anatomesh::TriangleId(t))[0])).z > 0 ? 2 : 1);
  }
  anatomesh::write_surface(sphere, folder / "labelled.vtp");
  CommandResult result = run_cli("smooth labelled.vtp -o out.stl --iterations 2", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("out.stl: this format keeps no triangle labels; the surface's 2 label(s)"), std::string::npos) << result.output;
  result = run_cli("smooth labelled.vtp -o out.obj --iterations 2", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(result.output.find("keeps no triangle labels"), std::string::npos) << result.output;
  const anatomesh::SurfaceMesh back = anatomesh::read_surface(folder / "out.obj");
  std::set<std::int32_t> labels;
  for (std::uint32_t t = 0; t < back.triangle_slot_count(); ++t) labels.insert(back.label(anatomesh::TriangleId(t)));
  EXPECT_EQ(labels, (std::set<std::int32_t>{1, 2}));
  // `info` lists the labels a surface carries with their areas: both in the OBJ, none in the STL.
  result = run_cli("info out.obj", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json areas = nlohmann::json::parse(result.output)["checks"]["area_per_label_mm2"];
  EXPECT_TRUE(areas.contains("1") && areas.contains("2")) << areas.dump();
  result = run_cli("info out.stl", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(nlohmann::json::parse(result.output)["checks"]["area_per_label_mm2"].size(), 1u);
}

// The surface of a label map is the boundary of its labels' union: the nested spheres' inner label
// has no triangle on it, and `surface` says so instead of dropping it without a word.
TEST(Cli, AnEnclosedLabelIsWarnedOf) {
  TemporaryDirectory folder;
  ASSERT_EQ(run_cli("phantom nested_spheres -o nested.nii.gz --size 24 --spacing 1 1 1", folder.path()).exit_code, 0);
  const CommandResult result = run_cli("surface nested.nii.gz -o nested.vtp", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("label(s) 2 have no triangle on the surface"), std::string::npos) << result.output;
}

// Two boxes of labels 3 and 7 that touch: the surface is their union's boundary, so the volume
// has one region, labelled 3 (the larger by area). A probe found label 7 gone from the
// tetrahedra with an info line only; `run` now warns and names it in the report.
TEST(Cli, TouchingLabelsWithoutARegionOfTheirOwnAreWarnedOf) {
  TemporaryDirectory folder;
  anatomesh::testing::write_float_meta_image(folder.path(), "boxes", {30, 22, 20}, [](std::size_t i, std::size_t j, std::size_t k) {
    if (i >= 4 && i < 14 && j >= 4 && j < 18 && k >= 4 && k < 16) return 3.0f;
    if (i >= 14 && i < 26 && j >= 6 && j < 16 && k >= 5 && k < 14) return 7.0f;
    return 0.0f;
  });
  write_text_file(folder / "boxes.yaml",
                  "name: boxes\ninput: boxes.mhd\nstages: [surface, volume]\noutput: {surface_files: [s.vtp], volume_files: [v.vtu]}\n");
  const CommandResult result = run_cli("run boxes.yaml", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("label(s) 7 have no region of their own"), std::string::npos) << result.output;
  const nlohmann::json report = nlohmann::json::parse(read_text_file(folder / "anatomesh_output/boxes/report.json"));
  nlohmann::json volume;
  for (const auto& stage : report["stages"]) {
    if (stage["stage"] == "volume") volume = stage;
  }
  ASSERT_TRUE(volume.is_object()) << report.dump(1);
  EXPECT_EQ(volume["labels_without_region"], nlohmann::json::array({7})) << volume.dump(1);
}

// Errors that named no file, and a missing config that exited as a command-line error.
TEST(Cli, StageErrorsNameTheInputAndAMissingConfigIsBadInput) {
  TemporaryDirectory folder;
  write_text_file(folder / "open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n");
  CommandResult result = run_cli("volume open.obj -o v.vtu", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("open.obj: surface cannot be tetrahedralized"), std::string::npos) << result.output;
  result = run_cli("run no_such.yaml", folder.path());
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_NE(result.output.find("no_such.yaml: config file not found"), std::string::npos) << result.output;
  // A grey image given as a label map: its values were rounded to labels that the extraction then
  // reported missing ("labels 2 3 not found").
  anatomesh::testing::write_float_meta_image(folder.path(), "grey", {8, 8, 8}, [](std::size_t i, std::size_t j, std::size_t k) {
    const std::size_t v = i + 8 * (j + 8 * k);
    return v >= 100 && v < 200 ? 1.5f : 0.0f;
  });
  result = run_cli("surface grey.mhd -o grey.stl", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("grey.mhd: not a label map: 100 voxels hold values that are not integers (1.5"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("surface.threshold"), std::string::npos) << result.output;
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

  // A label map with no label: the message names the image and says what is wrong (it asked for
  // labels or a threshold, naming no file).
  write_text_file(folder / "zeros.mhd", "ObjectType = Image\nNDims = 3\nDimSize = 8 8 8\nElementType = MET_UCHAR\nElementDataFile = zeros.raw\n");
  write_text_file(folder / "zeros.raw", std::string(512, '\0'));
  result = run_cli("surface zeros.mhd -o zeros.stl", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("zeros.mhd: no voxel holds a label"), std::string::npos) << result.output;
  result = run_cli("phantom sphere -o ball.nii.gz --size 12 --spacing 1 1 1", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  result = run_cli("surface ball.nii.gz -o ball.stl --label 5", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("ball.nii.gz: label 5 not found"), std::string::npos) << result.output;
}

// Two unit cubes overlapping by half: a surface stage refuses the crossing input up front (it
// used to work for seconds and then blame its output: "18 self-intersecting triangle pairs").
// The volume stage writes the report it is asked for when it refuses a surface.
TEST(Cli, CrossingInputsAreRefusedUpFront) {
  TemporaryDirectory folder;
  std::string obj;
  for (const double offset : {0.0, 0.5}) {
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) obj += "v " + std::to_string(i + offset) + " " + std::to_string(j + offset / 2) + " " + std::to_string(k) + "\n";
  }
  const int faces[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                            {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  for (const int cube : {0, 8}) {
    for (const auto& f : faces) obj += "f " + std::to_string(f[0] + cube + 1) + " " + std::to_string(f[1] + cube + 1) + " " + std::to_string(f[2] + cube + 1) + "\n";
  }
  write_text_file(folder / "overlap.obj", obj);
  for (const char* command : {"remesh overlap.obj -o out.mesh", "simplify overlap.obj -o out.obj --hausdorff-relative 0.01"}) {
    const CommandResult result = run_cli(command, folder.path());
    EXPECT_EQ(result.exit_code, 1) << command;
    EXPECT_NE(result.output.find("the input surface crosses itself"), std::string::npos) << command << ": " << result.output;
  }
  EXPECT_FALSE(std::filesystem::exists(folder / "out.mesh"));
  const CommandResult volume = run_cli("volume overlap.obj -o out.vtu --report volume.json", folder.path());
  EXPECT_EQ(volume.exit_code, 1) << volume.output;
  EXPECT_NE(volume.output.find("overlap.obj: "), std::string::npos) << volume.output;
  ASSERT_TRUE(std::filesystem::exists(folder / "volume.json"));
  EXPECT_NE(read_text_file(folder / "volume.json").find("\"error\""), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(folder / "out.vtu"));
}

// Every output is checked before the work: an unwritable report folder used to fail only after
// the smoothing, with the surface already written; a surface output named .xyz after it too.
TEST(Cli, OutputsAreCheckedBeforeTheWork) {
  TemporaryDirectory folder;
  ASSERT_EQ(run_cli("phantom sphere -o sphere.nii.gz --size 12 --spacing 1 1 1", folder.path()).exit_code, 0);
  ASSERT_EQ(run_cli("surface sphere.nii.gz -o sphere.stl --label 1", folder.path()).exit_code, 0);
  CommandResult result = run_cli("smooth sphere.stl -o out.stl --report missing_folder/report.json", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("missing_folder/report.json: the folder missing_folder does not exist"), std::string::npos) << result.output;
  EXPECT_EQ(result.output.find("volume change"), std::string::npos) << "the smoothing ran: " << result.output;
  EXPECT_FALSE(std::filesystem::exists(folder / "out.stl"));
  result = run_cli("smooth sphere.stl -o out.xyz", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("out.xyz: unknown surface file extension '.xyz'"), std::string::npos) << result.output;
  EXPECT_EQ(result.output.find("lambda|mu"), std::string::npos) << "the smoothing ran: " << result.output;
  std::filesystem::create_directory(folder / "a_folder");
  result = run_cli("simplify sphere.stl -o a_folder --hausdorff-relative 0.01", folder.path());
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.output.find("a_folder: is a folder, not a file name"), std::string::npos) << result.output;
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

  // A case whose own keys are invalid does not stop the batch: it is reported, the others run.
  write_text_file(folder / "one_bad.yaml",
                  "stages: [surface, smooth]\nphantom: {size: 16, spacing: [1, 1, 1]}\noutput_directory: out_one_bad\n"
                  "cases:\n  - {name: bad, phantom: {shape: sphere}, volume: {quality: 0.5}}\n  - {name: ball, phantom: {shape: sphere}}\n");
  result = run_cli("validate one_bad.yaml", folder.path());
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_NE(result.output.find("# case bad: INVALID: "), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("one_bad.yaml:5"), std::string::npos) << result.output;
  result = run_cli("run one_bad.yaml", folder.path());
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_NE(result.output.find("1 of 2 case(s) succeeded"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("volume.quality"), std::string::npos) << result.output;
  EXPECT_TRUE(std::filesystem::exists(folder / "out_one_bad/ball/surface.vtp"));
  // The invalid case's folder holds its report, saying why, and no mesh.
  const nlohmann::json bad = nlohmann::json::parse(read_text_file(folder / "out_one_bad/bad/report.json"));
  EXPECT_FALSE(bad["success"].get<bool>());
  EXPECT_NE(bad["error"].get<std::string>().find("volume.quality"), std::string::npos) << bad.dump(1);
  EXPECT_FALSE(std::filesystem::exists(folder / "out_one_bad/bad/surface.vtp"));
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
  const CommandResult result = run_cli("volume crossing.off -o crossing.vtu --openfoam case", folder.path());
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_NE(result.output.find("intersect"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(folder / "crossing.vtu"));
  EXPECT_FALSE(std::filesystem::exists(folder / "case"));
  // The one file left: the crossing triangles, for the user to open.
  const std::string findings = read_text_file(folder / "crossing.vtu.preflight.vtp");
  EXPECT_NE(result.output.find("crossing.vtu.preflight.vtp"), std::string::npos) << result.output;
  EXPECT_NE(findings.find("Name=\"surface_triangle\""), std::string::npos) << findings;
  // Three crossing pairs: the first tetrahedron's face 3 with the second's faces 4, 5 and 6.
  EXPECT_NE(findings.find("NumberOfPolys=\"4\""), std::string::npos) << findings;
  EXPECT_NE(findings.find("Name=\"surface_triangle\" format=\"ascii\">\n3\n4\n5\n6\n"), std::string::npos) << findings;
}

// An open tube (a vessel cut at both ends) as OFF: 24 segments of radius 3, 13 rings over 10 mm.
std::string open_tube_off() {
  const int segments = 24, rings = 13;
  std::string text = "OFF\n" + std::to_string(segments * rings) + " " + std::to_string(2 * segments * (rings - 1)) + " 0\n";
  for (int k = 0; k < rings; ++k) {
    for (int j = 0; j < segments; ++j) {
      const double angle = 2.0 * 3.14159265358979 * (j + 0.5 * (k % 2)) / segments;
      text += std::to_string(3.0 * std::cos(angle)) + " " + std::to_string(3.0 * std::sin(angle)) + " " +
              std::to_string(10.0 * k / (rings - 1)) + "\n";
    }
  }
  auto index = [&](int k, int j) { return std::to_string(k * segments + (j % segments)); };
  for (int k = 0; k + 1 < rings; ++k) {
    for (int j = 0; j < segments; ++j) {
      if (k % 2 == 0) {
        text += "3 " + index(k, j) + " " + index(k, j + 1) + " " + index(k + 1, j) + "\n";
        text += "3 " + index(k, j + 1) + " " + index(k + 1, j + 1) + " " + index(k + 1, j) + "\n";
      } else {
        text += "3 " + index(k, j) + " " + index(k + 1, j + 1) + " " + index(k + 1, j) + "\n";
        text += "3 " + index(k, j) + " " + index(k, j + 1) + " " + index(k + 1, j + 1) + "\n";
      }
    }
  }
  return text;
}

TEST(Cli, VolumeCapsAVesselAndWritesANamedOpenFoamCase) {
  TemporaryDirectory folder;
  write_text_file(folder / "tube.off", open_tube_off());
  const CommandResult result =
      run_cli("volume tube.off -o tube.msh --cap-open-ends --volume-gradation 1.3 --quality 1.5 --face-name 0=wall "
              "--face-name 1=inlet --face-name 2=outlet_1 --openfoam case --report volume.json",
              folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("patches wall ("), std::string::npos) << result.output;
  const std::string boundary = read_text_file(folder / "case" / "constant" / "polyMesh" / "boundary");
  for (const char* patch : {"wall\n    {\n        type            wall;", "inlet\n    {\n        type            patch;",
                            "outlet_1\n    {\n        type            patch;"}) {
    EXPECT_NE(boundary.find(patch), std::string::npos) << boundary;
  }
  const std::string msh = read_text_file(folder / "tube.msh");
  EXPECT_NE(msh.find("\"outlet_1\""), std::string::npos);
  const auto report = nlohmann::json::parse(read_text_file(folder / "volume.json"));
  EXPECT_EQ(report["caps"].size(), 2u);
  EXPECT_EQ(report["openfoam"]["patches"].size(), 3u);
  // Measured 9.4 degrees and radius-edge 2.44: a few tetrahedra resting on this coarse
  // 24-segment tube's surface, which -Y keeps and the sliver repair does not move (the 10 degree
  // and ratio-2 bounds are asserted on the finer 32-segment tube in tests/volume).
  EXPECT_GT(report["volume"]["quality"]["min_dihedral_deg"].get<double>(), 5.0);
  EXPECT_LT(report["volume"]["quality"]["max_radius_edge_ratio"].get<double>(), 5.0);
  EXPECT_GT(report["volume"]["size_field"]["bands_by_depth"].size(), 1u);
  // Sizes from a surface metric (.sol, one scalar per input vertex; the cap points keep their
  // edge lengths, all above 0.4 mm here): the smallest surface size is the metric's.
  std::string sizes = "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n312\n1 1\n";
  for (int v = 0; v < 312; ++v) sizes += "0.4\n";
  write_text_file(folder / "sizes.sol", sizes + "End\n");
  const CommandResult sized =
      run_cli("volume tube.off -o sized.vtu --cap-open-ends --surface-metric sizes.sol --report sized.json", folder.path());
  ASSERT_EQ(sized.exit_code, 0) << sized.output;
  const auto sized_report = nlohmann::json::parse(read_text_file(folder / "sized.json"));
  EXPECT_DOUBLE_EQ(sized_report["volume"]["size_field"]["surface_size_min_mm"].get<double>(), 0.4);
  EXPECT_GT(sized_report["volume"]["quality"]["tetrahedra"].get<double>(), report["volume"]["quality"]["tetrahedra"].get<double>());
  // A malformed name fails before anything is written.
  const CommandResult bad = run_cli("volume tube.off -o other.vtu --cap-open-ends --face-name wall", folder.path());
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_NE(bad.output.find("volume.face_names: 'wall' is not ID=NAME"), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(folder / "other.vtu"));
}

// Points on a sphere of radius 10 along a Fibonacci spiral (even spacing, no randomness).
std::string sphere_points_xyz(int count) {
  std::string text;
  const double golden = 3.14159265358979 * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / count;
    const double r = std::sqrt(1.0 - z * z);
    text += std::to_string(10.0 * r * std::cos(golden * i)) + " " + std::to_string(10.0 * r * std::sin(golden * i)) + " " +
            std::to_string(10.0 * z) + "\n";
  }
  return text;
}

TEST(Cli, ReconstructPointCloudsAndRefuseBadOnes) {
  TemporaryDirectory folder;
  write_text_file(folder / "sphere.xyz", sphere_points_xyz(3000));
  CommandResult result = run_cli("reconstruct sphere.xyz -o sphere.ply --fill-holes --report reconstruct.json", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("advancing-front"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("closed, manifold, outward"), std::string::npos) << result.output;
  EXPECT_TRUE(std::filesystem::exists(folder / "reconstruct.json"));
  result = run_cli("reconstruct sphere.xyz -o poisson.vtp --method poisson", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("closed, manifold, outward"), std::string::npos) << result.output;

  // A config whose input is a point file: the surface stage reconstructs it.
  write_text_file(folder / "points.yaml", "name: sphere_points\ninput: sphere.xyz\nstages: [surface, smooth]\n"
                                          "reconstruct:\n  fill_holes: true\nsmooth:\n  iterations: 5\n");
  result = run_cli("run points.yaml", folder.path());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_TRUE(std::filesystem::exists(folder / "anatomesh_output" / "sphere_points" / "surface.vtp"));

  std::string line;
  for (int i = 0; i < 50; ++i) line += std::to_string(i) + " " + std::to_string(2 * i) + " " + std::to_string(3 * i) + "\n";
  write_text_file(folder / "line.xyz", line);
  result = run_cli("reconstruct line.xyz -o line.ply", folder.path());
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_NE(result.output.find("collinear"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(folder / "line.ply"));
  write_text_file(folder / "typo.xyz", "1 2 3\n4 5 six\n");
  result = run_cli("reconstruct typo.xyz -o typo.ply", folder.path());
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_NE(result.output.find("typo.xyz:2"), std::string::npos) << result.output;
  result = run_cli("reconstruct sphere.xyz -o bad.ply --method marching-cubes", folder.path());
  EXPECT_NE(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("advancing-front"), std::string::npos) << result.output;  // the choices are listed
}

}  // namespace
