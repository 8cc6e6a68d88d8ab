// Mutation tests of split, flip and collapse: every call followed by validate() over a corpus,
// with counts, Euler characteristic and labels checked against brute-force recomputation.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "anatomesh/core/topology.h"
#include "test_support.h"

namespace anatomesh {
namespace {

using M = SurfaceMesh;

// Brute force from the triangle list, independent of the corner table.
struct Counts {
  long vertices = 0, edges = 0, triangles = 0, boundary_edges = 0;
  long euler() const { return vertices - edges + triangles; }
};
Counts brute_force_counts(const SurfaceMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  std::set<std::uint32_t> vertices;
  Counts counts;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    ++counts.triangles;
    const auto v = mesh.triangle(TriangleId(t));
    for (int i = 0; i < 3; ++i) {
      vertices.insert(v[i]);
      ++edges[std::minmax(v[i], v[(i + 1) % 3])];
    }
  }
  counts.vertices = static_cast<long>(vertices.size());
  counts.edges = static_cast<long>(edges.size());
  for (const auto& [edge, uses] : edges) counts.boundary_edges += uses == 1;
  return counts;
}

std::set<std::uint32_t> brute_force_neighbours(const SurfaceMesh& mesh, VertexId v) {
  std::set<std::uint32_t> neighbours;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    const auto tri = mesh.triangle(TriangleId(t));
    for (int i = 0; i < 3; ++i) {
      if (tri[i] == v.index()) {
        neighbours.insert(tri[(i + 1) % 3]);
        neighbours.insert(tri[(i + 2) % 3]);
      }
    }
  }
  return neighbours;
}

std::map<std::int32_t, int> label_counts(const SurfaceMesh& mesh) {
  std::map<std::int32_t, int> counts;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (mesh.is_triangle_alive(TriangleId(t))) ++counts[mesh.label(TriangleId(t))];
  }
  return counts;
}

std::vector<Corner> live_corners(const SurfaceMesh& mesh) {
  std::vector<Corner> corners;
  for (std::uint32_t c = 0; c < 3 * mesh.triangle_slot_count(); ++c) {
    if (mesh.is_triangle_alive(M::triangle_of(Corner(c)))) corners.push_back(Corner(c));
  }
  return corners;
}

TEST(Topology, SplitEveryEdgeOnceOverTheCorpus) {
  for (SurfaceMesh mesh : testing::mesh_corpus()) {
    const Counts before = brute_force_counts(mesh);
    std::mt19937 generator(11);
    for (int step = 0; step < 40; ++step) {
      const auto corners = live_corners(mesh);
      const Corner c = corners[generator() % corners.size()];
      const bool boundary = !mesh.opposite(c).valid();
      const Counts pre = brute_force_counts(mesh);
      const auto labels = label_counts(mesh);
      const std::int32_t label0 = mesh.label(M::triangle_of(c));
      const Vector3 middle = 0.5 * (mesh.position(mesh.vertex(M::next(c))) + mesh.position(mesh.vertex(M::prev(c))));
      const VertexId m = split_edge(mesh, c, middle);
      ASSERT_EQ(mesh.validate(), "") << "after split " << step;
      const Counts post = brute_force_counts(mesh);
      EXPECT_EQ(post.vertices, pre.vertices + 1);
      EXPECT_EQ(post.triangles, pre.triangles + (boundary ? 1 : 2));
      EXPECT_EQ(post.euler(), pre.euler());
      EXPECT_EQ(post.boundary_edges, pre.boundary_edges + (boundary ? 1 : 0));
      EXPECT_EQ(mesh.position(m), middle);
      EXPECT_EQ(label_counts(mesh)[label0], labels.at(label0) + 1 + (boundary ? 0 : (label0 == mesh.label(M::triangle_of(mesh.opposite(c))) ? 1 : 0)));
    }
    EXPECT_EQ(brute_force_counts(mesh).euler(), before.euler());
  }
}

TEST(Topology, RandomFlipsKeepCountsAndValidity) {
  int flips = 0;
  std::map<TopologyRefusal, int> refusals;
  for (SurfaceMesh mesh : testing::mesh_corpus()) {
    std::mt19937 generator(5);
    for (int step = 0; step < 60; ++step) {
      const auto corners = live_corners(mesh);
      const Corner c = corners[generator() % corners.size()];
      const TopologyRefusal refusal = check_flip(mesh, c);
      if (refusal != TopologyRefusal::kNone) {
        ++refusals[refusal];
        if (refusal == TopologyRefusal::kEdgeExists) {
          const auto ring = brute_force_neighbours(mesh, mesh.vertex(c));
          EXPECT_TRUE(ring.count(mesh.vertex(mesh.opposite(c)).index()));
        }
        continue;
      }
      const Counts pre = brute_force_counts(mesh);
      const VertexId x0 = mesh.vertex(c), x1 = mesh.vertex(mesh.opposite(c));
      flip_edge(mesh, c);
      ++flips;
      ASSERT_EQ(mesh.validate(), "") << "after flip " << step;
      const Counts post = brute_force_counts(mesh);
      EXPECT_EQ(post.vertices, pre.vertices);
      EXPECT_EQ(post.edges, pre.edges);
      EXPECT_EQ(post.triangles, pre.triangles);
      EXPECT_TRUE(brute_force_neighbours(mesh, x0).count(x1.index())) << "the new edge x0-x1 exists";
    }
  }
  EXPECT_GT(flips, 50);
  EXPECT_GT(refusals[TopologyRefusal::kBoundaryEdge], 0);
}

