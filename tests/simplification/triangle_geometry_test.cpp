// The geometric kernels the simplifier and the remesher share, tested on the degenerate configurations of voxel
// surfaces that a floating-point guard gets wrong: contact along a line, touching, coplanarity.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "anatomesh/core/triangle_geometry.h"

namespace anatomesh {
namespace {

// Two fans of a non-manifold vertex of the frog's marching-cubes surface after simplification
// (coordinates as found): one triangle's edge from the shared vertex lies in the other's plane
// and runs through its interior. Shrinking both toward their centroids separates them, so the
// exact opposite-edge test must see the contact.
TEST(TriangleGeometry, OppositeEdgeTestSeesContactAlongALineFromTheSharedVertex) {
  const Vector3 first[3] = {{174, 215, 96.75}, {174, 215, 95.25}, {173.5, 214, 96}};   // shared: index 1
  const Vector3 second[3] = {{174, 215, 95.25}, {176, 217, 96.75}, {173, 214, 95.25}};  // shared: index 0
  EXPECT_TRUE(segment_meets_triangle(second[1], second[2], first[0], first[1], first[2]));
  EXPECT_FALSE(segment_meets_triangle(first[2], first[0], second[0], second[1], second[2]));
}

TEST(TriangleGeometry, SegmentTriangleCasesIncludingTouching) {
  const Vector3 a{0, 0, 0}, b{2, 0, 0}, c{0, 2, 0};
  EXPECT_TRUE(segment_meets_triangle({0.5, 0.5, -1}, {0.5, 0.5, 1}, a, b, c));   // crossing
  EXPECT_FALSE(segment_meets_triangle({3, 3, -1}, {3, 3, 1}, a, b, c));          // beside
  EXPECT_FALSE(segment_meets_triangle({0.5, 0.5, 0.1}, {0.5, 0.5, 1}, a, b, c));  // above
  EXPECT_TRUE(segment_meets_triangle({0.5, 0.5, 0}, {0.5, 0.5, 1}, a, b, c));    // touching at an end
  EXPECT_TRUE(segment_meets_triangle({1, -1, -1}, {1, 1, 1}, a, b, c));          // through edge ab
  EXPECT_TRUE(segment_meets_triangle({-1, 1, 0}, {3, 1, 0}, a, b, c));           // coplanar, crossing
  EXPECT_FALSE(segment_meets_triangle({-1, 3, 0}, {3, 3, 0}, a, b, c));          // coplanar, apart
  EXPECT_TRUE(segment_meets_triangle({0.2, 0.2, 0}, {0.4, 0.4, 0}, a, b, c));    // coplanar, inside
  EXPECT_FALSE(segment_meets_triangle({3, 0, 0}, {4, 0, 0}, a, b, c));           // on the line of ab, beyond b
  EXPECT_TRUE(segment_meets_triangle({2, 0, 0}, {4, 0, 0}, a, b, c));            // on that line, touching b
}

// A fan on a tilted flat face (a face of the leaning tetrahedron of the remesher's test), its
// points made by interpolation, so off the plane by rounding only. Triangles of the fan that
// share only its centre never cross, and the opposite-edge test must not take the noise of the
// orientations among nearly coplanar points for a crossing: it did for 2 of these 44 pairs, and
// the remesher's guard refused 767 splits on that tetrahedron. A triangle turned over
// onto its neighbours in the plane still crosses them, and so does one pierced from above.
TEST(TriangleGeometry, FanOnATiltedFlatFaceDoesNotCrossItself) {
  const Vector3 a{0, 0, 0}, b{7, 0, 0}, c{4, 1, 24};
  const auto on_face = [&](double s, double t) { return a + s * (b - a) + t * (c - a); };
  const double pi = std::acos(-1.0);
  const int ring_size = 11;
  const std::uint32_t centre = 0;
  std::vector<Vector3> points{on_face(0.31, 0.27)};
  for (int k = 0; k < ring_size; ++k) {
    const double angle = 2.0 * pi * (k + 0.13 * std::sin(3.7 * k)) / ring_size;
    points.push_back(on_face(0.31 + 0.07 * std::cos(angle), 0.27 + 0.013 * std::sin(angle)));
  }
  const auto fan_triangle = [&](int k) {
    const std::uint32_t first = 1 + static_cast<std::uint32_t>(k % ring_size), second = 1 + static_cast<std::uint32_t>((k + 1) % ring_size);
    return std::pair{std::array<Vector3, 3>{points[centre], points[first], points[second]}, std::array<std::uint32_t, 3>{centre, first, second}};
  };
  int false_crossings = 0, pairs = 0;
  for (int k = 0; k < ring_size; ++k) {
    for (int m = k + 2; m < ring_size; ++m) {
      if ((m + 1) % ring_size == k) continue;  // neighbours share an edge
      const auto [first, first_vertices] = fan_triangle(k);
      const auto [second, second_vertices] = fan_triangle(m);
      false_crossings += overlap_beyond_contact(first, first_vertices, second.data(), second_vertices.data());
      ++pairs;
    }
  }
  EXPECT_EQ(pairs, 44);
  EXPECT_EQ(false_crossings, 0);
  // Turned over: centre, ring point 2 and a point between ring points 4 and 5, which covers the
  // fan's triangles 2 and 3 in the plane.
  const auto [covered, covered_vertices] = fan_triangle(3);
  const std::array<Vector3, 3> turned{points[centre], points[3], 0.5 * (points[5] + points[6])};
  const std::array<std::uint32_t, 3> turned_vertices{centre, 3, 100};
  EXPECT_TRUE(overlap_beyond_contact(turned, turned_vertices, covered.data(), covered_vertices.data()));
  // Pierced: a triangle from the centre whose far edge passes through fan triangle 6 off the plane.
  const auto [pierced, pierced_vertices] = fan_triangle(6);
  const Vector3 normal = normalized(cross(b - a, c - a));
  const Vector3 inside = (points[centre] + points[7] + points[8]) / 3.0;
  const std::array<Vector3, 3> piercing{points[centre], inside + 0.01 * normal + 0.001 * (points[2] - points[centre]),
                                        inside - 0.01 * normal - 0.001 * (points[2] - points[centre])};
  const std::array<std::uint32_t, 3> piercing_vertices{centre, 101, 102};
  EXPECT_TRUE(overlap_beyond_contact(piercing, piercing_vertices, pierced.data(), pierced_vertices.data()));
}

// The plane exit of overlap_beyond_contact (clearly_apart_at_contact) must never contradict the
// tests it lets a pair skip: for random pairs that share one vertex, when it says the pair only
// touches, neither triangle's edge opposite the shared vertex may meet the other triangle (the
// exact test); for pairs that share an edge, the shrunken separating-axis test must agree. And a
// fin folded flat over its neighbour across the shared edge must still be found.
TEST(TriangleGeometry, PlaneExitNeverContradictsTheExactContactTests) {
  std::mt19937 generator(11);
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  const auto random_point = [&] { return Vector3{coordinate(generator), coordinate(generator), coordinate(generator)}; };
  const auto shrunk = [](const std::array<Vector3, 3>& t) {
    const Vector3 centre = (t[0] + t[1] + t[2]) / 3.0;
    std::array<Vector3, 3> result;
    for (int i = 0; i < 3; ++i) result[i] = t[i] + 1e-4 * (centre - t[i]);
    return result;
  };
  int exits_at_a_vertex = 0, exits_at_an_edge = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Vector3 v = random_point(), p = random_point(), q = random_point(), r = random_point(), s = random_point();
    // One shared vertex, at index 0 of both.
    const std::array<Vector3, 3> first{v, p, q}, second{v, r, s};
    if (clearly_apart_at_contact(first.data(), 1, second.data(), 1)) {
      ++exits_at_a_vertex;
      EXPECT_FALSE(segment_meets_triangle(p, q, v, r, s)) << "trial " << trial;
      EXPECT_FALSE(segment_meets_triangle(r, s, v, p, q)) << "trial " << trial;
      EXPECT_FALSE(overlap_beyond_contact(first, {0, 1, 2}, second.data(), std::array<std::uint32_t, 3>{0, 3, 4}.data()));
    }
    // A shared edge p-q (indices 1 and 2 of the first, 0 and 2 of the second).
    const std::array<Vector3, 3> fin{v, p, q}, neighbour{q, r, p};
    if (clearly_apart_at_contact(fin.data(), 6, neighbour.data(), 5)) {
      ++exits_at_an_edge;
      const auto a = shrunk(fin), b = shrunk(neighbour);
      EXPECT_FALSE(triangles_overlap(a.data(), b.data())) << "trial " << trial;
    }
  }
  // Random pairs leave by the exit often, or the test above tested little.
  EXPECT_GT(exits_at_a_vertex, 2000);
  EXPECT_GT(exits_at_an_edge, 15000);
  // Folded flat: the neighbour's far vertex on the fin's side of the shared edge, in its plane.
  const std::array<Vector3, 3> fin{Vector3{0, 0, 0}, Vector3{1, 0, 0}, Vector3{0, 1, 0}};
  const std::array<Vector3, 3> folded{Vector3{0, 1, 0}, Vector3{0.3, 0.3, 0}, Vector3{1, 0, 0}};
  EXPECT_FALSE(clearly_apart_at_contact(fin.data(), 6, folded.data(), 5));
  EXPECT_TRUE(overlap_beyond_contact(fin, {0, 1, 2}, folded.data(), std::array<std::uint32_t, 3>{2, 3, 1}.data()));
  // Tilted a little out of the plane, the same pair only touches along the edge.
  const std::array<Vector3, 3> tilted{Vector3{0, 1, 0}, Vector3{0.3, 0.3, 0.01}, Vector3{1, 0, 0}};
  EXPECT_TRUE(clearly_apart_at_contact(fin.data(), 6, tilted.data(), 5));
  EXPECT_FALSE(overlap_beyond_contact(fin, {0, 1, 2}, tilted.data(), std::array<std::uint32_t, 3>{2, 3, 1}.data()));
}

// The prepared distance must equal the general routine, inside, beyond edges and beyond
// vertices, for random triangles including obtuse and thin ones.
TEST(TriangleGeometry, PreparedDistanceMatchesTheGeneralRoutine) {
  std::mt19937 generator(3);
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  const auto random_point = [&] { return Vector3{coordinate(generator), coordinate(generator), coordinate(generator)}; };
  for (int trial = 0; trial < 2000; ++trial) {
    const Vector3 a = random_point(), b = random_point();
    const Vector3 c = trial % 5 == 0 ? a + 0.01 * (b - a) + 1e-3 * random_point() : random_point();
    const PreparedTriangle prepared(a, b, c);
    for (int sample = 0; sample < 20; ++sample) {
      const Vector3 p = 2.0 * random_point();
      const double expected = squared_distance_to_triangle(p, a, b, c);
      EXPECT_NEAR(prepared.squared_distance(p), expected, 1e-9 * (1.0 + expected));
      EXPECT_EQ(prepared.within(p, expected * 1.000001 + 1e-12), true);
      if (expected > 1e-6) {
        EXPECT_EQ(prepared.within(p, expected * 0.999), false);
      }
    }
  }
}

}  // namespace
}  // namespace anatomesh
