// Tests of find_self_intersections: crossing spheres, touching neighbours, coplanar overlaps.
#include <gtest/gtest.h>

#include <algorithm>

#include "anatomesh/verification/self_intersection.h"
#include "test_support.h"

namespace anatomesh {
namespace {

using testing::make_cube;
using testing::make_icosphere;
using testing::make_torus;

// Two copies of an icosphere, the second shifted by `offset`.
SurfaceMesh two_spheres(int subdivisions, const Vector3& offset) {
  const auto sphere = make_icosphere(subdivisions);
  std::vector<Vector3> positions(sphere.positions().begin(), sphere.positions().end());
  auto triangles = sphere.triangle_list();
  const auto shift = static_cast<std::uint32_t>(positions.size());
  for (const auto& p : sphere.positions()) positions.push_back(p + offset);
  for (auto t : sphere.triangle_list()) triangles.push_back({t[0] + shift, t[1] + shift, t[2] + shift});
  return SurfaceMesh::from_triangles(positions, triangles, {}, "two spheres");
}

SurfaceMesh soup(const std::vector<Vector3>& points, const std::vector<TriangleVertices>& triangles) {
  SurfaceMesh mesh;
  for (const auto& p : points) mesh.add_vertex(p);
  for (const auto& t : triangles) mesh.add_triangle(t, 0);
  return mesh;
}

TEST(SelfIntersection, ClosedTestSurfacesHaveNone) {
  EXPECT_EQ(find_self_intersections(make_cube()).intersecting_pair_count, 0u);
  EXPECT_EQ(find_self_intersections(make_icosphere(4)).intersecting_pair_count, 0u);
  EXPECT_EQ(find_self_intersections(make_torus(32, 16, 2.0, 0.5)).intersecting_pair_count, 0u);
}

TEST(SelfIntersection, CrossingSpheresAreFound) {
  const auto mesh = two_spheres(3, {1.0, 0.3, 0.1});
  const std::uint32_t per_sphere = mesh.triangle_count() / 2;
  const auto report = find_self_intersections(mesh, 10);
  // The circle where the unit spheres cross has radius ~0.85; a few dozen triangles of
  // each sphere (edge ~0.08) lie on it.
  EXPECT_GT(report.intersecting_pair_count, 50u);
  ASSERT_EQ(report.pairs.size(), 10u);
  for (const auto& [first, second] : report.pairs) {
    EXPECT_LT(first, second);
    EXPECT_LT(first, per_sphere);  // one triangle from each sphere
    EXPECT_GE(second, per_sphere);
  }
  EXPECT_TRUE(std::is_sorted(report.pairs.begin(), report.pairs.end()));
  // Deterministic: the same answer again.
  const auto again = find_self_intersections(mesh, 10);
  EXPECT_EQ(again.intersecting_pair_count, report.intersecting_pair_count);
  EXPECT_EQ(again.pairs, report.pairs);
}

TEST(SelfIntersection, CountDoesNotDependOnTriangleOrder) {
  // The same crossing spheres with the triangles listed backwards: a different hierarchy,
  // the same pairs (renumbered).
  const auto mesh = two_spheres(3, {0.7, -0.4, 0.2});
  std::vector<Vector3> positions(mesh.positions().begin(), mesh.positions().end());
  auto triangles = mesh.triangle_list();
  std::reverse(triangles.begin(), triangles.end());
  const auto reversed = SurfaceMesh::from_triangles(positions, triangles);
  const auto forward_report = find_self_intersections(mesh, 1000000);
  const auto reversed_report = find_self_intersections(reversed, 1000000);
  ASSERT_GT(forward_report.intersecting_pair_count, 0u);
  EXPECT_EQ(reversed_report.intersecting_pair_count, forward_report.intersecting_pair_count);
  const std::uint32_t last = mesh.triangle_count() - 1;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> renumbered;
  for (const auto& [a, b] : reversed_report.pairs) renumbered.emplace_back(last - b, last - a);
  std::sort(renumbered.begin(), renumbered.end());
  EXPECT_EQ(renumbered, forward_report.pairs);
}

TEST(SelfIntersection, SeparateSpheresDoNotCross) {
  EXPECT_EQ(find_self_intersections(two_spheres(2, {2.5, 0.0, 0.0})).intersecting_pair_count, 0u);
}

TEST(SelfIntersection, TrianglesSharingAnEdgeDoNotIntersect) {
  // A fold and a flat pair, both with the third vertices on opposite sides of the edge.
  const std::vector<Vector3> points{{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0.5}, {0.5, -1, 0}};
  EXPECT_EQ(find_self_intersections(soup(points, {{0, 1, 2}, {1, 0, 3}})).intersecting_pair_count, 0u);
  EXPECT_EQ(find_self_intersections(soup(points, {{0, 1, 2}, {1, 0, 4}})).intersecting_pair_count, 0u);
  // A fold so sharp it nearly closes, still only the shared edge in common.
  const std::vector<Vector3> sharp{{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, 1, 1e-12}};
  EXPECT_EQ(find_self_intersections(soup(sharp, {{0, 1, 2}, {1, 0, 3}})).intersecting_pair_count, 0u);
}

TEST(SelfIntersection, CoplanarTrianglesOverlappingBeyondASharedEdgeIntersect) {
  const std::vector<Vector3> points{{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.2, 0.5, 0}};
  const auto report = find_self_intersections(soup(points, {{0, 1, 2}, {1, 0, 3}}));
  EXPECT_EQ(report.intersecting_pair_count, 1u);
  ASSERT_EQ(report.pairs.size(), 1u);
  EXPECT_EQ(report.pairs[0], std::make_pair(0u, 1u));
}

TEST(SelfIntersection, TrianglesSharingAVertexDoNotIntersect) {
  const std::vector<Vector3> points{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}, {-1, 0, 1}};
  // Coplanar wedges on opposite sides, and a wedge out of the plane.
  EXPECT_EQ(find_self_intersections(soup(points, {{0, 1, 2}, {0, 3, 4}})).intersecting_pair_count, 0u);
  EXPECT_EQ(find_self_intersections(soup(points, {{0, 1, 2}, {0, 3, 5}})).intersecting_pair_count, 0u);
}

TEST(SelfIntersection, TrianglesSharingAVertexThatCrossAreFound) {
  // (0, 3, 4) pierces (0, 1, 2) away from the shared vertex 0.
  const std::vector<Vector3> crossing{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {1, 1, -1}, {1, 1, 1}};
  EXPECT_EQ(find_self_intersections(soup(crossing, {{0, 1, 2}, {0, 3, 4}})).intersecting_pair_count, 1u);
  // Coplanar wedges that overlap: a small triangle inside the large one at their common corner.
  const std::vector<Vector3> nested{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0.5, 0.2, 0}, {0.2, 0.5, 0}};
  EXPECT_EQ(find_self_intersections(soup(nested, {{0, 1, 2}, {0, 3, 4}})).intersecting_pair_count, 1u);
}