TEST(Topology, RandomCollapsesKeepTopologyAndRefuseWithReasons) {
  int collapses = 0;
  std::map<TopologyRefusal, int> refusals;
  auto corpus = testing::mesh_corpus();
  corpus.push_back(testing::make_torus(3, 3, 2.0, 0.7));  // minimal torus: many link-condition refusals
  for (SurfaceMesh& mesh : corpus) {
    std::mt19937 generator(9);
    for (int step = 0; step < 80; ++step) {
      const auto corners = live_corners(mesh);
      const Corner c = corners[generator() % corners.size()];
      const VertexId a = mesh.vertex(M::next(c)), b = mesh.vertex(M::prev(c));
      const TopologyRefusal refusal = check_collapse(mesh, c);
      if (refusal != TopologyRefusal::kNone) {
        ++refusals[refusal];
        if (refusal == TopologyRefusal::kLinkCondition) {
          // Independently: a and b share more neighbours than the triangles on the edge.
          const auto ring_a = brute_force_neighbours(mesh, a), ring_b = brute_force_neighbours(mesh, b);
          int common = 0;
          for (auto v : ring_a) common += ring_b.count(v);
          EXPECT_GT(common, mesh.opposite(c).valid() ? 2 : 1);
        }
        continue;
      }
      const Counts pre = brute_force_counts(mesh);
      const bool boundary = !mesh.opposite(c).valid();
      const VertexId kept = collapse_edge(mesh, c);
      ++collapses;
      ASSERT_EQ(mesh.validate(), "") << "after collapse " << step;
      EXPECT_EQ(kept, b);
      EXPECT_FALSE(mesh.is_vertex_alive(a));
      const Counts post = brute_force_counts(mesh);
      EXPECT_EQ(post.vertices, pre.vertices - 1);
      EXPECT_EQ(post.triangles, pre.triangles - (boundary ? 1 : 2));
      EXPECT_EQ(post.euler(), pre.euler()) << "genus and components kept";
      EXPECT_FALSE(brute_force_neighbours(mesh, b).count(a.index()));
    }
    // Compaction after the mutations keeps a valid mesh.
    mesh.compact();
    EXPECT_EQ(mesh.validate(), "");
  }
  EXPECT_GT(collapses, 30);
  EXPECT_GT(refusals[TopologyRefusal::kLinkCondition] + refusals[TopologyRefusal::kValence], 0);
}

TEST(Topology, TetrahedronCannotCollapse) {
  const SurfaceMesh mesh = testing::make_tetrahedron();
  for (std::uint32_t c = 0; c < 12; ++c) EXPECT_NE(check_collapse(mesh, Corner(c)), TopologyRefusal::kNone);
}

TEST(Topology, InteriorEdgeBetweenBoundaryVerticesIsNotCollapsed) {
  const SurfaceMesh square = testing::make_grid(1, 1);
  // The diagonal of the single square: both ends on the boundary, the edge interior.
  for (std::uint32_t c = 0; c < 6; ++c) {
    if (square.opposite(Corner(c)).valid()) {
      EXPECT_EQ(check_collapse(square, Corner(c)), TopologyRefusal::kPinchesBoundary);
    }
  }
}

TEST(Topology, FlipAcrossLabelInterfaceIsRefused) {
  const SurfaceMesh grid = testing::make_grid(4, 2);  // labels 1 | 2 meet at x = 2
  int interface_refusals = 0;
  for (std::uint32_t c = 0; c < 3 * grid.triangle_slot_count(); ++c) {
    const Corner o = grid.opposite(Corner(c));
    if (o.valid() && grid.label(M::triangle_of(o)) != grid.label(M::triangle_of(Corner(c)))) {
      EXPECT_EQ(check_flip(grid, Corner(c)), TopologyRefusal::kLabelInterface);
      ++interface_refusals;
    }
  }
  EXPECT_GT(interface_refusals, 0);
  EXPECT_EQ(refusal_name(TopologyRefusal::kLinkCondition), "link_condition");
}

}  // namespace
}  // namespace anatomesh
