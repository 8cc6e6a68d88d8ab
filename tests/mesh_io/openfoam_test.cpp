// OpenFOAM polyMesh writer: the files parsed back and checked against OpenFOAM's rules
// (upper-triangular order, faces out of their owner, patches and zones), atomic replacement,
// errors, and OpenFOAM's own checkMesh when the openfoam package is installed.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <algorithm>
#include "anatomesh/core/error.h"
#include "anatomesh/mesh_io/volume_io.h"
#include "test_support.h"
#include "volume_fixtures.h"

namespace anatomesh {
namespace {

using testing::make_two_region_bar;
using testing::read_text_file;
using testing::TemporaryDirectory;

// The body of an OpenFOAM list file after its FoamFile header: the count and the entries as text.
std::vector<std::string> list_entries(const std::filesystem::path& path, std::size_t& count) {
  const std::string text = read_text_file(path);
  const std::size_t header_end = text.find("}\n", text.find("FoamFile"));
  std::istringstream stream(text.substr(header_end + 2));
  stream >> count;
  std::string line;
  std::vector<std::string> entries;
  while (std::getline(stream, line)) {
    if (line.empty() || line == "(" || line == ")") continue;
    entries.push_back(line);
  }
  return entries;
}

std::vector<std::array<std::uint32_t, 3>> read_faces(const std::filesystem::path& path) {
  std::size_t count = 0;
  std::vector<std::array<std::uint32_t, 3>> faces;
  for (const std::string& entry : list_entries(path, count)) {
    std::array<std::uint32_t, 3> face{};
    EXPECT_EQ(std::sscanf(entry.c_str(), "3(%u %u %u)", &face[0], &face[1], &face[2]), 3) << entry;
    faces.push_back(face);
  }
  EXPECT_EQ(faces.size(), count);
  return faces;
}

std::vector<std::uint32_t> read_labels(const std::filesystem::path& path) {
  std::size_t count = 0;
  std::vector<std::uint32_t> labels;
  for (const std::string& entry : list_entries(path, count)) labels.push_back(static_cast<std::uint32_t>(std::stoul(entry)));
  EXPECT_EQ(labels.size(), count);
  return labels;
}

VolumeWriteOptions bar_names() {
  return {.region_names = {{1, "left"}, {2, "right"}},
          .face_names = {{11, "inlet"}, {12, "outlet_1"}, {13, "wall_front"}, {14, "wall_back"}, {15, "wall"}}};
}

TEST(OpenFoamIo, WritesUpperTriangularFacesOutOfTheirOwner) {
  const TemporaryDirectory folder;
  const TetMesh mesh = make_two_region_bar();
  const OpenFoamReport report = write_openfoam(mesh, folder / "case", bar_names());
  const auto poly = folder / "case" / "constant" / "polyMesh";
  for (const char* name : {"points", "faces", "owner", "neighbour", "boundary", "cellZones"}) {
    ASSERT_TRUE(std::filesystem::exists(poly / name)) << name;
    EXPECT_NE(read_text_file(poly / name).find("FoamFile"), std::string::npos) << name;
  }
  EXPECT_TRUE(std::filesystem::exists(folder / "case" / "system" / "controlDict"));

  const auto faces = read_faces(poly / "faces");
  const auto owner = read_labels(poly / "owner");
  const auto neighbour = read_labels(poly / "neighbour");
  ASSERT_EQ(owner.size(), faces.size());
  // 12 tetrahedra: 48 tet faces, 20 boundary triangles, so 14 internal faces.
  EXPECT_EQ(faces.size(), 34u);
  EXPECT_EQ(neighbour.size(), 14u);
  EXPECT_EQ(report.internal_face_count, 14u);
  EXPECT_EQ(report.cell_count, 12u);
  for (std::size_t f = 0; f < neighbour.size(); ++f) {
    EXPECT_LT(owner[f], neighbour[f]) << "face " << f;
    if (f > 0) {
      EXPECT_TRUE(owner[f - 1] < owner[f] || (owner[f - 1] == owner[f] && neighbour[f - 1] < neighbour[f])) << "face " << f;
    }
  }
  // Every face points away from its owner's centroid (and towards its neighbour's).
  auto centroid = [&](std::uint32_t cell) {
    const auto& t = mesh.tetrahedra[cell];
    return (mesh.points[t[0]] + mesh.points[t[1]] + mesh.points[t[2]] + mesh.points[t[3]]) / 4.0;
  };
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const Vector3 &a = mesh.points[faces[f][0]], &b = mesh.points[faces[f][1]], &c = mesh.points[faces[f][2]];
    const Vector3 normal = cross(b - a, c - a);
    EXPECT_GT(dot(normal, (a + b + c) / 3.0 - centroid(owner[f])), 0.0) << "face " << f;
    if (f < neighbour.size()) {
      EXPECT_LT(dot(normal, (a + b + c) / 3.0 - centroid(neighbour[f])), 0.0) << "face " << f;
    }
  }

