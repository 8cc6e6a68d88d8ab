// The geometric kernels the simplifier and the remesher share, tested on the degenerate configurations of voxel
// surfaces that a floating-point guard gets wrong: contact along a line, touching, coplanarity.
#include <gtest/gtest.h>

#include <random>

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
