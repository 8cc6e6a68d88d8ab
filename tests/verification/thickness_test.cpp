// Tests of the thin-part check: inward motion over thickness, measured by rays through CGAL.
#include <gtest/gtest.h>

#include "anatomesh/core/error.h"
#include "anatomesh/verification/thickness.h"
#include "test_support.h"

namespace anatomesh {
namespace {

// A slab 10 x 10 x 1 mm: the cube scaled, so each corner's area-weighted normal is almost ±z and
// its far side, the opposite face, about 1 mm away.
SurfaceMesh slab() {
  SurfaceMesh mesh = testing::make_cube(1.0);
  for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) {
    const Vector3 p = mesh.position(VertexId(v));
    mesh.set_position(VertexId(v), {10.0 * p.x, 10.0 * p.y, p.z});
  }
  return mesh;
}

// The slab with its top face (z = 1) lowered by `depth`.
SurfaceMesh slab_with_top_lowered(double depth) {
  SurfaceMesh mesh = slab();
  for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) {
    const Vector3 p = mesh.position(VertexId(v));
    if (p.z > 0.5) mesh.set_position(VertexId(v), {p.x, p.y, p.z - depth});
  }
  return mesh;
}

TEST(ThicknessCheck, MeasuresHowFarEachVertexOfAThinPartWentIn) {
  const SurfaceMesh before = slab();
  const ThicknessReport unchanged = measure_thickness_kept(before, before, {.fraction = 0.5});
  EXPECT_EQ(unchanged.thin_vertex_count, 8u);  // every corner sees the opposite face
  EXPECT_EQ(unchanged.vertices_over_bound, 0u);
  EXPECT_DOUBLE_EQ(unchanged.max_inward_ratio, 0.0);
  EXPECT_DOUBLE_EQ(unchanged.bound, 0.25);
  EXPECT_DOUBLE_EQ(unchanged.first_percentile_width_ratio, 1.0);
  // The corner normals lean a little off z: the corner's ray is a little longer than 1 mm.
  EXPECT_GT(unchanged.thinnest_before_mm, 1.0);
  EXPECT_LT(unchanged.thinnest_before_mm, 1.02);

  // The top lowered by 0.2 mm: each top corner went in by about a fifth of its thickness.
  const ThicknessReport within = measure_thickness_kept(before, slab_with_top_lowered(0.2), {.fraction = 0.5});
  EXPECT_EQ(within.vertices_over_bound, 0u);
  EXPECT_NEAR(within.max_inward_ratio, 0.2, 0.01);
  EXPECT_GT(within.worst_point.z, 0.5);  // a top corner
  EXPECT_NEAR(within.thinnest_after_mm, 0.8 * within.thinnest_before_mm, 0.02);

  // By 0.3 mm: the four top corners are over the bound of a quarter.
  const ThicknessReport over = measure_thickness_kept(before, slab_with_top_lowered(0.3), {.fraction = 0.5});
  EXPECT_EQ(over.vertices_over_bound, 4u);
  EXPECT_NEAR(over.max_inward_ratio, 0.3, 0.01);
  // A looser promise (keep a third of the width: a third of the thickness in) holds.
  EXPECT_EQ(measure_thickness_kept(before, slab_with_top_lowered(0.3), {.fraction = 1.0 / 3.0}).vertices_over_bound, 0u);

  // A reach shorter than the slab: no thin part, nothing promised.
  EXPECT_EQ(measure_thickness_kept(before, slab_with_top_lowered(0.3), {.fraction = 0.5, .search_mm = 0.5}).thin_vertex_count, 0u);
}

TEST(ThicknessCheck, RefusesSurfacesThatAreNotTheSameMesh) {
  testing::expect_error([] { measure_thickness_kept(slab(), testing::make_tetrahedron()); }, {"thickness", "same vertices"});
  testing::expect_error([] { measure_thickness_kept(slab(), slab(), {.fraction = 1.5}); }, {"fraction", "1.5"});
}

}  // namespace
}  // namespace anatomesh
