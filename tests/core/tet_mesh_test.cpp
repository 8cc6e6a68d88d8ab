// Tests of TetMesh's invariant checker.
#include <gtest/gtest.h>

#include "anatomesh/core/tet_mesh.h"

namespace anatomesh {
namespace {

TEST(TetMesh, ValidAndInvalid) {
  TetMesh mesh;
  mesh.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.tetrahedra = {{0, 1, 2, 3}};
  mesh.region_labels = {1};
  mesh.boundary_triangles = {{0, 2, 1}};
  mesh.boundary_labels = {4};
  EXPECT_EQ(mesh.validate(), "");
  EXPECT_NEAR(tetrahedron_signed_volume(mesh.points[0], mesh.points[1], mesh.points[2], mesh.points[3]), 1.0 / 6.0, 1e-15);
  mesh.tetrahedra = {{0, 2, 1, 3}};
  EXPECT_NE(mesh.validate().find("non-positive"), std::string::npos);
  mesh.tetrahedra = {{0, 1, 2, 7}};
  EXPECT_NE(mesh.validate().find("references point 7"), std::string::npos);
  mesh.tetrahedra = {{0, 1, 2, 3}};
  mesh.region_labels.clear();
  EXPECT_NE(mesh.validate(), "");
}

}  // namespace
}  // namespace anatomesh
