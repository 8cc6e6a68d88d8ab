// Files we write, read back by VTK's own readers (not by ours): a PLY, STL or OBJ that only our
// reader accepts would not be done. (meshio 5.0's binary PLY reader assumes each face property
// is stored as one column, not face by face, and misreads any PLY whose faces carry a second
// property, ours among them: meshio is checked on the VTU and .mesh outputs instead.)
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <set>

#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkOBJReader.h>
#include <vtkPLYReader.h>
#include <vtkPolyDataReader.h>
#include <vtkPolyData.h>
#include <vtkSTLReader.h>

#include <string>

#include "anatomesh/mesh_io/surface_io.h"
#include "test_support.h"

namespace anatomesh {
namespace {

template <class Reader>
vtkSmartPointer<vtkPolyData> read_with_vtk(const std::filesystem::path& path) {
  vtkNew<Reader> reader;
  reader->SetFileName(path.string().c_str());
  reader->Update();
  return reader->GetOutput();
}

void expect_same_surface(const SurfaceMesh& ours, vtkPolyData* theirs, bool merged_points) {
  ASSERT_NE(theirs, nullptr);
  EXPECT_EQ(static_cast<std::size_t>(theirs->GetNumberOfPolys()), ours.triangle_count());
  if (merged_points) {
    EXPECT_EQ(static_cast<std::size_t>(theirs->GetNumberOfPoints()), ours.vertex_count());
  }
  // Every corner of every triangle where we put it (single-precision formats round).
  const vtkIdType* ids = nullptr;
  vtkIdType size = 0;
  auto polys = theirs->GetPolys();
  polys->InitTraversal();
  std::uint32_t t = 0;
  while (polys->GetNextCell(size, ids)) {
    ASSERT_EQ(size, 3);
    const auto v = ours.triangle(TriangleId(t));
    for (int k = 0; k < 3; ++k) {
      double p[3];
      theirs->GetPoint(ids[k], p);
      const Vector3 q = ours.position(VertexId(v[k]));
      EXPECT_NEAR(p[0], q.x, 1e-5);
      EXPECT_NEAR(p[1], q.y, 1e-5);
      EXPECT_NEAR(p[2], q.z, 1e-5);
    }
    ++t;
  }
  EXPECT_EQ(t, ours.triangle_count());
}

TEST(ForeignReaders, VtkReadsOurPlyStlAndObj) {
  testing::TemporaryDirectory folder;
  SurfaceMesh cube = testing::make_cube(2.5);
  for (std::uint32_t t = 0; t < cube.triangle_slot_count(); ++t) cube.set_label(TriangleId(t), static_cast<std::int32_t>(1 + t % 3));
  write_surface(cube, folder / "cube.ply");
  write_surface(cube, folder / "cube.stl");
  // OBJ writes a label's triangles together (one group each): labels in runs keep the order.
  SurfaceMesh grouped = cube;
  for (std::uint32_t t = 0; t < grouped.triangle_slot_count(); ++t) grouped.set_label(TriangleId(t), static_cast<std::int32_t>(1 + t / 4));
  write_surface(grouped, folder / "cube.obj");
  expect_same_surface(cube, read_with_vtk<vtkPLYReader>(folder / "cube.ply"), true);
  expect_same_surface(cube, read_with_vtk<vtkSTLReader>(folder / "cube.stl"), true);
  const vtkSmartPointer<vtkPolyData> obj = read_with_vtk<vtkOBJReader>(folder / "cube.obj");
  expect_same_surface(grouped, obj, true);
  // The labels, as groups label_N: VTK numbers the groups by first appearance (GroupIds), so the
  // triangles of one label share a group id and different labels have different ones.
  vtkDataArray* groups = obj->GetCellData()->GetArray("GroupIds");
  ASSERT_NE(groups, nullptr);
  std::map<std::int32_t, double> group_of_label;
  std::set<double> distinct;
  for (std::uint32_t t = 0; t < grouped.triangle_slot_count(); ++t) {
    const double group = groups->GetTuple1(t);
    const auto [entry, fresh] = group_of_label.emplace(grouped.label(TriangleId(t)), group);
    EXPECT_EQ(entry->second, group) << "triangle " << t;
    if (fresh) distinct.insert(group);
  }
  EXPECT_EQ(distinct.size(), 3u);
}

// Legacy .vtk as version 4.2: VTK's legacy reader reads it, and Gmsh 4.8 opens it (it aborted,
// "buffer overflow detected", on VTK 9's default 5.1).
TEST(ForeignReaders, LegacyVtkIsVersionFourTwoForVtkAndGmsh) {
  testing::TemporaryDirectory folder;
  const SurfaceMesh cube = testing::make_cube(2.5);
  write_surface(cube, folder / "cube.vtk");
  EXPECT_EQ(testing::read_text_file(folder / "cube.vtk").rfind("# vtk DataFile Version 4.2", 0), 0u);
  expect_same_surface(cube, read_with_vtk<vtkPolyDataReader>(folder / "cube.vtk"), true);
  if (!std::filesystem::exists("/usr/bin/gmsh")) GTEST_SKIP() << "gmsh is absent (Debian package gmsh)";
  const std::string log = (folder / "gmsh.log").string();
  const int status = std::system(("/usr/bin/gmsh -check '" + (folder / "cube.vtk").string() + "' > '" + log + "' 2>&1").c_str());
  const std::string output = testing::read_text_file(log);
  EXPECT_EQ(status, 0) << output;
  EXPECT_EQ(output.find("Error"), std::string::npos) << output;
}

}  // namespace
}  // namespace anatomesh
