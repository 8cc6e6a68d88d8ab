// Tests of ridge, corner, boundary and interface detection, and of smoothing that respects them.
#include <gtest/gtest.h>

#include <cmath>

#include "anatomesh/core/error.h"
#include "anatomesh/core/topology.h"
#include "anatomesh/features/detect_features.h"
#include "anatomesh/smoothing/taubin_smoothing.h"
#include "test_support.h"

namespace anatomesh {
namespace {

// A roof: a 6x6 grid folded at x = 3 by 90 degrees, one label.
SurfaceMesh make_roof() {
  SurfaceMesh roof = testing::make_grid(6, 6);
  for (std::uint32_t t = 0; t < roof.triangle_slot_count(); ++t) roof.set_label(TriangleId(t), 1);
  for (std::uint32_t v = 0; v < roof.vertex_slot_count(); ++v) {
    Vector3 p = roof.position(VertexId(v));
    p.z = -std::abs(p.x - 3.0);
    roof.set_position(VertexId(v), p);
  }
  return roof;
}

TEST(Features, CubeHasTwelveRidgesAndEightCorners) {
  SurfaceMesh cube = testing::make_cube();
  for (std::uint32_t t = 0; t < cube.triangle_slot_count(); ++t) cube.set_label(TriangleId(t), 0);
  const FeatureReport report = detect_features(cube, {.ridge_angle_deg = 45.0});
  EXPECT_EQ(report.ridge_edge_count, 12u);
  EXPECT_EQ(report.corner_vertex_count, 8u);
  EXPECT_EQ(report.boundary_edge_count, 0u);
  EXPECT_EQ(cube.validate(), "");
  // At 100 degrees no cube edge is a ridge.
  EXPECT_EQ(detect_features(cube, {.ridge_angle_deg = 100.0}).ridge_edge_count, 0u);
}

TEST(Features, GridBoundaryAndLabelInterface) {
  SurfaceMesh grid = testing::make_grid(4, 3);  // labels split at x = 2
  const FeatureReport report = detect_features(grid, {});
  EXPECT_EQ(report.boundary_edge_count, 14u);
  EXPECT_EQ(report.label_interface_edge_count, 3u);
  EXPECT_EQ(report.ridge_edge_count, 0u);
  // The interface meets the boundary at two T-junctions: corners; plus the grid's four corners.
  EXPECT_TRUE(grid.vertex_tags(VertexId(2)) & kVertexCorner);
  EXPECT_TRUE(grid.vertex_tags(VertexId(0)) & kVertexCorner);
  EXPECT_FALSE(grid.vertex_tags(VertexId(1)) & kVertexCorner);
  EXPECT_TRUE(grid.vertex_tags(VertexId(1)) & kVertexRidge);
  EXPECT_THROW(detect_features(grid, {.ridge_angle_deg = 0.0}), Error);
}

TEST(Features, RidgeVerticesSlideOnlyAlongTheRidge) {
  SurfaceMesh roof = make_roof();
  detect_features(roof, {.ridge_angle_deg = 45.0});
  // Uneven spacing along the ridge (x = 3), so the 1D Laplacian has something to do.
  for (std::uint32_t v = 0; v < roof.vertex_slot_count(); ++v) {
    Vector3 p = roof.position(VertexId(v));
    if (std::abs(p.x - 3.0) < 1e-12 && p.y > 0.5 && p.y < 5.5) {
      p.y += (static_cast<int>(p.y) % 2 ? 0.3 : -0.2);
      roof.set_position(VertexId(v), p);
    }
  }
  const SurfaceMesh before = roof;
  const SmoothingReport report = smooth_taubin(roof, {.iterations = 10});
  EXPECT_EQ(report.line_vertex_count, 5u);
  bool moved_along = false;
  for (std::uint32_t v = 0; v < roof.vertex_slot_count(); ++v) {
    const Vector3 old_position = before.position(VertexId(v));
    if (std::abs(old_position.x - 3.0) > 1e-12) continue;
    const Vector3 now = roof.position(VertexId(v));
    EXPECT_NEAR(now.x, 3.0, 1e-12);
    EXPECT_NEAR(now.z, 0.0, 1e-12);
    moved_along |= std::abs(now.y - old_position.y) > 1e-3;
  }
  EXPECT_TRUE(moved_along);
  // The feature tangent of a ridge vertex is the ridge direction.
  const Vector3 tangent = feature_tangent(roof, VertexId(3 + 7 * 3));
  EXPECT_NEAR(std::abs(tangent.y), 1.0, 1e-6);
}

TEST(Features, BoundaryVerticesSlideWhenAllowed) {
  SurfaceMesh grid = testing::make_grid(5, 5);
  for (std::uint32_t t = 0; t < grid.triangle_slot_count(); ++t) grid.set_label(TriangleId(t), 1);
  detect_features(grid, {});
  Vector3 p = grid.position(VertexId(2));  // on the y = 0 boundary
  p.x += 0.3;
  grid.set_position(VertexId(2), p);
  smooth_taubin(grid, {.iterations = 5, .keep_boundaries = false});
  EXPECT_NEAR(grid.position(VertexId(2)).y, 0.0, 1e-12);
  EXPECT_NEAR(grid.position(VertexId(2)).z, 0.0, 1e-12);
  EXPECT_LT(grid.position(VertexId(2)).x, 2.3);
  EXPECT_EQ(grid.position(VertexId(0)), (Vector3{0, 0, 0}));  // a corner stays
}

// An interior triangle of a flat grid whose two edges at one vertex are tagged as ridges, with all
// three vertices on the lines: the sliver case of collapse_merges_ridge_lines.
struct SliverBetweenRidges {
  SurfaceMesh mesh;
  Corner apex;  // the corner where the two ridges meet; the merge collapses the opposite edge
};

SliverBetweenRidges make_sliver_between_ridges() {
  SliverBetweenRidges fixture{testing::make_grid(6, 6), Corner()};
  SurfaceMesh& mesh = fixture.mesh;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) mesh.set_label(TriangleId(t), 1);
  detect_features(mesh, {});
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count() && !fixture.apex.valid(); ++t) {
    const auto v = mesh.triangle(TriangleId(t));
    bool interior = true;
    for (std::uint32_t w : v) {
      const Vector3 p = mesh.position(VertexId(w));
      interior = interior && p.x > 1.5 && p.x < 4.5 && p.y > 1.5 && p.y < 4.5;
    }
    if (interior) fixture.apex = SurfaceMesh::corner(TriangleId(t), 0);
  }
  const Corner c = fixture.apex;
  // Edge apex–a is opposite prev(c), edge apex–b opposite next(c).
  mesh.set_edge_tags(SurfaceMesh::prev(c), kEdgeRidge);
  mesh.set_edge_tags(SurfaceMesh::next(c), kEdgeRidge);
  for (Corner k : {c, SurfaceMesh::next(c), SurfaceMesh::prev(c)}) mesh.set_vertex_tags(mesh.vertex(k), kVertexRidge | kVertexCorner);
  return fixture;
}

