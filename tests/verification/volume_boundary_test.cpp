// Tests of compare_volume_boundary on hand-made tetrahedral meshes.
#include <gtest/gtest.h>

#include "anatomesh/verification/volume_boundary.h"
#include "test_support.h"

namespace anatomesh {
namespace {

// Two tetrahedra glued along the face (0, 1, 2), which is an interface with label 5.
struct TwoTetrahedra {
  TetMesh volume;
  SurfaceMesh surface;
};

TwoTetrahedra two_tetrahedra() {
  TwoTetrahedra result;
  const std::vector<Vector3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}};
  result.volume.points = points;
  result.volume.tetrahedra = {{0, 1, 2, 3}, {0, 2, 1, 4}};
  result.volume.region_labels = {1, 2};
  result.volume.boundary_triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3},
                                      {0, 1, 4}, {0, 4, 2}, {1, 4, 2}};
  result.volume.boundary_labels = {5, 1, 1, 1, 2, 2, 2};
  // The same triangles in another order and orientation, as a soup.
  for (const auto& p : points) result.surface.add_vertex(p);
  const std::vector<TriangleVertices> triangles{{2, 1, 4}, {1, 2, 3}, {0, 4, 1}, {0, 1, 2},
                                                {3, 1, 0}, {0, 2, 4}, {0, 3, 2}};
  const std::vector<std::int32_t> labels{2, 1, 2, 5, 1, 2, 1};
  for (std::size_t t = 0; t < triangles.size(); ++t) result.surface.add_triangle(triangles[t], labels[t]);
  return result;
}

TEST(VolumeBoundary, MatchingBoundaryIsAccepted) {
  const auto [volume, surface] = two_tetrahedra();
  ASSERT_EQ(volume.validate(), "");
  EXPECT_EQ(compare_volume_boundary(volume, surface), "");
}

TEST(VolumeBoundary, LabelMismatchIsNamed) {
  auto [volume, surface] = two_tetrahedra();
  volume.boundary_labels[3] = 9;
  const std::string message = compare_volume_boundary(volume, surface);
  EXPECT_NE(message.find("label"), std::string::npos) << message;
  EXPECT_NE(message.find("9"), std::string::npos) << message;
}

TEST(VolumeBoundary, MissingHullFaceIsReported) {
  auto [volume, surface] = two_tetrahedra();
  volume.boundary_triangles.erase(volume.boundary_triangles.begin() + 1);
  volume.boundary_labels.erase(volume.boundary_labels.begin() + 1);
  const std::string message = compare_volume_boundary(volume, surface);
  EXPECT_NE(message.find("hull"), std::string::npos) << message;
}

TEST(VolumeBoundary, MissingInterfaceIsReported) {
  auto [volume, surface] = two_tetrahedra();
  volume.boundary_triangles.erase(volume.boundary_triangles.begin());
  volume.boundary_labels.erase(volume.boundary_labels.begin());
  const std::string message = compare_volume_boundary(volume, surface);
  EXPECT_NE(message.find("surface triangle 3"), std::string::npos) << message;
}

TEST(VolumeBoundary, BoundaryTriangleThatIsNoFaceIsReported) {
  auto [volume, surface] = two_tetrahedra();
  volume.boundary_triangles.push_back({1, 3, 4});
  volume.boundary_labels.push_back(1);
  const std::string message = compare_volume_boundary(volume, surface);
  EXPECT_NE(message.find("not a face"), std::string::npos) << message;
}

TEST(VolumeBoundary, MovedPointIsAMismatch) {
  auto [volume, surface] = two_tetrahedra();
  volume.points[3].z = 1.0 + 1e-12;
  const std::string message = compare_volume_boundary(volume, surface);
  EXPECT_NE(message, "");
}

TEST(VolumeBoundary, ExtraSurfaceTriangleIsReported) {
  auto [volume, surface] = two_tetrahedra();
  surface.add_triangle({1, 3, 4}, 1);
  const std::string message = compare_volume_boundary(volume, surface);
  EXPECT_NE(message.find("surface triangle 7"), std::string::npos) << message;
}

}  // namespace
}  // namespace anatomesh
