// The spatial hash against brute force: every query reports each triangle whose box meets the
// query box exactly once, after insertions, removals and re-insertions, including triangles
// spanning many cells and coordinates on cell boundaries.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "anatomesh/core/triangle_grid.h"

namespace anatomesh {
namespace {

struct Triangle {
  Vector3 a, b, c;
  bool present = false;
};

bool boxes_meet(const Triangle& t, const Vector3& low, const Vector3& high) {
  const Vector3 t_low = component_min(component_min(t.a, t.b), t.c), t_high = component_max(component_max(t.a, t.b), t.c);
  return !(t_low.x > high.x || t_low.y > high.y || t_low.z > high.z || t_high.x < low.x || t_high.y < low.y || t_high.z < low.z);
}

TEST(TriangleGrid, ReportsEveryTriangleWhoseBoxMeetsTheQueryExactlyOnce) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-10.0, 10.0), size(0.0, 3.0);
  std::uniform_int_distribution<int> lattice(-20, 20);
  constexpr std::uint32_t kSlots = 600;
  TriangleGrid grid(1.0, kSlots);
  std::vector<Triangle> triangles(kSlots);
  const auto place = [&](std::uint32_t t) {
    Triangle& triangle = triangles[t];
    if (t % 5 == 0) {
      // Corners on the cell lattice: boxes that start and end exactly on cell boundaries.
      triangle.a = {0.5 * lattice(random), 0.5 * lattice(random), 0.5 * lattice(random)};
      triangle.b = triangle.a + Vector3{1.0, 0.0, 0.0};
      triangle.c = triangle.a + Vector3{0.0, 2.0, 1.0};
    } else {
      triangle.a = {coordinate(random), coordinate(random), coordinate(random)};
      triangle.b = triangle.a + Vector3{size(random), size(random), -size(random)};
      triangle.c = triangle.a + Vector3{-size(random), size(random), size(random)};
    }
    triangle.present = true;
    grid.insert(t, triangle.a, triangle.b, triangle.c);
  };
  for (std::uint32_t t = 0; t < kSlots; ++t) place(t);
  std::uniform_int_distribution<std::uint32_t> slot(0, kSlots - 1);
  for (int round = 0; round < 200; ++round) {
    // Change a few triangles as the simplifier does: remove, then insert again elsewhere.
    for (int change = 0; change < 10; ++change) {
      const std::uint32_t t = slot(random);
      grid.remove(t);
      triangles[t].present = false;
      if (change % 3 != 0) place(t);
    }
    const Vector3 low{coordinate(random), coordinate(random), coordinate(random)};
    const Vector3 high = low + Vector3{size(random), size(random), size(random)};
    std::map<std::uint32_t, int> reported;
    grid.for_each_near(low, high, [&](std::uint32_t t) { ++reported[t]; });
    for (std::uint32_t t = 0; t < kSlots; ++t) {
      const bool expected = triangles[t].present && boxes_meet(triangles[t], low, high);
      const auto found = reported.find(t);
      if (expected) {
        ASSERT_NE(found, reported.end()) << "round " << round << ": triangle " << t << " missed";
        EXPECT_EQ(found->second, 1) << "round " << round << ": triangle " << t << " reported more than once";
      } else if (found != reported.end()) {
        // Allowed only for a box that misses by the single-precision rounding of the stored boxes.
        EXPECT_TRUE(triangles[t].present) << "removed triangle " << t << " reported";
        EXPECT_TRUE(boxes_meet(triangles[t], low - Vector3{1e-5, 1e-5, 1e-5}, high + Vector3{1e-5, 1e-5, 1e-5}))
            << "triangle " << t << " reported far from the query";
      }
    }
  }
}

TEST(TriangleGrid, HandsTheStoredBoxToAQueryThatTakesIt) {
  TriangleGrid grid(0.5, 2);
  grid.insert(0, {0.1, 0.1, 0.1}, {2.3, 0.2, 0.1}, {0.2, 1.7, 0.9});
  grid.insert(1, {5.0, 5.0, 5.0}, {6.0, 5.0, 5.0}, {5.0, 6.0, 5.0});
  int calls = 0;
  grid.for_each_near({-1.0, -1.0, -1.0}, {3.0, 3.0, 3.0}, [&](std::uint32_t t, const TriangleGrid::Box& box) {
    ++calls;
    EXPECT_EQ(t, 0u);
    EXPECT_LE(box.low[0], 0.1);
    EXPECT_GE(box.high[0], 2.3);
    EXPECT_GE(box.high[1], 1.7);
    EXPECT_TRUE(box.meets({2.2, 1.0, 0.5}, {2.4, 1.1, 0.6}));
    EXPECT_FALSE(box.meets({2.4, 1.0, 0.5}, {2.5, 1.1, 0.6}));
  });
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace anatomesh
