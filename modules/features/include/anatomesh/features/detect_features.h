// Detection of the feature lines every later stage must keep (Frey 2004 §3.1): ridges (dihedral
// angle above a threshold), boundary curves, label interfaces, and the corners where they meet.
#pragma once

#include <cstddef>

#include "anatomesh/core/surface_mesh.h"

namespace anatomesh {

struct FeatureOptions {
  // An edge is a ridge when the angle between the normals of its two triangles exceeds this
  // (degrees, (0, 180)); 45° follows MMG's default -ar and keeps voxel staircases (90° steps
  // smoothed away first) from being taken for ridges after smoothing.
  double ridge_angle_deg = 45.0;
  // A feature vertex with exactly two feature edges is a corner when those edges turn by more
  // than this (degrees): the line has a kink that must not be smoothed away.
  double corner_angle_deg = 60.0;
};

struct FeatureReport {
  std::size_t ridge_edge_count = 0;
  std::size_t boundary_edge_count = 0;
  std::size_t label_interface_edge_count = 0;
  std::size_t ridge_vertex_count = 0;   // vertices on a feature line (ridge, boundary or interface)
  std::size_t corner_vertex_count = 0;  // line ends, junctions of three or more lines, sharp turns
};

// Clears and recomputes the ridge / corner tags (vertex) and ridge / boundary / label-interface
// tags (edge). Required tags are kept. Vertices on a boundary or interface line are also tagged
// kVertexRidge: "moves only along its line" is the same rule for all three kinds.
FeatureReport detect_features(SurfaceMesh& mesh, const FeatureOptions& options);

// The edge tags that make an edge part of a feature line.
constexpr std::uint8_t kFeatureEdgeTags = kEdgeRidge | kEdgeBoundary | kEdgeLabelInterface | kEdgeRequired;

// Whether collapsing the edge opposite c — removing a = vertex(next(c)) onto b = vertex(prev(c)) —
// keeps the features: a corner, required or non-manifold vertex never goes, nor a required edge;
// a vertex on a feature line only slides along that line onto a vertex of it (line or corner);
// a smooth vertex never collapses along a feature edge. The simplifier's and the remesher's rule.
bool collapse_keeps_features(const SurfaceMesh& mesh, Corner c);

// Whether collapsing the edge opposite c may merge two ridge lines, or reroute one onto a nearby
// edge, to remove the sliver triangle of c: the rule for slivers that lie between two ridges
// leaving one vertex at a very small angle (a shape no mesh keeping both lines can avoid). Both
// ends must already be on ridges (feature vertices never move, so they are still where the
// input had them); the removed vertex may be a corner but not required, non-manifold or on a
// boundary, and touches no boundary, label-interface or required edge (labels and their areas
// stay exact); the edges that merge pairwise carry only ridge tags or none. The caller bounds
// the geometry (envelope, shapes) and afterwards calls mark_merged_feature_vertex on b and on
// the third vertices of the two removed triangles.
bool collapse_merges_ridge_lines(const SurfaceMesh& mesh, Corner c);

// After such a merge: v becomes a fixed corner if it lies on a feature line, since its lines
// may now end, branch or turn there.
void mark_merged_feature_vertex(SurfaceMesh& mesh, VertexId v);

// The other ends of the feature edges (ridge, boundary, interface, required) at v; writes up to
// `capacity` of them to `out` and returns how many there are (2 on a plain line).
int feature_line_neighbours(const SurfaceMesh& mesh, VertexId v, VertexId* out, int capacity);

// Tangent of the feature line through a ridge vertex (unit), or zero when the vertex is not
// on exactly one line: the direction along which smoothing may move it.
Vector3 feature_tangent(const SurfaceMesh& mesh, VertexId v);

}  // namespace anatomesh
