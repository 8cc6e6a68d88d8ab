// Surface formats: write/read round trips, hand-written files of each dialect, error messages
// and the real surfaces of the shared data.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>

#include "anatomesh/core/error.h"
#include "anatomesh/core/timer.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "test_support.h"

namespace anatomesh {
namespace {

using testing::TemporaryDirectory;
using testing::write_text_file;

using testing::error_message;

// A labelled test surface: an icosphere whose labels follow the octant of each triangle,
// with one vertex fan deleted so the writer must skip dead slots and renumber.
SurfaceMesh labelled_sphere_with_hole() {
  SurfaceMesh mesh = testing::make_icosphere(2, 3.0);
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    const auto v = mesh.triangle(TriangleId(t));
    const Vector3 centre = (mesh.position(VertexId(v[0])) + mesh.position(VertexId(v[1])) + mesh.position(VertexId(v[2]))) / 3.0;
    mesh.set_label(TriangleId(t), 1 + (centre.x > 0 ? 1 : 0) + (centre.y > 0 ? 2 : 0) + (centre.z > 0 ? 4 : 0) + 100);
  }
  const VertexId removed(0);
  std::vector<TriangleId> fan;
  mesh.for_each_corner_around(removed, [&](Corner c) { fan.push_back(SurfaceMesh::triangle_of(c)); });
  for (TriangleId t : fan) mesh.delete_triangle(t);
  mesh.delete_vertex(removed);
  return mesh;
}

// Live triangles in slot order, each as its three corner positions and label.
struct FlatTriangle {
  Vector3 corners[3];
  std::int32_t label;
};
std::vector<FlatTriangle> flatten(const SurfaceMesh& mesh) {
  std::vector<FlatTriangle> flat;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    const auto v = mesh.triangle(TriangleId(t));
    flat.push_back({{mesh.position(VertexId(v[0])), mesh.position(VertexId(v[1])), mesh.position(VertexId(v[2]))},
                    mesh.label(TriangleId(t))});
  }
  return flat;
}

struct RoundTripCase {
  std::string extension;
  bool keeps_labels;
  bool keeps_doubles;  // false: positions stored as float
  bool groups_by_label = false;  // the triangles come back label by label (OBJ: one group per label)
};

class SurfaceRoundTrip : public ::testing::TestWithParam<RoundTripCase> {};