  // Patches in face-id order, contiguous after the internal faces, typed by their names.
  ASSERT_EQ(report.patches.size(), 6u);
  const std::vector<std::string> names = {"inlet", "outlet_1", "wall_front", "wall_back", "wall", "face_16"};
  std::size_t start = neighbour.size();
  for (std::size_t p = 0; p < names.size(); ++p) {
    EXPECT_EQ(report.patches[p].name, names[p]);
    EXPECT_EQ(report.patches[p].type, names[p].find("wall") != std::string::npos ? "wall" : "patch");
    EXPECT_EQ(report.patches[p].start_face, start);
    start += report.patches[p].face_count;
  }
  EXPECT_EQ(start, faces.size());
  EXPECT_NEAR(report.patches[0].area_mm2, 1.0, 1e-12);   // x = 0: the unit square
  EXPECT_NEAR(report.patches[2].area_mm2, 2.0, 1e-12);   // y = 0: the 2 x 1 side
  const std::string boundary = read_text_file(poly / "boundary");
  EXPECT_NE(boundary.find("inlet\n    {\n        type            patch;"), std::string::npos) << boundary;
  EXPECT_NE(boundary.find("wall_back\n    {\n        type            wall;"), std::string::npos) << boundary;
  // One zone per region, with its cells.
  ASSERT_EQ(report.cell_zones.size(), 2u);
  EXPECT_EQ(report.cell_zones[0], std::make_pair(std::string("left"), std::size_t{6}));
  EXPECT_EQ(report.cell_zones[1], std::make_pair(std::string("right"), std::size_t{6}));
  const std::string zones = read_text_file(poly / "cellZones");
  EXPECT_NE(zones.find("right\n{\n    type cellZone;\ncellLabels      List<label> 6\n(\n6\n7\n"), std::string::npos) << zones;
}

TEST(OpenFoamIo, ReplacesAPreviousPolyMeshAndKeepsTheUsersControlDict) {
  const TemporaryDirectory folder;
  const auto poly = folder / "case" / "constant" / "polyMesh";
  std::filesystem::create_directories(poly);
  testing::write_text_file(poly / "stale", "old");
  std::filesystem::create_directories(folder / "case" / "system");
  testing::write_text_file(folder / "case" / "system" / "controlDict", "mine");
  write_openfoam(make_two_region_bar(), folder / "case");
  EXPECT_FALSE(std::filesystem::exists(poly / "stale"));
  EXPECT_TRUE(std::filesystem::exists(poly / "owner"));
  EXPECT_EQ(read_text_file(folder / "case" / "system" / "controlDict"), "mine");
  // Nothing else is left in constant/ (no temporary or previous folder).
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(folder / "case" / "constant")) ++entries;
  EXPECT_EQ(entries, 1u);
}

TEST(OpenFoamIo, RefusesBadNamesAndLeavesNothing) {
  const TemporaryDirectory folder;
  testing::expect_error([&] { write_openfoam(make_two_region_bar(), folder / "a", {.face_names = {{11, "in let"}}}); },
                        {"polyMesh", "face id 11", "'in let'", "OpenFOAM word"});
  testing::expect_error(
      [&] { write_openfoam(make_two_region_bar(), folder / "b", {.face_names = {{11, "wall"}, {12, "wall"}}}); },
      {"face ids 11 and 12", "'wall'"});
  EXPECT_FALSE(std::filesystem::exists(folder / "a"));
  EXPECT_FALSE(std::filesystem::exists(folder / "b"));
}

TEST(OpenFoamIo, RefusesAnOuterFaceWithoutFaceId) {
  const TemporaryDirectory folder;
  TetMesh mesh = make_two_region_bar();
  mesh.boundary_triangles.pop_back();
  mesh.boundary_labels.pop_back();
  testing::expect_error([&] { write_openfoam(mesh, folder / "case"); }, {"outer face", "not a boundary triangle"});
  EXPECT_FALSE(std::filesystem::exists(folder / "case"));
}

