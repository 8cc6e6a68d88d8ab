// Tests of SurfaceMesh construction, adjacency, tags, compaction and the invariant checker.
#include <gtest/gtest.h>

#include "anatomesh/core/error.h"
#include "anatomesh/core/surface_mesh.h"
#include "test_support.h"

namespace anatomesh {
namespace {

using testing::make_cube;
using testing::make_grid;
using testing::make_icosphere;
using testing::make_torus;

TEST(SurfaceMesh, CorpusIsValid) {
  for (const SurfaceMesh& mesh : testing::mesh_corpus()) {
    EXPECT_EQ(mesh.validate(), "");
  }
}

TEST(SurfaceMesh, ClosedMeshHasNoBoundaryAndEulerTwo) {
  const SurfaceMesh sphere = make_icosphere(2);
  EXPECT_EQ(sphere.vertex_count(), 162u);
  EXPECT_EQ(sphere.triangle_count(), 320u);
  int valence_sum = 0;
  for (std::uint32_t v = 0; v < sphere.vertex_slot_count(); ++v) {
    EXPECT_FALSE(sphere.vertex_tags(VertexId(v)) & kVertexBoundary);
    valence_sum += sphere.valence(VertexId(v));
  }
  EXPECT_EQ(valence_sum, 3 * 320);  // every corner visited exactly once
}

TEST(SurfaceMesh, OppositeCornersShareTheirEdgeReversed) {
  const SurfaceMesh torus = make_torus(10, 6, 2.0, 0.5);
  for (std::uint32_t c = 0; c < 3 * torus.triangle_slot_count(); ++c) {
    const Corner corner(c);
    const Corner o = torus.opposite(corner);
    ASSERT_TRUE(o.valid());
    EXPECT_EQ(torus.vertex(SurfaceMesh::next(corner)), torus.vertex(SurfaceMesh::prev(o)));
    EXPECT_EQ(torus.vertex(SurfaceMesh::prev(corner)), torus.vertex(SurfaceMesh::next(o)));
  }
}

TEST(SurfaceMesh, GridBoundaryIsTaggedAndFansStartAtTheBoundary) {
  const SurfaceMesh grid = make_grid(3, 3);
  int boundary_vertices = 0;
  for (std::uint32_t v = 0; v < grid.vertex_slot_count(); ++v) {
    const bool boundary = grid.vertex_tags(VertexId(v)) & kVertexBoundary;
    boundary_vertices += boundary;
    if (boundary) {
      const Corner start = grid.vertex_corner(VertexId(v));
      EXPECT_FALSE(grid.opposite(SurfaceMesh::next(start)).valid());
    }
  }
  EXPECT_EQ(boundary_vertices, 12);
  int boundary_edges = 0;
  for (std::uint32_t c = 0; c < 3 * grid.triangle_slot_count(); ++c) boundary_edges += (grid.edge_tags(Corner(c)) & kEdgeBoundary) != 0;
  EXPECT_EQ(boundary_edges, 12);
  // Centre vertex (1,1) of a 3x3 grid has 6 triangles around it; corner (0,0) has 2.
  EXPECT_EQ(grid.valence(VertexId(5)), 6);
  EXPECT_EQ(grid.valence(VertexId(0)), 2);
}

TEST(SurfaceMesh, RejectsNonManifoldEdgeNamingIt) {
  std::vector<Vector3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  std::vector<TriangleVertices> triangles{{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  try {
    SurfaceMesh::from_triangles(points, triangles, {}, "fin.stl");
    FAIL() << "expected an error";
  } catch (const Error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("fin.stl"), std::string::npos) << message;
    EXPECT_NE(message.find("non-manifold"), std::string::npos) << message;
    EXPECT_NE(message.find("edge (0, 1)"), std::string::npos) << message;
  }
}

TEST(SurfaceMesh, RejectsInconsistentOrientation) {
  std::vector<Vector3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  std::vector<TriangleVertices> triangles{{0, 1, 2}, {1, 2, 3}};  // both use 1->2
  EXPECT_THROW(SurfaceMesh::from_triangles(points, triangles, {}, "flipped"), Error);
}

TEST(SurfaceMesh, RejectsBadIndicesAndRepeatedVertices) {
  std::vector<Vector3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_THROW(SurfaceMesh::from_triangles(points, {{0, 1, 3}}), Error);
  EXPECT_THROW(SurfaceMesh::from_triangles(points, {{0, 1, 1}}), Error);
  EXPECT_THROW(SurfaceMesh::from_triangles(points, {{0, 1, 2}}, {1, 2}), Error);
}

TEST(SurfaceMesh, TagsNonManifoldVertexOfTwoTetrahedraTouchingAtAPoint) {
  std::vector<Vector3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  std::vector<TriangleVertices> triangles{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3},
                                          {0, 5, 4}, {0, 4, 6}, {0, 6, 5}, {4, 5, 6}};
  // The second tetrahedron is the first mirrored through the origin, so its triangles keep
  // outward orientation after swapping two vertices.
  const SurfaceMesh mesh = SurfaceMesh::from_triangles(points, triangles);
  EXPECT_TRUE(mesh.vertex_tags(VertexId(0)) & kVertexNonManifold);
  EXPECT_FALSE(mesh.vertex_tags(VertexId(1)) & kVertexNonManifold);
  EXPECT_EQ(mesh.validate(), "");
}

TEST(SurfaceMesh, DropsUnreferencedVertices) {
  std::vector<Vector3> points{{9, 9, 9}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const SurfaceMesh mesh = SurfaceMesh::from_triangles(points, {{1, 2, 3}});
  EXPECT_EQ(mesh.vertex_count(), 3u);
  EXPECT_EQ(mesh.dropped_vertex_count(), 1u);
  EXPECT_EQ(mesh.position(VertexId(0)), (Vector3{0, 0, 0}));
}

TEST(SurfaceMesh, CompactRemovesDeletedSlotsAndKeepsLabels) {
  SurfaceMesh grid = make_grid(2, 1);  // 4 triangles, labels 1 1 2 2
  // Delete the last two triangles and the now unused vertices (2 and 5).
  for (std::uint32_t t : {2u, 3u}) {
    const TriangleId triangle(t);
    for (int i = 0; i < 3; ++i) {
      const Corner c = SurfaceMesh::corner(triangle, i);
      const Corner o = grid.opposite(c);
      if (o.valid()) {
        grid.link(o, Corner::invalid());
        grid.set_edge_tags(o, kEdgeBoundary);
      }
    }
    grid.delete_triangle(triangle);
  }
  grid.delete_vertex(VertexId(2));
  grid.delete_vertex(VertexId(5));
  for (std::uint32_t v : {1u, 4u}) {
    // Their fans lost triangles: point them at a surviving corner, then repair the convention.
    for (std::uint32_t c = 0; c < 6; ++c) {
      if (grid.vertex(Corner(c)) == VertexId(v)) grid.set_vertex_corner(VertexId(v), Corner(c));
    }
    grid.repair_vertex_corner(VertexId(v));
  }
  grid.update_topology_tags();
  EXPECT_EQ(grid.validate(), "");
  EXPECT_EQ(grid.triangle_count(), 2u);
  const auto map = grid.compact();
  EXPECT_EQ(map[2], SurfaceMesh::kNoVertex);
  EXPECT_EQ(grid.vertex_slot_count(), 4u);
  EXPECT_EQ(grid.triangle_slot_count(), 2u);
  EXPECT_EQ(grid.label(TriangleId(0)), 1);
  EXPECT_EQ(grid.label(TriangleId(1)), 1);
  EXPECT_EQ(grid.validate(), "");
}

TEST(SurfaceMesh, ValidateCatchesBrokenAdjacency) {
  SurfaceMesh cube = make_cube();
  cube.link(Corner(0), Corner(4));  // pairs two corners that do not share an edge
  EXPECT_NE(cube.validate(), "");
}

TEST(SurfaceMesh, ValidateCatchesWrongTags) {
  SurfaceMesh cube = make_cube();
  cube.set_vertex_tags(VertexId(0), kVertexBoundary);
  EXPECT_NE(cube.validate().find("boundary tag"), std::string::npos);
}

TEST(SurfaceMesh, BoundingBoxAndArea) {
  const SurfaceMesh cube = make_cube(2.0);
  EXPECT_DOUBLE_EQ(cube.bounding_box_diagonal(), std::sqrt(12.0));
  double area = 0;
  for (std::uint32_t t = 0; t < cube.triangle_slot_count(); ++t) area += cube.triangle_area(TriangleId(t));
  EXPECT_DOUBLE_EQ(area, 24.0);
}

}  // namespace
}  // namespace anatomesh
