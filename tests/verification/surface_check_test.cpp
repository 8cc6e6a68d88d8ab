// Tests of check_surface and winding_number on inline meshes with known topology.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "anatomesh/verification/surface_check.h"
#include "anatomesh/verification/winding_number.h"
#include "test_support.h"

namespace anatomesh {
namespace {

using testing::make_cube;
using testing::make_grid;
using testing::make_icosphere;
using testing::make_torus;

// The same surface with every triangle turned around.
SurfaceMesh inverted(const SurfaceMesh& mesh) {
  std::vector<Vector3> positions(mesh.positions().begin(), mesh.positions().end());
  auto triangles = mesh.triangle_list();
  for (auto& t : triangles) std::swap(t[1], t[2]);
  return SurfaceMesh::from_triangles(positions, triangles, {}, "inverted");
}

TEST(SurfaceCheck, CubeIsAClosedOutwardSphere) {
  const auto report = check_surface(make_cube(2.0));
  EXPECT_EQ(report.vertex_count, 8u);
  EXPECT_EQ(report.triangle_count, 12u);
  EXPECT_EQ(report.edge_count, 18u);
  EXPECT_EQ(report.boundary_edge_count, 0u);
  EXPECT_EQ(report.non_manifold_vertex_count, 0u);
  EXPECT_EQ(report.component_count, 1u);
  EXPECT_EQ(report.euler_characteristic, 2);
  EXPECT_EQ(report.genus, 0);
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(report.manifold);
  EXPECT_TRUE(report.consistently_oriented);
  EXPECT_TRUE(report.outward);
  EXPECT_NEAR(report.enclosed_volume_mm3, 8.0, 1e-12);
  EXPECT_NEAR(report.area_mm2, 24.0, 1e-12);
  EXPECT_EQ(report.degenerate_triangle_count, 0u);
  EXPECT_EQ(report.duplicate_triangle_count, 0u);
}

TEST(SurfaceCheck, IcosphereIsAClosedOutwardSphere) {
  const auto mesh = make_icosphere(3, 2.0);
  const auto report = check_surface(mesh);
  EXPECT_EQ(report.triangle_count, 1280u);
  EXPECT_EQ(report.vertex_count, 642u);
  EXPECT_EQ(report.edge_count, 1920u);
  EXPECT_EQ(report.euler_characteristic, 2);
  EXPECT_EQ(report.genus, 0);
  EXPECT_TRUE(report.closed && report.manifold && report.consistently_oriented && report.outward);
  // Inscribed polyhedron: a little less than the ball, (4/3)π·8 = 33.51.
  EXPECT_LT(report.enclosed_volume_mm3, 4.0 / 3.0 * std::numbers::pi * 8.0);
  EXPECT_GT(report.enclosed_volume_mm3, 0.98 * 4.0 / 3.0 * std::numbers::pi * 8.0);
}

TEST(SurfaceCheck, TorusHasGenusOne) {
  const auto report = check_surface(make_torus(24, 12, 3.0, 1.0));
  EXPECT_EQ(report.euler_characteristic, 0);
  EXPECT_EQ(report.genus, 1);
  EXPECT_EQ(report.component_count, 1u);
  EXPECT_TRUE(report.closed && report.manifold && report.consistently_oriented && report.outward);
  // Below 2π²Rr² = 59.2: the 12-gon cross-section keeps 95.5% of the disc's area and the
  // 24-gon path shortens the sweep by another ~1%.
  EXPECT_GT(report.enclosed_volume_mm3, 0.93 * 2.0 * std::numbers::pi * std::numbers::pi * 3.0);
  EXPECT_LT(report.enclosed_volume_mm3, 2.0 * std::numbers::pi * std::numbers::pi * 3.0);
}

TEST(SurfaceCheck, InvertedIcosphereIsNotOutward) {
  const auto report = check_surface(inverted(make_icosphere(2)));
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(report.consistently_oriented);
  EXPECT_FALSE(report.outward);
  EXPECT_LT(report.enclosed_volume_mm3, 0.0);
}

TEST(SurfaceCheck, GridIsOpenWithItsBorderCounted) {
  const auto report = check_surface(make_grid(5, 4));
  EXPECT_FALSE(report.closed);
  EXPECT_FALSE(report.outward);  // no closed component
  EXPECT_EQ(report.boundary_edge_count, 2u * (5 + 4));
  ASSERT_EQ(report.boundary_edge_examples.size(), SurfaceCheckReport::kExampleCount);
  EXPECT_EQ(report.boundary_edge_examples[0], std::make_pair(0u, 1u));  // the first grid edge
  EXPECT_EQ(report.vertex_count, 30u);
  EXPECT_EQ(report.triangle_count, 40u);
  EXPECT_EQ(report.euler_characteristic, 1);  // a disc
  EXPECT_EQ(report.genus, 0);                 // one boundary loop: chi = 2 - 2g - 1
  EXPECT_TRUE(report.manifold);
  EXPECT_EQ(report.enclosed_volume_mm3, 0.0);
}

TEST(SurfaceCheck, TwoSpheresAreTwoComponentsOfGenusZero) {
  const auto first = make_icosphere(1);
  std::vector<Vector3> positions(first.positions().begin(), first.positions().end());
  auto triangles = first.triangle_list();
  const auto offset = static_cast<std::uint32_t>(positions.size());
  for (const auto& p : first.positions()) positions.push_back(p + Vector3{5, 0, 0});
  for (auto t : first.triangle_list()) triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  const auto report = check_surface(SurfaceMesh::from_triangles(positions, triangles));
  EXPECT_EQ(report.component_count, 2u);
  EXPECT_EQ(report.euler_characteristic, 4);
  EXPECT_EQ(report.genus, 0);
  EXPECT_TRUE(report.outward);
  EXPECT_NEAR(report.enclosed_volume_mm3, 2.0 * check_surface(first).enclosed_volume_mm3, 1e-12);
}

TEST(SurfaceCheck, PinchedVertexIsNonManifold) {
  // Two tetrahedra sharing only vertex 0.
  std::vector<Vector3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  std::vector<TriangleVertices> triangles{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3},
                                          {0, 5, 4}, {0, 4, 6}, {0, 6, 5}, {4, 5, 6}};
  const auto report = check_surface(SurfaceMesh::from_triangles(points, triangles));
  EXPECT_EQ(report.non_manifold_vertex_count, 1u);
  EXPECT_EQ(report.non_manifold_vertex_examples, std::vector<std::uint32_t>({0}));
  EXPECT_EQ(report.non_manifold_edge_count, 0u);
  EXPECT_FALSE(report.manifold);
  EXPECT_EQ(report.genus, -1);
  EXPECT_TRUE(report.closed);
  EXPECT_EQ(report.component_count, 2u);
}

TEST(SurfaceCheck, NonManifoldEdgeFromLowLevelEditing) {
  // Three triangles on one edge cannot come from from_triangles; build them directly.
  SurfaceMesh mesh;
  for (const Vector3& p : {Vector3{0, 0, 0}, Vector3{1, 0, 0}, Vector3{0, 1, 0}, Vector3{0, -1, 0}, Vector3{0, 0, 1}}) {
    mesh.add_vertex(p);
  }
  mesh.add_triangle({0, 1, 2}, 0);
  mesh.add_triangle({1, 0, 3}, 0);
  mesh.add_triangle({0, 1, 4}, 0);
  const auto report = check_surface(mesh);
  EXPECT_EQ(report.triangle_count, 3u);
  EXPECT_EQ(report.non_manifold_edge_count, 1u);
  EXPECT_EQ(report.non_manifold_vertex_count, 2u);
  EXPECT_EQ(report.non_manifold_edge_examples, (std::vector<std::pair<std::uint32_t, std::uint32_t>>{{0, 1}}));
  EXPECT_EQ(report.non_manifold_vertex_examples, std::vector<std::uint32_t>({0, 1}));
  EXPECT_EQ(report.boundary_edge_count, 6u);
  EXPECT_FALSE(report.manifold);
}

TEST(SurfaceCheck, InconsistentOrientationIsReported) {
  SurfaceMesh mesh;
  for (const Vector3& p : {Vector3{0, 0, 0}, Vector3{1, 0, 0}, Vector3{0, 1, 0}, Vector3{1, 1, 0}}) mesh.add_vertex(p);
  mesh.add_triangle({0, 1, 2}, 0);
  mesh.add_triangle({1, 2, 3}, 0);  // crosses edge 1-2 in the same direction as the first
  const auto report = check_surface(mesh);
  EXPECT_FALSE(report.consistently_oriented);
  EXPECT_EQ(report.genus, -1);
}

TEST(SurfaceCheck, DuplicateAndDegenerateTrianglesAreCounted) {
  SurfaceMesh mesh;
  for (const Vector3& p : {Vector3{0, 0, 0}, Vector3{1, 0, 0}, Vector3{0, 1, 0}, Vector3{2, 0, 0}}) mesh.add_vertex(p);
  mesh.add_triangle({0, 1, 2}, 0);
  mesh.add_triangle({0, 2, 1}, 0);  // the same vertices, other orientation
  mesh.add_triangle({2, 1, 0}, 0);  // and once more
  mesh.add_triangle({0, 1, 3}, 0);  // exactly collinear corners
  mesh.add_triangle({0, 0, 2}, 0);  // repeated vertex
  const auto report = check_surface(mesh);
  EXPECT_EQ(report.duplicate_triangle_count, 2u);
  EXPECT_EQ(report.degenerate_triangle_count, 2u);
  EXPECT_EQ(report.duplicate_triangle_examples, std::vector<std::uint32_t>({1, 2}));
  EXPECT_EQ(report.degenerate_triangle_examples, std::vector<std::uint32_t>({3, 4}));
}

TEST(SurfaceCheck, NearlyCollinearTriangleIsNotDegenerate) {
  // One ulp off the line: the exact predicate must see it.
  SurfaceMesh mesh;
  for (const Vector3& p : {Vector3{0, 0, 0}, Vector3{1, 0, 0}, Vector3{2, std::nextafter(0.0, 1.0), 0}}) {
    mesh.add_vertex(p);
  }
  mesh.add_triangle({0, 1, 2}, 0);
  EXPECT_EQ(check_surface(mesh).degenerate_triangle_count, 0u);
}

TEST(SurfaceCheck, DeletedTrianglesAreIgnored) {
  auto mesh = make_cube();
  mesh.delete_triangle(TriangleId(0));
  const auto report = check_surface(mesh);
  EXPECT_EQ(report.triangle_count, 11u);
  EXPECT_EQ(report.boundary_edge_count, 3u);
  EXPECT_FALSE(report.closed);
}

TEST(WindingNumber, InsideOutsideAndNested) {
  const auto sphere = make_icosphere(3);
  EXPECT_NEAR(winding_number(sphere, {0.1, 0.2, -0.1}), 1.0, 1e-9);
  EXPECT_NEAR(winding_number(sphere, {1.5, 0.0, 0.0}), 0.0, 1e-9);
  EXPECT_NEAR(winding_number(inverted(sphere), {0.0, 0.0, 0.0}), -1.0, 1e-9);
  const auto grid = make_grid(4, 4);
  // Just above a 4x4 square (normal +z, towards the point) the solid angle is nearly a
  // hemisphere, seen from the side the normals point to: negative.
  EXPECT_NEAR(winding_number(grid, {2.3, 1.7, 1e-6}), -0.5, 1e-5);
}

}  // namespace
}  // namespace anatomesh