TEST(SelfIntersection, CoincidentVerticesWithDifferentIdsTouch) {
  // Triangles meeting at a point that is not a shared vertex id.
  const std::vector<Vector3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {-1, 0, 0}, {0, -1, 1}};
  EXPECT_EQ(find_self_intersections(soup(points, {{0, 1, 2}, {3, 4, 5}})).intersecting_pair_count, 1u);
}

TEST(SelfIntersection, DuplicateTrianglesIntersect) {
  const std::vector<Vector3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_EQ(find_self_intersections(soup(points, {{0, 1, 2}, {0, 2, 1}})).intersecting_pair_count, 1u);
}

TEST(SelfIntersection, DegenerateTriangleCrossingAnotherIsFound) {
  // A zero-area triangle (a segment) piercing a triangle it shares no vertex with.
  const std::vector<Vector3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, -1}, {0.2, 0.2, 0}, {0.2, 0.2, 1}};
  EXPECT_EQ(find_self_intersections(soup(points, {{0, 1, 2}, {3, 4, 5}})).intersecting_pair_count, 1u);
  const std::vector<Vector3> apart{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 2, -1}, {2, 2, 0}, {2, 2, 1}};
  EXPECT_EQ(find_self_intersections(soup(apart, {{0, 1, 2}, {3, 4, 5}})).intersecting_pair_count, 0u);
}

TEST(SelfIntersection, DeletedTrianglesAreSkippedAndIdsAreSlots) {
  const std::vector<Vector3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, -1}, {0.2, 0.2, 1}, {0.3, 0.3, 1}};
  auto mesh = soup(points, {{3, 4, 5}, {0, 1, 2}, {3, 5, 4}});
  mesh.delete_triangle(TriangleId(0));
  const auto report = find_self_intersections(mesh);
  // Triangle 2 (the flipped copy of deleted triangle 0) pierces triangle 1.
  ASSERT_EQ(report.intersecting_pair_count, 1u);
  EXPECT_EQ(report.pairs[0], std::make_pair(1u, 2u));
}

}  // namespace
}  // namespace anatomesh
