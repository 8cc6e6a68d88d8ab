// Volume formats: round trips of a two-region tetrahedral mesh with labelled boundary faces
// through .vtu, .mesh and .msh, the MSH 4.1 layout, reading foreign MSH files, and errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include "anatomesh/core/error.h"
#include "anatomesh/mesh_io/volume_io.h"
#include "test_support.h"
#include "volume_fixtures.h"

namespace anatomesh {
namespace {

using testing::TemporaryDirectory;
using testing::write_text_file;

using testing::error_message;
using testing::make_two_region_bar;

// Elements as sorted (vertices, label) lists: formats may regroup elements by label.
template <std::size_t N>
std::vector<std::pair<std::array<std::uint32_t, N>, std::int32_t>> labelled(
    const std::vector<std::array<std::uint32_t, N>>& elements, const std::vector<std::int32_t>& labels) {
  std::vector<std::pair<std::array<std::uint32_t, N>, std::int32_t>> result;
  for (std::size_t e = 0; e < elements.size(); ++e) result.emplace_back(elements[e], labels[e]);
  std::sort(result.begin(), result.end());
  return result;
}

TEST(VolumeFixture, TwoRegionBarIsValid) {
  const TetMesh mesh = make_two_region_bar();
  EXPECT_EQ(mesh.validate(), "");
  EXPECT_EQ(mesh.tetrahedra.size(), 12u);
  EXPECT_EQ(mesh.boundary_triangles.size(), 2u * 2 + 4u * 4);  // 2 end squares + 4 long sides of 2 squares
}

class VolumeRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(VolumeRoundTrip, KeepsPointsElementsAndLabels) {
  TetMesh original = make_two_region_bar();
  // Non-round coordinates check that positions survive text formats exactly.
  for (Vector3& p : original.points) p = p * 1.1 + Vector3{0.1, 1.0 / 3.0, -7e-5};
  TemporaryDirectory folder;
  const auto path = folder / ("bar" + GetParam());
  write_volume(original, path);
  const TetMesh read = read_volume(path);
  ASSERT_EQ(read.points.size(), original.points.size());
  for (std::size_t v = 0; v < original.points.size(); ++v) EXPECT_EQ(read.points[v], original.points[v]) << v;
  EXPECT_EQ(labelled(read.tetrahedra, read.region_labels), labelled(original.tetrahedra, original.region_labels));
  EXPECT_EQ(labelled(read.boundary_triangles, read.boundary_labels),
            labelled(original.boundary_triangles, original.boundary_labels));
  EXPECT_EQ(read.validate(), "");
}

INSTANTIATE_TEST_SUITE_P(AllFormats, VolumeRoundTrip, ::testing::Values(".vtu", ".mesh", ".msh"),
                         [](const auto& info) { return info.param.substr(1); });

TEST(GmshIo, WritesMsh41WithNamedPhysicalGroups) {
  TemporaryDirectory folder;
  const auto path = folder / "bar.msh";
  write_volume(make_two_region_bar(), path, {.region_names = {{1, "blood"}}, .face_names = {{11, "inlet"}}});
  const std::string text = testing::read_text_file(path);
  EXPECT_EQ(text.rfind("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n", 0), 0u);
  EXPECT_NE(text.find("$PhysicalNames\n8\n"), std::string::npos);  // 6 faces + 2 regions
  EXPECT_NE(text.find("3 1 \"blood\"\n"), std::string::npos);
  EXPECT_NE(text.find("3 2 \"region_2\"\n"), std::string::npos);
  EXPECT_NE(text.find("2 11 \"inlet\"\n"), std::string::npos);
  EXPECT_NE(text.find("2 16 \"face_16\"\n"), std::string::npos);
  EXPECT_NE(text.find("$Entities\n0 0 6 2\n"), std::string::npos);
  EXPECT_NE(text.find("$Nodes\n1 12 1 12\n3 1 0 12\n"), std::string::npos);
  EXPECT_NE(text.find("$Elements\n8 32 1 32\n"), std::string::npos);
  // The first surface entity (face id 11, x = 0) spans its bounding box and names its group.
  EXPECT_NE(text.find("\n1 0 0 0 0 1 1 1 11 0\n"), std::string::npos);
}

TEST(GmshIo, NonPositiveLabelsGetFreshPhysicalTags) {
  TetMesh mesh = make_two_region_bar();
  for (std::int32_t& label : mesh.region_labels) label -= 1;  // regions 0 and 1
  TemporaryDirectory folder;
  write_volume(mesh, folder / "zero.msh");
  const std::string text = testing::read_text_file(folder / "zero.msh");
  EXPECT_NE(text.find("3 2 \"region_0\"\n"), std::string::npos) << text.substr(0, 400);
  const TetMesh read = read_volume(folder / "zero.msh");
  std::set<std::int32_t> regions(read.region_labels.begin(), read.region_labels.end());
  EXPECT_EQ(regions, (std::set<std::int32_t>{1, 2}));
}

// The single-tetrahedron files below: four points, the tetrahedron (0, 1, 2, 3) with `region`,
// and one boundary triangle (0, 2, 1) with `face_id`.
void expect_one_tetrahedron_and_one_face(const TetMesh& mesh, std::int32_t region, std::int32_t face_id) {
  ASSERT_EQ(mesh.points.size(), 4u);
  ASSERT_EQ(mesh.tetrahedra.size(), 1u);
  EXPECT_EQ(mesh.tetrahedra[0], (std::array<std::uint32_t, 4>{0, 1, 2, 3}));
  EXPECT_EQ(mesh.region_labels[0], region);
  ASSERT_EQ(mesh.boundary_triangles.size(), 1u);
  EXPECT_EQ(mesh.boundary_triangles[0], (std::array<std::uint32_t, 3>{0, 2, 1}));
  EXPECT_EQ(mesh.boundary_labels[0], face_id);
}

TEST(GmshIo, ReadsForeignFileWithSparseTagsOtherElementsAndEntityFallback) {
  TemporaryDirectory folder;
  const auto path = folder / "foreign.msh";
  // One tetrahedron in volume entity 7 (physical 42) and one triangle on surface entity 3 (no
  // physical group: the label falls back to the entity tag), plus lines, points and a node
  // block with parametric coordinates, none of which the reader needs.
  write_text_file(path,
                  "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
                  "$PhysicalNames\n1\n3 42 \"tissue\"\n$EndPhysicalNames\n"
                  "$Entities\n1 1 1 1\n1 0 0 0 0\n2 0 0 0 1 0 0 0 2 1 -1\n3 0 0 0 1 1 0 0 1 2\n"
                  "7 0 0 0 1 1 1 1 42 1 3\n$EndEntities\n"
                  "$Nodes\n2 4 10 40\n2 3 1 3\n10\n20\n30\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n"
                  "3 7 0 1\n40\n0 0 1\n$EndNodes\n"
                  "$Elements\n4 4 1 4\n0 1 15 1\n1 10\n1 2 1 1\n2 10 20\n2 3 2 1\n3 10 30 20\n"
                  "3 7 4 1\n4 10 20 30 40\n$EndElements\n"
                  "$NodeData\n1\n\"pressure\"\n$EndNodeData\n");
  const TetMesh mesh = read_volume(path);
  ASSERT_NO_FATAL_FAILURE(expect_one_tetrahedron_and_one_face(mesh, 42, 3));
  EXPECT_EQ(mesh.points[3], (Vector3{0, 0, 1}));
}

// Binary MSH 4.1, meshio's and `gmsh -bin`'s default, was refused ("save as ASCII"). A file made
// byte by byte from the format's reference, in both byte orders: a line element to skip, a
// triangle and a tetrahedron with physical tags, sparse node tags, and a text $PhysicalNames.
std::string binary_msh(bool other_byte_order) {
  std::string out = "$MeshFormat\n4.1 1 8\n";
  const auto put = [&](auto value) {
    unsigned char raw[sizeof(value)];
    std::memcpy(raw, &value, sizeof(value));
    if (other_byte_order) std::reverse(raw, raw + sizeof(value));
    out.append(reinterpret_cast<const char*>(raw), sizeof(value));
  };
  put(std::int32_t{1});
  out += "\n$EndMeshFormat\n$PhysicalNames\n1\n3 7 \"blood\"\n$EndPhysicalNames\n$Entities\n";
  for (const std::uint64_t count : {0, 0, 1, 1}) put(count);
  put(std::int32_t{1});  // surface 1: its box, physical tag 5, no bounding curve
  for (int i = 0; i < 6; ++i) put(0.0);
  put(std::uint64_t{1});
  put(std::int32_t{5});
  put(std::uint64_t{0});
  put(std::int32_t{1});  // volume 1: its box, physical tag 7, bounded by surface 1
  for (int i = 0; i < 6; ++i) put(0.0);
  put(std::uint64_t{1});
  put(std::int32_t{7});
  put(std::uint64_t{1});
  put(std::int32_t{1});
  out += "\n$EndEntities\n$Nodes\n";
  for (const std::uint64_t value : {1, 4, 10, 13}) put(value);
  put(std::int32_t{3});
  put(std::int32_t{1});
  put(std::int32_t{0});
  put(std::uint64_t{4});
  for (const std::uint64_t tag : {10, 11, 12, 13}) put(tag);
  for (const double coordinate : {0.0, 0.0, 0.0, 1.5, 0.0, 0.0, 0.0, 1.5, 0.0, 0.0, 0.0, 1.5}) put(coordinate);
  out += "\n$EndNodes\n$Elements\n";
  for (const std::uint64_t value : {3, 3, 1, 3}) put(value);
  const auto block = [&](std::int32_t dimension, std::int32_t entity, std::int32_t type, std::uint64_t tag, std::vector<std::uint64_t> nodes) {
    put(dimension);
    put(entity);
    put(type);
    put(std::uint64_t{1});
    put(tag);
    for (const std::uint64_t node : nodes) put(node);
  };
  block(1, 9, 1, 1, {10, 11});  // a line, skipped
  block(2, 1, 2, 2, {10, 12, 11});
  block(3, 1, 4, 3, {10, 11, 12, 13});
  out += "\n$EndElements\n";
  return out;
}

TEST(GmshIo, ReadsBinaryMsh41InEitherByteOrder) {
  TemporaryDirectory folder;
  for (const bool other_byte_order : {false, true}) {
    write_text_file(folder / "binary.msh", binary_msh(other_byte_order));
    SCOPED_TRACE(other_byte_order ? "the other byte order" : "native byte order");
    const TetMesh read = read_volume(folder / "binary.msh");
    ASSERT_NO_FATAL_FAILURE(expect_one_tetrahedron_and_one_face(read, 7, 5));
    EXPECT_EQ(read.points[1], (Vector3{1.5, 0.0, 0.0}));
    EXPECT_EQ(read.points[3], (Vector3{0.0, 0.0, 1.5}));
  }
  // Cut inside the nodes: an error naming the file.
  std::string cut = binary_msh(false);
  cut.resize(cut.find("$Nodes") + 60);
  write_text_file(folder / "cut.msh", cut);
  const std::string message = error_message([&] { read_volume(folder / "cut.msh"); });
  EXPECT_NE(message.find("cut.msh"), std::string::npos) << message;
  EXPECT_NE(message.find("binary MSH"), std::string::npos) << message;  // a count past the end, or the data cut
}

// The same mesh through Gmsh's own binary writer.
TEST(GmshIo, ReadsWhatGmshWritesAsBinary) {
  if (!std::filesystem::exists("/usr/bin/gmsh")) GTEST_SKIP() << "gmsh is absent (Debian package gmsh)";
  TemporaryDirectory folder;
  const TetMesh original = make_two_region_bar();
  write_volume(original, folder / "ascii.msh");
  const std::string command = "/usr/bin/gmsh '" + (folder / "ascii.msh").string() + "' -save -bin -format msh41 -o '" +
                              (folder / "binary.msh").string() + "' > '" + (folder / "gmsh.log").string() + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << testing::read_text_file(folder / "gmsh.log");
  ASSERT_NE(testing::read_text_file(folder / "binary.msh").find("4.1 1 8"), std::string::npos);
  const TetMesh read = read_volume(folder / "binary.msh");
  ASSERT_EQ(read.points.size(), original.points.size());
  for (std::size_t v = 0; v < original.points.size(); ++v) EXPECT_EQ(read.points[v], original.points[v]) << v;
  EXPECT_EQ(labelled(read.tetrahedra, read.region_labels), labelled(original.tetrahedra, original.region_labels));
  EXPECT_EQ(labelled(read.boundary_triangles, read.boundary_labels), labelled(original.boundary_triangles, original.boundary_labels));
}

TEST(GmshIo, RejectsOtherVersionsAndUnknownNodes) {
  TemporaryDirectory folder;
  write_text_file(folder / "old.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n");
  std::string message = error_message([&] { read_volume(folder / "old.msh"); });
  EXPECT_NE(message.find("old.msh"), std::string::npos) << message;
  EXPECT_NE(message.find("2.2"), std::string::npos) << message;

  write_text_file(folder / "dangling.msh",
                  "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 1 1 1\n3 1 0 1\n1\n0 0 0\n$EndNodes\n"
                  "$Elements\n1 1 1 1\n3 1 4 1\n1 1 2 3 4\n$EndElements\n");
  message = error_message([&] { read_volume(folder / "dangling.msh"); });
  EXPECT_NE(message.find("line 13"), std::string::npos) << message;
  EXPECT_NE(message.find("node 2"), std::string::npos) << message;
}

TEST(VtuIo, WritesCellKindAndReadsLabels) {
  TemporaryDirectory folder;
  const auto path = folder / "bar.vtu";
  write_volume(make_two_region_bar(), path);
  const std::string text = testing::read_text_file(path);
  for (const char* name : {"Name=\"region\"", "Name=\"face_id\"", "Name=\"cell_kind\""}) {
    EXPECT_NE(text.find(name), std::string::npos) << name;
  }
}

TEST(MeditVolumeIo, WritesTetrahedraWithRegionRefs) {
  TemporaryDirectory folder;
  const auto path = folder / "bar.mesh";
  write_volume(make_two_region_bar(), path);
  const std::string text = testing::read_text_file(path);
  EXPECT_NE(text.find("Tetrahedra\n12\n"), std::string::npos);
  EXPECT_NE(text.find("Triangles\n20\n"), std::string::npos);
  EXPECT_NE(text.find(" 2\n\nEnd"), std::string::npos) << "last tetrahedron has region 2";
}

TEST(VolumeIo, ErrorsNameTheFile) {
  TemporaryDirectory folder;
  std::string message = error_message([&] { read_volume(folder / "absent.vtu"); });
  EXPECT_NE(message.find("absent.vtu"), std::string::npos) << message;
  EXPECT_NE(message.find("not found"), std::string::npos) << message;

  message = error_message([&] { write_volume(make_two_region_bar(), folder / "bar.stl"); });
  EXPECT_NE(message.find(".msh"), std::string::npos) << message;

  TetMesh broken = make_two_region_bar();
  broken.region_labels.pop_back();
  message = error_message([&] { write_volume(broken, folder / "broken.msh"); });
  EXPECT_NE(message.find("broken.msh"), std::string::npos) << message;
  EXPECT_FALSE(std::filesystem::exists(folder / "broken.msh"));

  broken = make_two_region_bar();
  broken.tetrahedra[3][2] = 99;
  message = error_message([&] { write_volume(broken, folder / "broken.vtu"); });
  EXPECT_NE(message.find("tetrahedron 3"), std::string::npos) << message;

  message = error_message([&] { write_volume(TetMesh{}, folder / "empty.mesh"); });
  EXPECT_NE(message.find("no tetrahedra"), std::string::npos) << message;

  // A point that is not a number: refused when read (info reported it as `valid: false`) and
  // when written.
  write_volume(make_two_region_bar(), folder / "bar.msh");
  std::string text = testing::read_text_file(folder / "bar.msh");
  // The last node's coordinates are the line before $EndNodes (MSH 4.1 gives a block's tags, then
  // its coordinates).
  const std::size_t end_nodes = text.find("$EndNodes");
  ASSERT_NE(end_nodes, std::string::npos);
  const std::size_t line = text.rfind('\n', end_nodes - 2);
  text.replace(line + 1, text.find(' ', line + 1) - line - 1, "nan");
  write_text_file(folder / "nan.msh", text);
  message = error_message([&] { read_volume(folder / "nan.msh"); });
  EXPECT_NE(message.find("nan.msh"), std::string::npos) << message;
  EXPECT_NE(message.find("not a finite number"), std::string::npos) << message;
  broken = make_two_region_bar();
  broken.points[1].y = std::numeric_limits<double>::infinity();
  message = error_message([&] { write_volume(broken, folder / "infinite.vtu"); });
  EXPECT_NE(message.find("point 1"), std::string::npos) << message;

  write_text_file(folder / "surface_only.mesh",
                  "MeshVersionFormatted 2\nDimension 3\nVertices\n3\n0 0 0 0\n1 0 0 0\n0 1 0 0\nTriangles\n1\n1 2 3 1\nEnd\n");
  message = error_message([&] { read_volume(folder / "surface_only.mesh"); });
  EXPECT_NE(message.find("surface_only.mesh"), std::string::npos) << message;
  EXPECT_NE(message.find("no tetrahedra"), std::string::npos) << message;
}

}  // namespace
}  // namespace anatomesh
