// Edge split, flip and collapse on the corner table, with their legality checks.
#include "anatomesh/core/topology.h"

#include <array>

namespace anatomesh {
namespace {

using M = SurfaceMesh;

// Neighbours of v in a fixed buffer: vertex valences on real meshes are far below the bound,
// and a vertex beyond it is refused rather than silently truncated.
constexpr int kMaxRing = 64;
struct Ring {
  std::array<std::uint32_t, kMaxRing> vertices{};
  int size = 0;
  bool overflow = false;
  bool contains(std::uint32_t v) const {
    for (int i = 0; i < size; ++i) {
      if (vertices[i] == v) return true;
    }
    return false;
  }
};

Ring ring_of(const SurfaceMesh& mesh, VertexId v) {
  Ring ring;
  auto push = [&](VertexId neighbour) {
    if (ring.size == kMaxRing) {
      ring.overflow = true;
      return;
    }
    ring.vertices[ring.size++] = neighbour.index();
  };
  mesh.for_each_corner_around(v, [&](Corner c) { push(mesh.vertex(M::next(c))); });
  if (mesh.is_boundary_vertex(v)) push(mesh.vertex(M::prev(mesh.vertex_corner(v))));
  return ring;
}

// Points v at one of its surviving corners and restores the fan-start convention.
void reattach(SurfaceMesh& mesh, VertexId v, Corner c) {
  mesh.set_vertex_corner(v, c);
  mesh.repair_vertex_corner(v);
  std::uint8_t tags = mesh.vertex_tags(v) & static_cast<std::uint8_t>(~kVertexBoundary);
  if (mesh.is_boundary_vertex(v)) tags |= kVertexBoundary;
  mesh.set_vertex_tags(v, tags);
}

// Sets corner x opposite y (either may be invalid) and gives both the edge tags `tags`,
// recomputing the boundary bit.
void connect(SurfaceMesh& mesh, Corner x, Corner y, std::uint8_t tags) {
  mesh.link(x, y);
  const Corner any = x.valid() ? x : y;
  if (!any.valid()) return;
  tags &= static_cast<std::uint8_t>(~kEdgeBoundary);
  if (!x.valid() || !y.valid()) tags |= kEdgeBoundary;
  mesh.set_edge_tags(any, tags);
}

}  // namespace

std::string_view refusal_name(TopologyRefusal refusal) {
  switch (refusal) {
    case TopologyRefusal::kNone: return "none";
    case TopologyRefusal::kBoundaryEdge: return "boundary_edge";
    case TopologyRefusal::kLabelInterface: return "label_interface";
    case TopologyRefusal::kNonManifoldVertex: return "non_manifold_vertex";
    case TopologyRefusal::kLinkCondition: return "link_condition";
    case TopologyRefusal::kValence: return "valence";
    case TopologyRefusal::kEdgeExists: return "edge_exists";
    case TopologyRefusal::kPinchesBoundary: return "pinches_boundary";
    case TopologyRefusal::kCount: break;
  }
  return "unknown";
}

VertexId split_edge(SurfaceMesh& mesh, Corner c, const Vector3& position) {
  const Corner c1 = M::next(c), c2 = M::prev(c);
  const Corner o = mesh.opposite(c);
  const VertexId x0 = mesh.vertex(c), a = mesh.vertex(c1), b = mesh.vertex(c2);
  const std::uint8_t edge_tags = mesh.edge_tags(c);
  const TriangleId t0 = M::triangle_of(c);
  const Corner e_b_x0 = mesh.opposite(c1);
  const std::uint8_t tags_b_x0 = mesh.edge_tags(c1);

  const VertexId m = mesh.add_vertex(position, 0);
  // T0 keeps (x0, a, m); T2 = (x0, m, b) is new.
  mesh.set_corner_vertex(c2, m);
  const TriangleId t2 = mesh.add_triangle({x0.index(), m.index(), b.index()}, mesh.label(t0));
  const Corner d0 = M::corner(t2, 0), d1 = M::corner(t2, 1), d2 = M::corner(t2, 2);
  connect(mesh, d1, e_b_x0, tags_b_x0);  // b-x0 now belongs to T2
  connect(mesh, c1, d2, 0);              // the new interior edge m-x0

  if (o.valid()) {
    const Corner o1 = M::next(o), o2 = M::prev(o);
    const VertexId x1 = mesh.vertex(o);
    const TriangleId t1 = M::triangle_of(o);
    const Corner e_a_x1 = mesh.opposite(o1);
    const std::uint8_t tags_a_x1 = mesh.edge_tags(o1);
    // T1 keeps (x1, b, m); T3 = (x1, m, a) is new.
    mesh.set_corner_vertex(o2, m);
    const TriangleId t3 = mesh.add_triangle({x1.index(), m.index(), a.index()}, mesh.label(t1));
    const Corner f0 = M::corner(t3, 0), f1 = M::corner(t3, 1), f2 = M::corner(t3, 2);
    connect(mesh, f1, e_a_x1, tags_a_x1);
    connect(mesh, o1, f2, 0);
    connect(mesh, c, f0, edge_tags);  // a-m
    connect(mesh, o, d0, edge_tags);  // m-b
    reattach(mesh, x1, o);
  } else {
    connect(mesh, c, Corner::invalid(), edge_tags);
    connect(mesh, d0, Corner::invalid(), edge_tags);
  }
  reattach(mesh, m, c2);
  reattach(mesh, b, d2);
  reattach(mesh, a, c1);
  reattach(mesh, x0, c);
  return m;
}

TopologyRefusal check_flip(const SurfaceMesh& mesh, Corner c) {
  const Corner o = mesh.opposite(c);
  if (!o.valid()) return TopologyRefusal::kBoundaryEdge;
  if (mesh.label(M::triangle_of(c)) != mesh.label(M::triangle_of(o))) return TopologyRefusal::kLabelInterface;
  const VertexId x0 = mesh.vertex(c), x1 = mesh.vertex(o);
  const VertexId a = mesh.vertex(M::next(c)), b = mesh.vertex(M::prev(c));
  for (VertexId v : {x0, x1, a, b}) {
    if (mesh.vertex_tags(v) & kVertexNonManifold) return TopologyRefusal::kNonManifoldVertex;
  }
  if (x0 == x1) return TopologyRefusal::kEdgeExists;
  // a and b each lose a triangle: an interior vertex needs at least three afterwards.
  for (VertexId v : {a, b}) {
    const int minimum = mesh.is_boundary_vertex(v) ? 2 : 4;
    if (mesh.valence(v) < minimum) return TopologyRefusal::kValence;
  }
  const Ring ring = ring_of(mesh, x0);
  if (ring.overflow) return TopologyRefusal::kValence;
  if (ring.contains(x1.index())) return TopologyRefusal::kEdgeExists;
  return TopologyRefusal::kNone;
}

void flip_edge(SurfaceMesh& mesh, Corner c) {
  const Corner o = mesh.opposite(c);
  const Corner c1 = M::next(c), c2 = M::prev(c), o1 = M::next(o), o2 = M::prev(o);
  const VertexId x0 = mesh.vertex(c), x1 = mesh.vertex(o), a = mesh.vertex(c1), b = mesh.vertex(c2);
  const Corner e_b_x0 = mesh.opposite(c1), e_x0_a = mesh.opposite(c2);
  const Corner e_a_x1 = mesh.opposite(o1), e_x1_b = mesh.opposite(o2);
  const std::uint8_t t_b_x0 = mesh.edge_tags(c1), t_x0_a = mesh.edge_tags(c2);
  const std::uint8_t t_a_x1 = mesh.edge_tags(o1), t_x1_b = mesh.edge_tags(o2);
  // T0 = (x0, a, x1), T1 = (x1, b, x0).
  mesh.set_corner_vertex(c2, x1);
  mesh.set_corner_vertex(o2, x0);
  connect(mesh, c, e_a_x1, t_a_x1);
  connect(mesh, c2, e_x0_a, t_x0_a);
  connect(mesh, o, e_b_x0, t_b_x0);
  connect(mesh, o2, e_x1_b, t_x1_b);
  connect(mesh, c1, o1, 0);
  reattach(mesh, a, c1);
  reattach(mesh, b, o1);
  reattach(mesh, x0, c);
  reattach(mesh, x1, o);
}

TopologyRefusal check_collapse(const SurfaceMesh& mesh, Corner c) {
  const Corner o = mesh.opposite(c);
  const VertexId x0 = mesh.vertex(c);
  const VertexId a = mesh.vertex(M::next(c)), b = mesh.vertex(M::prev(c));
  for (VertexId v : {a, b, x0}) {
    if (mesh.vertex_tags(v) & kVertexNonManifold) return TopologyRefusal::kNonManifoldVertex;
  }
  const bool boundary_edge = !o.valid();
  if (!boundary_edge) {
    if (mesh.vertex_tags(mesh.vertex(o)) & kVertexNonManifold) return TopologyRefusal::kNonManifoldVertex;
    if (mesh.is_boundary_vertex(a) && mesh.is_boundary_vertex(b)) return TopologyRefusal::kPinchesBoundary;
  }
  // The opposite vertices lose a triangle each.
  auto too_few = [&](VertexId v) { return mesh.valence(v) < (mesh.is_boundary_vertex(v) ? 2 : 4); };
  if (too_few(x0) || (!boundary_edge && too_few(mesh.vertex(o)))) return TopologyRefusal::kValence;
  const Ring ring_a = ring_of(mesh, a);
  const Ring ring_b = ring_of(mesh, b);
  if (ring_a.overflow || ring_b.overflow) return TopologyRefusal::kValence;
  // Link condition: the common neighbours of a and b are exactly the opposite vertices.
  int common = 0;
  for (int i = 0; i < ring_b.size; ++i) common += ring_a.contains(ring_b.vertices[i]);
  if (common != (boundary_edge ? 1 : 2)) return TopologyRefusal::kLinkCondition;
  // A collapse that would leave fewer than four vertices in a closed component degenerates it.
  if (!boundary_edge && ring_a.size + ring_b.size <= 6) return TopologyRefusal::kValence;
  return TopologyRefusal::kNone;
}

VertexId collapse_edge(SurfaceMesh& mesh, Corner c) {
  const Corner o = mesh.opposite(c);
  const Corner c1 = M::next(c), c2 = M::prev(c);
  const VertexId x0 = mesh.vertex(c), a = mesh.vertex(c1), b = mesh.vertex(c2);
  // Move every corner of a to b first, while a's fan can still be walked.
  {
    const Corner start = mesh.vertex_corner(a);
    Corner corner = start;
    do {
      mesh.set_corner_vertex(corner, b);
      const Corner across = mesh.opposite(M::prev(corner));
      if (!across.valid()) break;
      corner = M::prev(across);
    } while (corner != start);
  }
  // T0's two other edges become one: b-x0 (opposite c1) glued to x0-a (opposite c2).
  const Corner e_b_x0 = mesh.opposite(c1), e_x0_a = mesh.opposite(c2);
  const std::uint8_t merged_t0 = static_cast<std::uint8_t>(mesh.edge_tags(c1) | mesh.edge_tags(c2));
  // Across b-x0 the edge runs x0 -> b, so next() of that corner is at x0; across x0-a it runs
  // a(now b) -> x0, so next() is at b.
  const Corner survivor_x0 = e_b_x0.valid() ? M::next(e_b_x0) : M::prev(e_x0_a);
  const Corner survivor_b = e_b_x0.valid() ? M::prev(e_b_x0) : M::next(e_x0_a);
  mesh.delete_triangle(M::triangle_of(c));
  connect(mesh, e_b_x0, e_x0_a, merged_t0);
  VertexId x1 = VertexId::invalid();
  Corner survivor_x1 = Corner::invalid();
  if (o.valid()) {
    const Corner o1 = M::next(o), o2 = M::prev(o);
    x1 = mesh.vertex(o);
    const Corner e_a_x1 = mesh.opposite(o1), e_x1_b = mesh.opposite(o2);
    const std::uint8_t merged_t1 = static_cast<std::uint8_t>(mesh.edge_tags(o1) | mesh.edge_tags(o2));
    survivor_x1 = e_a_x1.valid() ? M::next(e_a_x1) : M::prev(e_x1_b);
    mesh.delete_triangle(M::triangle_of(o));
    connect(mesh, e_a_x1, e_x1_b, merged_t1);
  }
  mesh.delete_vertex(a);
  reattach(mesh, x0, survivor_x0);
  if (x1.valid()) reattach(mesh, x1, survivor_x1);
  reattach(mesh, b, survivor_b);
  // Feature tags of the removed vertex are not inherited: the caller decides what b becomes.
  return b;
}

}  // namespace anatomesh