TEST(Features, SliverBetweenTwoRidgesMayMergeThem) {
  SliverBetweenRidges fixture = make_sliver_between_ridges();
  ASSERT_TRUE(fixture.apex.valid());
  SurfaceMesh& mesh = fixture.mesh;
  const Corner c = fixture.apex;
  // The ordinary rule keeps the corner; the sliver rule lets it merge into the other line.
  EXPECT_FALSE(collapse_keeps_features(mesh, c));
  EXPECT_TRUE(collapse_merges_ridge_lines(mesh, c));
  // After the merge, the survivor and the apex are fixed corners on the merged line.
  const VertexId apex = mesh.vertex(c), survivor = mesh.vertex(SurfaceMesh::prev(c));
  mesh.set_vertex_tags(apex, kVertexRidge);
  collapse_edge(mesh, c);
  EXPECT_EQ(mesh.validate(), "");
  mark_merged_feature_vertex(mesh, apex);
  mark_merged_feature_vertex(mesh, survivor);
  EXPECT_TRUE(mesh.vertex_tags(apex) & kVertexCorner);
  EXPECT_TRUE(mesh.vertex_tags(survivor) & kVertexCorner);
  // A vertex on no line stays smooth.
  VertexId smooth;
  for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) {
    if (mesh.is_vertex_alive(VertexId(v)) && mesh.position(VertexId(v)) == Vector3{1, 1, 0}) smooth = VertexId(v);
  }
  ASSERT_TRUE(smooth.valid());
  ASSERT_EQ(mesh.vertex_tags(smooth), 0);
  mark_merged_feature_vertex(mesh, smooth);
  EXPECT_EQ(mesh.vertex_tags(smooth), 0);
}

TEST(Features, RidgeMergeRefusesLabelsBoundariesAndSmoothEnds) {
  {
    // A label interface anywhere at the removed vertex: its line and the label areas would move.
    SliverBetweenRidges fixture = make_sliver_between_ridges();
    SurfaceMesh& mesh = fixture.mesh;
    const Corner c = fixture.apex;
    const VertexId a = mesh.vertex(SurfaceMesh::next(c));
    bool tagged = false;
    mesh.for_each_corner_around(a, [&](Corner around) {
      const Corner edge = SurfaceMesh::next(around);
      if (!tagged && SurfaceMesh::triangle_of(around) != SurfaceMesh::triangle_of(c) && mesh.edge_tags(edge) == 0) {
        mesh.set_edge_tags(edge, kEdgeLabelInterface);
        tagged = true;
      }
    });
    ASSERT_TRUE(tagged);
    EXPECT_FALSE(collapse_merges_ridge_lines(mesh, c));
  }
  {
    // The surviving end on no line: it may have been moved off the input, so it may not become a corner.
    SliverBetweenRidges fixture = make_sliver_between_ridges();
    fixture.mesh.set_vertex_tags(fixture.mesh.vertex(SurfaceMesh::prev(fixture.apex)), 0);
    EXPECT_FALSE(collapse_merges_ridge_lines(fixture.mesh, fixture.apex));
  }
  {
    // A required removed vertex, or a merged edge that is a label interface.
    SliverBetweenRidges fixture = make_sliver_between_ridges();
    const VertexId a = fixture.mesh.vertex(SurfaceMesh::next(fixture.apex));
    fixture.mesh.set_vertex_tags(a, kVertexRidge | kVertexCorner | kVertexRequired);
    EXPECT_FALSE(collapse_merges_ridge_lines(fixture.mesh, fixture.apex));
  }
  {
    SliverBetweenRidges fixture = make_sliver_between_ridges();
    fixture.mesh.set_edge_tags(SurfaceMesh::next(fixture.apex), kEdgeRidge | kEdgeLabelInterface);
    EXPECT_FALSE(collapse_merges_ridge_lines(fixture.mesh, fixture.apex));
  }
  {
    // Next to the boundary: a boundary vertex never goes.
    SurfaceMesh grid = testing::make_grid(3, 3);
    for (std::uint32_t t = 0; t < grid.triangle_slot_count(); ++t) grid.set_label(TriangleId(t), 1);
    detect_features(grid, {});
    EXPECT_FALSE(collapse_merges_ridge_lines(grid, SurfaceMesh::corner(TriangleId(0), 0)));
  }
}

}  // namespace
}  // namespace anatomesh