TEST_P(SurfaceRoundTrip, KeepsCountsPositionsAndLabels) {
  const RoundTripCase& format = GetParam();
  const SurfaceMesh original = labelled_sphere_with_hole();
  ASSERT_LT(original.triangle_count(), original.triangle_slot_count());
  ASSERT_LT(original.vertex_count(), original.vertex_slot_count());
  TemporaryDirectory folder;
  const auto path = folder / ("surface" + format.extension);
  write_surface(original, path);
  const SurfaceMesh read = read_surface(path);
  EXPECT_EQ(read.vertex_count(), original.vertex_count());
  EXPECT_EQ(read.triangle_count(), original.triangle_count());
  EXPECT_EQ(read.validate(), "");
  auto expected = flatten(original);
  if (format.groups_by_label) {
    std::stable_sort(expected.begin(), expected.end(), [](const FlatTriangle& x, const FlatTriangle& y) { return x.label < y.label; });
  }
  const auto actual = flatten(read);
  ASSERT_EQ(actual.size(), expected.size());
  const double tolerance = format.keeps_doubles ? 0.0 : 3.0 * 4e-7;  // float: 2^-23 relative at radius 3
  for (std::size_t t = 0; t < expected.size(); ++t) {
    for (int i = 0; i < 3; ++i) {
      ASSERT_LE(distance(actual[t].corners[i], expected[t].corners[i]), tolerance) << "triangle " << t;
    }
    ASSERT_EQ(actual[t].label, format.keeps_labels ? expected[t].label : 0) << "triangle " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(AllFormats, SurfaceRoundTrip,
                         ::testing::Values(RoundTripCase{".stl", false, false}, RoundTripCase{".obj", true, true, true},
                                           RoundTripCase{".ply", true, true}, RoundTripCase{".off", false, true},
                                           RoundTripCase{".vtp", true, true}, RoundTripCase{".vtk", true, true},
                                           RoundTripCase{".mesh", true, true}),
                         [](const auto& info) { return info.param.extension.substr(1); });

TEST(SurfaceIo, ExtensionIsCaseInsensitive) {
  TemporaryDirectory folder;
  write_surface(testing::make_cube(), folder / "CUBE.PLY");
  const SurfaceMesh read = read_surface(folder / "CUBE.PLY");
  EXPECT_EQ(read.triangle_count(), 12u);
  EXPECT_EQ(read.label(TriangleId(2)), 2);
}

TEST(SurfaceIo, VtpWritesBothLabelArraysAndHonoursTheRequestedOne) {
  TemporaryDirectory folder;
  const auto path = folder / "cube.vtp";
  write_surface(testing::make_cube(), path);
  const std::string text = testing::read_text_file(path);
  EXPECT_NE(text.find("Name=\"label\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"ModelFaceID\""), std::string::npos);
  EXPECT_EQ(read_surface(path, {.label_array = "label"}).label(TriangleId(4)), 3);
  const std::string message = error_message([&] { read_surface(path, {.label_array = "Missing"}); });
  EXPECT_NE(message.find("Missing"), std::string::npos) << message;
  EXPECT_NE(message.find("cube.vtp"), std::string::npos) << message;
}

TEST(SurfaceIo, LegacyVtkPolygonsAreTriangulatedWithTheirLabel) {
  TemporaryDirectory folder;
  const auto path = folder / "quads.vtk";
  // A unit square as one quad plus a triangle, with a CellEntityIds array.
  write_text_file(path,
                  "# vtk DataFile Version 3.0\nsquare\nASCII\nDATASET POLYDATA\nPOINTS 5 float\n"
                  "0 0 0 1 0 0 1 1 0 0 1 0 2 0 0\nPOLYGONS 2 9\n4 0 1 2 3\n3 1 4 2\n"
                  "CELL_DATA 2\nSCALARS CellEntityIds int 1\nLOOKUP_TABLE default\n7 9\n");
  const SurfaceMesh mesh = read_surface(path);
  // Field data of the whole dataset before the points, point data with normals and a lookup table
  // after the cells: read past, the labels the same.
  write_text_file(folder / "extras.vtk",
                  "# vtk DataFile Version 3.0\nsquare\nASCII\nDATASET POLYDATA\nFIELD FieldData 1\nTIME 1 1 double\n0.5\n"
                  "POINTS 5 float\n0 0 0 1 0 0 1 1 0 0 1 0 2 0 0\nPOLYGONS 2 9\n4 0 1 2 3\n3 1 4 2\n"
                  "CELL_DATA 2\nSCALARS CellEntityIds int 1\nLOOKUP_TABLE default\n7 9\n"
                  "POINT_DATA 5\nNORMALS n float\n0 0 1 0 0 1 0 0 1 0 0 1 0 0 1\nSCALARS s float 1\nLOOKUP_TABLE t\n1 2 3 4 5\n");
  const SurfaceMesh extras = read_surface(folder / "extras.vtk");
  ASSERT_EQ(extras.triangle_count(), 3u);
  EXPECT_EQ(extras.label(TriangleId(2)), 9);
  ASSERT_EQ(mesh.triangle_count(), 3u);
  EXPECT_EQ(mesh.label(TriangleId(0)), 7);
  EXPECT_EQ(mesh.label(TriangleId(1)), 7);
  EXPECT_EQ(mesh.label(TriangleId(2)), 9);
}

// VTK's legacy reader trusted the counts: a polygon list cut short crashed it (segmentation
// fault), and a binary label array cut short was dropped, every label reading 0. Each of these
// is now an error naming the file and the section.
TEST(SurfaceIo, LegacyVtkWithCountsTheDataDoesNotHoldIsRefused) {
  TemporaryDirectory folder;
  const std::string header = "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\n";
  const std::string tetrahedron_points = "POINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\n";
  const struct {
    const char* name;
    std::string text;
    std::vector<std::string> parts;
  } cases[] = {
      {"short_polygons.vtk", header + tetrahedron_points + "POLYGONS 4 16\n3 0 2 1\n3 0 1 3\n", {"short_polygons.vtk", "POLYGONS"}},
      {"huge_points.vtk", header + "POINTS 300000000 float\n" + "0 0 0 1 0 0 0 1 0 0 0 1\n", {"huge_points.vtk", "POINTS", "300000000"}},
      {"huge_polygons.vtk", header + tetrahedron_points + "POLYGONS 1 200000000\n3 0 1 2\n", {"huge_polygons.vtk", "POLYGONS"}},
      {"bad_index.vtk", header + tetrahedron_points + "POLYGONS 1 4\n3 0 1 9\n", {"bad_index.vtk", "polygon 0", "point 9"}},
      {"short_labels.vtk", header + tetrahedron_points + "POLYGONS 2 8\n3 0 2 1\n3 0 1 3\nCELL_DATA 2\nSCALARS label int 1\nLOOKUP_TABLE default\n7\n",
       {"short_labels.vtk", "CELL_DATA SCALARS label"}},
      {"not_polydata.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\n", {"not_polydata.vtk", "POLYDATA"}},
  };
  for (const auto& bad : cases) {
    write_text_file(folder / bad.name, bad.text);
    const std::string message = error_message([&] { read_surface(folder / bad.name); });
    for (const std::string& part : bad.parts) EXPECT_NE(message.find(part), std::string::npos) << bad.name << ": " << message;
  }
  // A binary file of our own writer, its label array cut in half.
  const auto whole = folder / "whole.vtk";
  write_surface(labelled_sphere_with_hole(), whole);
  const SurfaceMesh read_back = read_surface(whole);
  EXPECT_EQ(read_back.triangle_count(), labelled_sphere_with_hole().triangle_count());
  std::string bytes = testing::read_text_file(whole);
  const std::size_t labels = bytes.find("ModelFaceID");
  ASSERT_NE(labels, std::string::npos);
  bytes.resize(labels + 40);
  write_text_file(folder / "cut.vtk", bytes);
  const std::string message = error_message([&] { read_surface(folder / "cut.vtk"); });
  EXPECT_NE(message.find("cut.vtk"), std::string::npos) << message;
  EXPECT_NE(message.find("ModelFaceID"), std::string::npos) << message;
}

// A header's count is checked against the bytes that follow before anything is allocated: a PLY
// claiming 300 million vertices in 200 bytes made the reader take 7 GB and 16 s before it failed.
TEST(SurfaceIo, HeaderCountsTheFileCannotHoldAreRefusedAtOnce) {
  TemporaryDirectory folder;
  const struct {
    const char* name;
    std::string text;
  } cases[] = {
      {"huge.ply", "ply\nformat ascii 1.0\nelement vertex 300000000\nproperty float x\nproperty float y\nproperty float z\n"
                   "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n"},
      {"huge_binary.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nelement face 4000000000\nproperty list uchar int vertex_indices\nend_header\n" +
                              std::string(36, '\0')},
      {"huge.off", "OFF\n4000000000 2000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
      {"huge.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n4000000000\n0 0 0 0\n1 0 0 0\n0 1 0 0\nEnd\n"},
  };
  for (const auto& bad : cases) {
    write_text_file(folder / bad.name, bad.text);
    const std::string message = error_message([&] { read_surface(folder / bad.name); });
    EXPECT_NE(message.find(bad.name), std::string::npos) << message;
    EXPECT_NE(message.find("the header claims"), std::string::npos) << bad.name << ": " << message;
  }
}

TEST(SurfaceIo, CorruptVtpFailsWithoutPrinting) {
  TemporaryDirectory folder;
  const auto path = folder / "cut.vtp";
  write_surface(labelled_sphere_with_hole(), path);
  std::string bytes = testing::read_text_file(path);
  bytes.resize(bytes.size() / 2);
  write_text_file(path, bytes);
  ::testing::internal::CaptureStderr();
  const std::string message = error_message([&] { read_surface(path); });
  const std::string printed = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(message.find("cut.vtp"), std::string::npos) << message;
  EXPECT_EQ(printed, "") << "VTK's messages must end up in the Error, not on stderr";
}

// ----- STL ---------------------------------------------------------------------------------

std::string ascii_stl_of(const SurfaceMesh& mesh, const std::string& solid) {
  std::string text = "solid " + solid + "\n";
  for (const FlatTriangle& triangle : flatten(mesh)) {
    text += "  facet normal 0 0 0\n    outer loop\n";
    for (const Vector3& p : triangle.corners) {
      text += "      vertex " + std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + "\n";
    }
    text += "    endloop\n  endfacet\n";
  }
  return text + "endsolid " + solid + "\n";
}

TEST(StlIo, AsciiCubeMergesDuplicatedVertices) {
  TemporaryDirectory folder;
  const auto path = folder / "cube.stl";
  write_text_file(path, ascii_stl_of(testing::make_cube(2.0), "cube"));
  const SurfaceMesh mesh = read_surface(path);
  EXPECT_EQ(mesh.vertex_count(), 8u);  // 36 corners welded
  EXPECT_EQ(mesh.triangle_count(), 12u);
  EXPECT_EQ(mesh.validate(), "");
}

TEST(StlIo, UnparsableNormalsAreIgnored) {
  TemporaryDirectory folder;
  const auto path = folder / "nan.stl";
  std::string text = ascii_stl_of(testing::make_tetrahedron(), "t");
  for (std::size_t at = text.find("normal 0 0 0"); at != std::string::npos; at = text.find("normal 0 0 0")) {
    text.replace(at, 12, "normal 1.#QNAN -nan nan");
  }
  write_text_file(path, text);
  EXPECT_EQ(read_surface(path).triangle_count(), 4u);
}

TEST(StlIo, MalformedAsciiVertexGivesLineNumber) {
  TemporaryDirectory folder;
  const auto path = folder / "bad.stl";
  write_text_file(path, "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0,5 0\n");
  const std::string message = error_message([&] { read_surface(path); });
  EXPECT_NE(message.find("bad.stl"), std::string::npos) << message;
  EXPECT_NE(message.find("line 5"), std::string::npos) << message;
}

TEST(StlIo, MultipleSolidsBecomeLabels) {
  TemporaryDirectory folder;
  const auto path = folder / "two.stl";
  SurfaceMesh far_cube = testing::make_cube();
  for (std::uint32_t v = 0; v < far_cube.vertex_slot_count(); ++v) {
    far_cube.set_position(VertexId(v), far_cube.position(VertexId(v)) + Vector3{5, 0, 0});
  }
  write_text_file(path, ascii_stl_of(testing::make_cube(), "wall") + ascii_stl_of(far_cube, "inlet"));
  const SurfaceMesh mesh = read_surface(path);
  ASSERT_EQ(mesh.triangle_count(), 24u);
  EXPECT_EQ(mesh.vertex_count(), 16u);
  EXPECT_EQ(mesh.label(TriangleId(0)), 0);
  EXPECT_EQ(mesh.label(TriangleId(23)), 1);
}

TEST(StlIo, MergeToleranceWeldsNearbyVertices) {
  TemporaryDirectory folder;
  const auto path = folder / "jittered.stl";
  // Every corner of the cube is written with a different tiny offset (< 1e-4), as tools that
  // round independently per facet do.
  std::string text = "solid jitter\n";
  int counter = 0;
  for (const FlatTriangle& triangle : flatten(testing::make_cube())) {
    text += "facet normal 0 0 0\nouter loop\n";
    for (const Vector3& p : triangle.corners) {
      const double jitter = 1e-5 * ((counter++ % 7) - 3);
      text += "vertex " + std::to_string(p.x + jitter) + " " + std::to_string(p.y - jitter) + " " +
              std::to_string(p.z + jitter) + "\n";
    }
    text += "endloop\nendfacet\n";
  }
  write_text_file(path, text + "endsolid\n");
  EXPECT_GT(read_surface(path).vertex_count(), 8u);  // exact merging keeps the jittered copies apart
  const SurfaceMesh mesh = read_surface(path, {.label_array = "", .merge_tolerance = 1e-3});
  EXPECT_EQ(mesh.vertex_count(), 8u);
  EXPECT_EQ(mesh.triangle_count(), 12u);
}

TEST(StlIo, TruncatedBinaryNamesFileAndByteCounts) {
  TemporaryDirectory folder;
  const auto good = folder / "cube.stl";
  write_surface(testing::make_cube(), good);
  std::string bytes = testing::read_text_file(good);
  ASSERT_EQ(bytes.size(), 84u + 12u * 50u);
  bytes.resize(bytes.size() - 30);
  const auto truncated = folder / "truncated.stl";
  write_text_file(truncated, bytes);
  const std::string message = error_message([&] { read_surface(truncated); });
  EXPECT_NE(message.find("truncated.stl"), std::string::npos) << message;
  EXPECT_NE(message.find("684"), std::string::npos) << message;  // expected bytes
  EXPECT_NE(message.find("654"), std::string::npos) << message;  // actual bytes
}

// A count smaller than the data read as a smaller, open mesh without a word (a probe's
// tetrahedron with a count of 2 of its 4 triangles, in STL, OFF and PLY). Zero padding after the
// announced triangles, which some exporters write, still reads.
TEST(SurfaceIo, CountsSmallerThanTheDataAreRefused) {
  TemporaryDirectory folder;
  const auto cube = folder / "cube.stl";
  write_surface(testing::make_cube(), cube);
  std::string bytes = testing::read_text_file(cube);
  const std::uint32_t ten = 10;
  std::memcpy(bytes.data() + 80, &ten, 4);
  write_text_file(folder / "short_count.stl", bytes);
  std::string message = error_message([&] { read_surface(folder / "short_count.stl"); });
  EXPECT_NE(message.find("short_count.stl"), std::string::npos) << message;
  EXPECT_NE(message.find("announces 10 triangles"), std::string::npos) << message;
  EXPECT_NE(message.find("room for 12"), std::string::npos) << message;
  write_text_file(folder / "padded.stl", testing::read_text_file(cube) + std::string(16, '\0'));
  EXPECT_EQ(read_surface(folder / "padded.stl").triangle_count(), 12u);

  write_text_file(folder / "tetra.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n# end\n");
  message = error_message([&] { read_surface(folder / "tetra.off"); });
  EXPECT_NE(message.find("tetra.off"), std::string::npos) << message;
  EXPECT_NE(message.find("line 9"), std::string::npos) << message;  // the third face
  write_text_file(folder / "whole.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n# end\n\n");
  EXPECT_EQ(read_surface(folder / "whole.off").triangle_count(), 4u);

  const std::string ply_header = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                                 "element face COUNT\nproperty list uchar int vertex_indices\nend_header\n"
                                 "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  std::string ply = ply_header;
  ply.replace(ply.find("COUNT"), 5, "2");
  write_text_file(folder / "tetra.ply", ply);
  message = error_message([&] { read_surface(folder / "tetra.ply"); });
  EXPECT_NE(message.find("tetra.ply"), std::string::npos) << message;
  EXPECT_NE(message.find("line 16"), std::string::npos) << message;
  ply = ply_header;
  ply.replace(ply.find("COUNT"), 5, "4");
  write_text_file(folder / "whole.ply", ply + "\n\n");
  EXPECT_EQ(read_surface(folder / "whole.ply").triangle_count(), 4u);
  // Binary: our own writer's file, and the same with a face record more than its count says.
  write_surface(testing::make_cube(), folder / "cube.ply");
  std::string binary = testing::read_text_file(folder / "cube.ply");
  const std::size_t count_at = binary.find("element face 12");
  ASSERT_NE(count_at, std::string::npos);
  binary.replace(count_at, 15, "element face 11");
  write_text_file(folder / "short_count.ply", binary);
  message = error_message([&] { read_surface(folder / "short_count.ply"); });
  EXPECT_NE(message.find("short_count.ply"), std::string::npos) << message;
  EXPECT_NE(message.find("bytes from byte"), std::string::npos) << message;
}

TEST(StlIo, BinaryHeaderStartingWithSolidIsStillBinary) {
  TemporaryDirectory folder;
  const auto path = folder / "cube.stl";
  write_surface(testing::make_cube(), path);
  std::string bytes = testing::read_text_file(path);
  std::memcpy(bytes.data(), "solid exported by a careless tool", 33);
  write_text_file(path, bytes);
  EXPECT_EQ(read_surface(path).vertex_count(), 8u);
}

// ----- OBJ ---------------------------------------------------------------------------------

TEST(ObjIo, SlashFormsNegativeIndicesAndPolygons) {
  TemporaryDirectory folder;
  const auto path = folder / "square.obj";
  write_text_file(path,
                  "# a square pyramid without its base\nmtllib x.mtl\no pyramid\n"
                  "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\nvt 0 0\nvn 0 0 1\n"
                  "g sides\nusemtl red\n"
                  "f 1/1/1 2/1/1 5/1/1\nf 2//1 3//1 5//1\nf -3 -2 -1\nf 4/1 1/1 5/1\n"
                  "g base\nf 1 4 3 2\n");
  const SurfaceMesh mesh = read_surface(path);
  EXPECT_EQ(mesh.vertex_count(), 5u);
  EXPECT_EQ(mesh.triangle_count(), 6u);  // 4 sides + the quad base fanned into 2
  EXPECT_EQ(mesh.validate(), "");
  const auto v = mesh.triangle(TriangleId(2));
  EXPECT_EQ(mesh.position(VertexId(v[0])), (Vector3{1, 1, 0}));
  EXPECT_EQ(mesh.position(VertexId(v[2])), (Vector3{0.5, 0.5, 1}));
}

TEST(ObjIo, MalformedNumberGivesLineNumber) {
  TemporaryDirectory folder;
  const auto path = folder / "bad.obj";
  write_text_file(path, "v 0 0 0\nv 1 0 0\n\n# comment\nv 0 1x 0\nf 1 2 3\n");
  const std::string message = error_message([&] { read_surface(path); });
  EXPECT_NE(message.find("bad.obj"), std::string::npos) << message;
  EXPECT_NE(message.find("line 5"), std::string::npos) << message;
  EXPECT_NE(message.find("1x"), std::string::npos) << message;
}

TEST(ObjIo, FaceIndexOutOfRangeNamesTheFace) {
  TemporaryDirectory folder;
  const auto path = folder / "range.obj";
  write_text_file(path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n");
  const std::string message = error_message([&] { read_surface(path); });
  EXPECT_NE(message.find("face 1"), std::string::npos) << message;
  EXPECT_NE(message.find("line 5"), std::string::npos) << message;
  EXPECT_NE(message.find("vertex 9"), std::string::npos) << message;
}

// ----- PLY ---------------------------------------------------------------------------------

template <class T>
void append_big_endian(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  for (std::size_t i = 0; i < sizeof(T); ++i) out += bytes[sizeof(T) - 1 - i];  // host is little-endian
}

TEST(PlyIo, BinaryBigEndianWithExtraPropertiesAndLabels) {
  TemporaryDirectory folder;
  const auto path = folder / "big.ply";
  const SurfaceMesh tetrahedron = testing::make_tetrahedron();
  std::string bytes =
      "ply\nformat binary_big_endian 1.0\ncomment hand-written\nelement vertex 4\n"
      "property float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty double confidence\n"
      "element face 4\nproperty int16 face_id\nproperty list uint8 uint32 vertex_indices\nproperty list uchar float texcoord\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  for (std::uint32_t v = 0; v < 4; ++v) {
    const Vector3& p = tetrahedron.position(VertexId(v));
    append_big_endian<float>(bytes, static_cast<float>(p.x) + 0.25f);
    append_big_endian<float>(bytes, static_cast<float>(p.y));
    append_big_endian<float>(bytes, static_cast<float>(p.z));
    append_big_endian<std::uint8_t>(bytes, 200);
    append_big_endian<double>(bytes, 0.5);
  }
  for (std::uint32_t t = 0; t < 4; ++t) {
    append_big_endian<std::int16_t>(bytes, static_cast<std::int16_t>(-3 + static_cast<int>(t)));
    append_big_endian<std::uint8_t>(bytes, 3);
    for (std::uint32_t v : tetrahedron.triangle(TriangleId(t))) append_big_endian<std::uint32_t>(bytes, v);
    append_big_endian<std::uint8_t>(bytes, 2);
    append_big_endian<float>(bytes, 0.1f);
    append_big_endian<float>(bytes, 0.2f);
  }
  append_big_endian<std::int32_t>(bytes, 0);
  append_big_endian<std::int32_t>(bytes, 1);
  write_text_file(path, bytes);
  const SurfaceMesh mesh = read_surface(path);
  ASSERT_EQ(mesh.triangle_count(), 4u);
  ASSERT_EQ(mesh.vertex_count(), 4u);
  EXPECT_EQ(mesh.validate(), "");
  for (std::uint32_t t = 0; t < 4; ++t) {
    EXPECT_EQ(mesh.label(TriangleId(t)), -3 + static_cast<int>(t));
    EXPECT_EQ(mesh.triangle(TriangleId(t)), tetrahedron.triangle(TriangleId(t)));
  }
  EXPECT_EQ(mesh.position(VertexId(1)), (Vector3{1.25, 0, 0}));

  // Cut inside the face records: the error names the file, the face and the byte counts.
  bytes.resize(bytes.size() - 30);
  write_text_file(path, bytes);
  const std::string message = error_message([&] { read_surface(path); });
  EXPECT_NE(message.find("big.ply"), std::string::npos) << message;
  EXPECT_NE(message.find("truncated"), std::string::npos) << message;
  EXPECT_NE(message.find("face 3"), std::string::npos) << message;
  EXPECT_NE(message.find(std::to_string(bytes.size())), std::string::npos) << message;
}

TEST(PlyIo, TruncatedVertexBlockReportsByteCounts) {
  TemporaryDirectory folder;
  const auto path = folder / "cut.ply";
  write_surface(testing::make_cube(), path);
  std::string bytes = testing::read_text_file(path);
  const std::size_t header = bytes.find("end_header\n") + 11;
  bytes.resize(header + 100);  // 8 vertices of 24 bytes need 192
  write_text_file(path, bytes);
  const std::string message = error_message([&] { read_surface(path); });
  EXPECT_NE(message.find("cut.ply"), std::string::npos) << message;
  EXPECT_NE(message.find("192"), std::string::npos) << message;
  EXPECT_NE(message.find("100"), std::string::npos) << message;
}

TEST(PlyIo, AsciiQuadsAndHeaderErrors) {
  TemporaryDirectory folder;
  const auto path = folder / "quad.ply";
  write_text_file(path,
                  "ply\r\nformat ascii 1.0\r\nelement vertex 4\r\nproperty double x\r\nproperty double y\r\n"
                  "property double z\r\nproperty float intensity\r\nelement face 1\r\n"
                  "property list uchar int vertex_indices\r\nproperty int label\r\nend_header\r\n"
                  "0 0 0 1\r\n1 0 0 1\r\n1 1 0 1\r\n0 1 0 1\r\n4 0 1 2 3 5\r\n");
  const SurfaceMesh mesh = read_surface(path);
  EXPECT_EQ(mesh.triangle_count(), 2u);
  EXPECT_EQ(mesh.label(TriangleId(1)), 5);

  write_text_file(path, "ply\nformat ascii 1.0\nelement vertex 1\nproperty quaternion x\nend_header\n");
  std::string message = error_message([&] { read_surface(path); });
  EXPECT_NE(message.find("quad.ply"), std::string::npos) << message;
  EXPECT_NE(message.find("line 4"), std::string::npos) << message;
  EXPECT_NE(message.find("quaternion"), std::string::npos) << message;

  write_text_file(path, "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                        "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  message = error_message([&] { read_surface(path); });
  EXPECT_NE(message.find("face 0"), std::string::npos) << message;
  EXPECT_NE(message.find("vertex 3"), std::string::npos) << message;
}

// ----- OFF and Medit --------------------------------------------------------------------------

TEST(OffIo, ColouredOffWithComments) {
  TemporaryDirectory folder;
  const auto path = folder / "tetra.off";
  write_text_file(path,
                  "COFF\n# four vertices\n4 4 6\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n"
                  "0 0 1 9 9 9 255\n3 0 2 1 1 0 0\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const SurfaceMesh mesh = read_surface(path);
  EXPECT_EQ(mesh.triangle_count(), 4u);
  EXPECT_EQ(mesh.validate(), "");
  EXPECT_EQ(mesh.position(VertexId(3)), (Vector3{0, 0, 1}));
}

TEST(MeditIo, IgnoresEdgesCornersRidgesAndReadsRefs) {
  TemporaryDirectory folder;
  const auto path = folder / "tetra.mesh";
  write_text_file(path,
                  "MeshVersionFormatted 2\nDimension\n3\n# comment\nVertices\n4\n0 0 0 1\n1 0 0 1\n0 1 0 1\n"
                  "0 0 1 1\nEdges\n2\n1 2 5\n2 3 5\nCorners\n1\n1\nRidges\n1\n2\nTriangles\n4\n1 3 2 10\n"
                  "1 2 4 11\n1 4 3 12\n2 3 4 13\nRequiredVertices 1 1\nEnd\n");
  const SurfaceMesh mesh = read_surface(path);
  ASSERT_EQ(mesh.triangle_count(), 4u);
  EXPECT_EQ(mesh.label(TriangleId(0)), 10);
  EXPECT_EQ(mesh.label(TriangleId(3)), 13);
  EXPECT_EQ(mesh.validate(), "");
}

TEST(MeditIo, WritesVersionDimensionAndZeroVertexRefs) {
  TemporaryDirectory folder;
  const auto path = folder / "cube.mesh";
  write_surface(testing::make_cube(), path);
  const std::string text = testing::read_text_file(path);
  EXPECT_EQ(text.rfind("MeshVersionFormatted 2\n", 0), 0u);
  EXPECT_NE(text.find("Dimension 3\n"), std::string::npos);
  EXPECT_NE(text.find("Vertices\n8\n0 0 0 0\n"), std::string::npos);
  EXPECT_NE(text.find("Triangles\n12\n1 3 4 1\n"), std::string::npos);
}

// ----- errors common to all formats -----------------------------------------------------------

TEST(SurfaceIo, MissingFileAndUnknownExtension) {
  TemporaryDirectory folder;
  std::string message = error_message([&] { read_surface(folder / "absent.stl"); });
  EXPECT_NE(message.find("absent.stl"), std::string::npos) << message;
  EXPECT_NE(message.find("not found"), std::string::npos) << message;

  write_text_file(folder / "shape.xyz", "1 2 3\n");
  message = error_message([&] { read_surface(folder / "shape.xyz"); });
  EXPECT_NE(message.find("shape.xyz"), std::string::npos) << message;
  EXPECT_NE(message.find(".xyz"), std::string::npos) << message;
  for (const std::string& extension : supported_surface_extensions()) {
    EXPECT_NE(message.find(extension), std::string::npos) << extension;
  }
  message = error_message([&] { write_surface(testing::make_cube(), folder / "out.xyz"); });
  EXPECT_NE(message.find(".ply"), std::string::npos) << message;
  EXPECT_FALSE(std::filesystem::exists(folder / "out.xyz"));
}

TEST(SurfaceIo, EmptyMeshIsAnError) {
  TemporaryDirectory folder;
  write_text_file(folder / "empty.obj", "# nothing\nv 0 0 0\n");
  const std::string message = error_message([&] { read_surface(folder / "empty.obj"); });
  EXPECT_NE(message.find("empty.obj"), std::string::npos) << message;
  EXPECT_NE(message.find("no triangles"), std::string::npos) << message;
  EXPECT_NE(error_message([&] { write_surface(SurfaceMesh(), folder / "empty.ply"); }), "");
  EXPECT_FALSE(std::filesystem::exists(folder / "empty.ply"));
}

TEST(SurfaceIo, NonManifoldInputNamesTheFile) {
  TemporaryDirectory folder;
  const auto path = folder / "fin.obj";
  // Three triangles on one edge.
  write_text_file(path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  const std::string message = error_message([&] { read_surface(path); });
  EXPECT_NE(message.find("fin.obj"), std::string::npos) << message;
}

// ----- real data ----------------------------------------------------------------------------

struct RealSurface {
  std::string file;
  std::uint32_t vertices;
  std::uint32_t triangles;
};

class RealSurfaces : public ::testing::TestWithParam<RealSurface> {};

TEST_P(RealSurfaces, ReadWithExpectedCounts) {
  const auto path = testing::shared_data("surfaces/" + GetParam().file);
  if (path.empty()) GTEST_SKIP() << "shared data surfaces/" << GetParam().file << " is absent";
  const SurfaceMesh mesh = read_surface(path);
  EXPECT_EQ(mesh.vertex_count(), GetParam().vertices);
  EXPECT_EQ(mesh.triangle_count(), GetParam().triangles);
  EXPECT_EQ(mesh.validate(), "");
}

INSTANTIATE_TEST_SUITE_P(SharedData, RealSurfaces,
                         ::testing::Values(RealSurface{"vampy_lasc2013_b003_left_atrium.vtp", 10516, 20576},
                                           RealSurface{"jigsaw_femur.stl", 3954, 7904},
                                           RealSurface{"jigsaw_hip.stl", 8107, 16218},
                                           RealSurface{"vtkdata_footbones.ply", 2154, 4204},
                                           RealSurface{"stanford_bunny_zipper.ply", 34834, 69451},
                                           RealSurface{"nefertiti.obj", 49971, 99938}),
                         [](const auto& info) {
                           std::string name = info.param.file.substr(0, info.param.file.find('.'));
                           return name;
                         });

TEST(RealSurfaces, BunnyDropsItsUnusedVertices) {
  const auto path = testing::shared_data("surfaces/stanford_bunny_zipper.ply");
  if (path.empty()) GTEST_SKIP() << "shared data is absent";
  EXPECT_EQ(read_surface(path).dropped_vertex_count(), 35947u - 34834u);
}

TEST(RealSurfaces, NefertitiSurvivesEveryFormat) {
  const auto path = testing::shared_data("surfaces/nefertiti.obj");
  if (path.empty()) GTEST_SKIP() << "shared data is absent";
  const SurfaceMesh original = read_surface(path);
  TemporaryDirectory folder;
  for (const std::string& extension : supported_surface_extensions()) {
    write_surface(original, folder / ("copy" + extension));
    const SurfaceMesh copy = read_surface(folder / ("copy" + extension));
    EXPECT_EQ(copy.vertex_count(), original.vertex_count()) << extension;
    EXPECT_EQ(copy.triangle_count(), original.triangle_count()) << extension;
  }
}

}  // namespace
}  // namespace anatomesh