// The bar with the triangles between its two regions as boundary triangles of face id 20: a
// surface inside the volume, whose face id must reach OpenFOAM as a faceZone.
TetMesh bar_with_named_interface(std::size_t& interface_count) {
  TetMesh mesh = make_two_region_bar();
  std::map<std::array<std::uint32_t, 3>, std::set<std::int32_t>> regions_of_face;
  for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
    const auto& tet = mesh.tetrahedra[t];
    for (int skip = 0; skip < 4; ++skip) {
      std::array<std::uint32_t, 3> key{};
      int k = 0;
      for (int i = 0; i < 4; ++i) {
        if (i != skip) key[k++] = tet[i];
      }
      std::sort(key.begin(), key.end());
      regions_of_face[key].insert(mesh.region_labels[t]);
    }
  }
  interface_count = 0;
  for (const auto& [key, regions] : regions_of_face) {
    if (regions.size() != 2) continue;
    mesh.boundary_triangles.push_back(key);
    mesh.boundary_labels.push_back(20);
    ++interface_count;
  }
  return mesh;
}

TEST(OpenFoamIo, FaceIdsInsideTheVolumeBecomeFaceZones) {
  const TemporaryDirectory folder;
  std::size_t interface_count = 0;
  const TetMesh mesh = bar_with_named_interface(interface_count);
  ASSERT_GT(interface_count, 0u);
  VolumeWriteOptions names = bar_names();
  names.face_names[20] = "interface";
  const OpenFoamReport report = write_openfoam(mesh, folder / "case", names);
  ASSERT_EQ(report.face_zones.size(), 1u);
  EXPECT_EQ(report.face_zones[0].first, "interface");
  EXPECT_EQ(report.face_zones[0].second, interface_count);
  // Every face the zone lists is an internal face whose corners are an interface triangle.
  const auto faces = read_faces(folder / "case/constant/polyMesh/faces");
  const std::string zones = read_text_file(folder / "case/constant/polyMesh/faceZones");
  const std::size_t list = zones.find("faceLabels      List<label> ");
  ASSERT_NE(list, std::string::npos) << zones;
  std::istringstream stream(zones.substr(list + 28));
  std::size_t count = 0;
  char bracket = 0;
  stream >> count >> bracket;
  ASSERT_EQ(count, interface_count);
  std::set<std::array<std::uint32_t, 3>> expected(mesh.boundary_triangles.end() - static_cast<std::ptrdiff_t>(interface_count),
                                                  mesh.boundary_triangles.end());
  for (std::size_t i = 0; i < count; ++i) {
    std::size_t face = 0;
    stream >> face;
    ASSERT_LT(face, report.internal_face_count);
    auto corners = faces[face];
    std::sort(corners.begin(), corners.end());
    EXPECT_TRUE(expected.count(corners)) << "face " << face;
  }
}

// OpenFOAM's checkMesh (Debian package openfoam) on the written case.
TEST(OpenFoamIo, CheckMeshAcceptsTheCase) {
  if (!std::filesystem::exists("/usr/bin/checkMesh")) GTEST_SKIP() << "checkMesh is absent (Debian package openfoam)";
  const TemporaryDirectory folder;
  std::size_t interface_count = 0;
  write_openfoam(bar_with_named_interface(interface_count), folder / "case", bar_names());
  const std::string log = (folder / "checkMesh.log").string();
  // Debian's OpenFOAM finds its etc/ (global controlDict) through WM_PROJECT_DIR.
  const std::string command = "WM_PROJECT_DIR=/usr/share/openfoam /usr/bin/checkMesh -case '" + (folder / "case").string() +
                              "' > '" + log + "' 2>&1";
  const int status = std::system(command.c_str());
  const std::string output = read_text_file(log);
  EXPECT_EQ(status, 0) << output;
  EXPECT_NE(output.find("Mesh OK."), std::string::npos) << output;
  EXPECT_EQ(output.find("Failed"), std::string::npos) << output;
  EXPECT_EQ(output.find("***"), std::string::npos) << output;  // checkMesh's mark of a failed check
  EXPECT_NE(output.find("cells:            12"), std::string::npos) << output;
  EXPECT_NE(output.find("Upper triangular ordering OK."), std::string::npos) << output;
  EXPECT_NE(output.find("cell zones:       2"), std::string::npos) << output;
  EXPECT_NE(output.find("face zones:       1"), std::string::npos) << output;
}

}  // namespace
}  // namespace anatomesh
