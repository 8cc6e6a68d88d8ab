// Feature tagging from dihedral angles, topology and labels.
#include "anatomesh/features/detect_features.h"

#include <cmath>
#include <vector>

#include "anatomesh/core/error.h"

namespace anatomesh {
namespace {

using M = SurfaceMesh;
constexpr std::uint8_t kFeatureEdge = kEdgeRidge | kEdgeBoundary | kEdgeLabelInterface | kEdgeRequired;

}  // namespace

int feature_line_neighbours(const SurfaceMesh& mesh, VertexId v, VertexId* out, int capacity) {
  int count = 0;
  auto add = [&](VertexId w) {
    if (count < capacity) out[count] = w;
    ++count;
  };
  mesh.for_each_corner_around(v, [&](Corner c) {
    // The edge v - vertex(next(c)) is opposite prev(c).
    if (mesh.edge_tags(M::prev(c)) & kFeatureEdge) add(mesh.vertex(M::next(c)));
  });
  if (mesh.is_boundary_vertex(v)) {
    // The first fan triangle's edge vertex(prev(c)) - v is the other boundary edge.
    const Corner start = mesh.vertex_corner(v);
    add(mesh.vertex(M::prev(start)));
  }
  return count;
}

FeatureReport detect_features(SurfaceMesh& mesh, const FeatureOptions& options) {
  if (!(options.ridge_angle_deg > 0.0 && options.ridge_angle_deg < 180.0)) {
    throw Error("features: ridge_angle_deg must be in (0, 180), got " + std::to_string(options.ridge_angle_deg));
  }
  const double cos_ridge = std::cos(options.ridge_angle_deg * std::acos(-1.0) / 180.0);
  const double cos_corner = std::cos(options.corner_angle_deg * std::acos(-1.0) / 180.0);
  FeatureReport report;
  std::vector<Vector3> normals(mesh.triangle_slot_count());
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (mesh.is_triangle_alive(TriangleId(t))) normals[t] = normalized(mesh.triangle_normal_unnormalized(TriangleId(t)));
  }
  for (std::uint32_t c = 0; c < 3 * mesh.triangle_slot_count(); ++c) {
    const Corner corner(c);
    const TriangleId t = M::triangle_of(corner);
    if (!mesh.is_triangle_alive(t)) continue;
    const Corner o = mesh.opposite(corner);
    if (o.valid() && o.index() < c) continue;  // each interior edge once
    std::uint8_t tags = mesh.edge_tags(corner) & kEdgeRequired;
    if (!o.valid()) {
      tags |= kEdgeBoundary;
      ++report.boundary_edge_count;
    } else {
      const TriangleId u = M::triangle_of(o);
      if (mesh.label(t) != mesh.label(u)) {
        tags |= kEdgeLabelInterface;
        ++report.label_interface_edge_count;
      }
      if (dot(normals[t.index()], normals[u.index()]) < cos_ridge) {
        tags |= kEdgeRidge;
        ++report.ridge_edge_count;
      }
    }
    mesh.set_edge_tags(corner, tags);
  }
  for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) {
    const VertexId vertex(v);
    if (!mesh.is_vertex_alive(vertex)) continue;
    std::uint8_t tags = mesh.vertex_tags(vertex) & static_cast<std::uint8_t>(~(kVertexRidge | kVertexCorner));
    VertexId ends[2];
    const int line_count = feature_line_neighbours(mesh, vertex, ends, 2);
    if (line_count > 0) tags |= kVertexRidge;
    if (line_count == 1 || line_count > 2 || (tags & kVertexNonManifold)) {
      tags |= kVertexCorner;
    } else if (line_count == 2) {
      const Vector3 p = mesh.position(vertex);
      const Vector3 in = normalized(p - mesh.position(ends[0]));
      const Vector3 out = normalized(mesh.position(ends[1]) - p);
      if (dot(in, out) < cos_corner) tags |= kVertexCorner;
    }
    mesh.set_vertex_tags(vertex, tags);
    report.ridge_vertex_count += (tags & kVertexRidge) != 0;
    report.corner_vertex_count += (tags & kVertexCorner) != 0;
  }
  return report;
}

Vector3 feature_tangent(const SurfaceMesh& mesh, VertexId v) {
  VertexId ends[3];
  if (feature_line_neighbours(mesh, v, ends, 3) != 2) return {};
  return normalized(mesh.position(ends[1]) - mesh.position(ends[0]));
}

bool collapse_keeps_features(const SurfaceMesh& mesh, Corner c) {
  const VertexId a = mesh.vertex(SurfaceMesh::next(c)), b = mesh.vertex(SurfaceMesh::prev(c));
  const std::uint8_t a_tags = mesh.vertex_tags(a);
  const std::uint8_t edge = mesh.edge_tags(c);
  if ((a_tags & (kVertexCorner | kVertexRequired | kVertexNonManifold)) || (edge & kEdgeRequired)) return false;
  // Boundary vertices are tagged kVertexRidge too (detect_features): one rule for every line.
  if (a_tags & (kVertexRidge | kVertexBoundary)) {
    return (edge & kFeatureEdgeTags) && (mesh.vertex_tags(b) & (kVertexRidge | kVertexBoundary | kVertexCorner));
  }
  return !(edge & kFeatureEdgeTags);
}

bool collapse_merges_ridge_lines(const SurfaceMesh& mesh, Corner c) {
  const VertexId a = mesh.vertex(M::next(c)), b = mesh.vertex(M::prev(c));
  constexpr std::uint8_t kLineVertex = kVertexRidge | kVertexCorner;
  constexpr std::uint8_t kFixedVertex = kVertexRequired | kVertexNonManifold | kVertexBoundary;
  if (!(mesh.vertex_tags(a) & kLineVertex) || !(mesh.vertex_tags(b) & kLineVertex)) return false;
  if ((mesh.vertex_tags(a) & kFixedVertex) || (mesh.vertex_tags(b) & kFixedVertex)) return false;
  if (mesh.edge_tags(c) & static_cast<std::uint8_t>(~kEdgeRidge)) return false;
  bool plain = true;
  mesh.for_each_corner_around(a, [&](Corner around) {
    // Both edges of this triangle at a: opposite next(around) and prev(around).
    for (Corner edge : {M::next(around), M::prev(around)}) {
      if (mesh.edge_tags(edge) & static_cast<std::uint8_t>(~kEdgeRidge)) plain = false;
    }
  });
  if (!plain) return false;
  // The edges that merge are the other two of each removed triangle: at a they were checked
  // above; at b they must be plain too.
  for (Corner side : {c, mesh.opposite(c)}) {
    if (!side.valid()) return false;  // a boundary edge: excluded with the boundary vertices
    const Corner at_b = mesh.vertex(M::next(side)) == b ? M::prev(side) : M::next(side);
    if (mesh.edge_tags(at_b) & static_cast<std::uint8_t>(~kEdgeRidge)) return false;
  }
  return true;
}

void mark_merged_feature_vertex(SurfaceMesh& mesh, VertexId v) {
  VertexId ends[1];
  if (feature_line_neighbours(mesh, v, ends, 1) == 0) return;
  mesh.set_vertex_tags(v, static_cast<std::uint8_t>(mesh.vertex_tags(v) | kVertexRidge | kVertexCorner));
}

}  // namespace anatomesh
