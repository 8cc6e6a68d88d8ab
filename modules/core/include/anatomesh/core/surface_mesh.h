// An index-based triangle surface with corner adjacency (Rossignac's corner table, as MMG's
// compact arrays), one column per attribute, free lists and an invariant checker.
//
//   Corner c = 3t + i is slot i of triangle t.  next(c) = 3t + (i+1)%3, prev(c) = 3t + (i+2)%3.
//   The edge opposite c runs from vertex(next(c)) to vertex(prev(c)).
//   opposite(c) is the corner of the neighbouring triangle facing the same edge
//   (invalid on a boundary edge).
//
//                 vertex(c)
//                    /\            c
//                   /  \           triangles are counter-clockwise seen from outside,
//                  / t  \          so the outward normal is (p1-p0)x(p2-p0).
//     vertex(next) ------ vertex(prev)
//                  \ t' /
//                   \  /
//                    \/   opposite(c)
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "anatomesh/core/ids.h"
#include "anatomesh/core/vector3.h"

namespace anatomesh {

// Per-vertex classification, a bit set (a vertex may be both ridge and boundary).
enum VertexTag : std::uint8_t {
  kVertexRidge = 1 << 0,        // on a ridge line: moves only along it
  kVertexCorner = 1 << 1,       // where ridges meet or turn: never moves
  kVertexRequired = 1 << 2,     // fixed by the user or a previous stage
  kVertexBoundary = 1 << 3,     // on an open boundary curve
  kVertexNonManifold = 1 << 4,  // more than one fan of triangles meets here
};

// Per-edge classification, stored on both corners that face the edge.
enum EdgeTag : std::uint8_t {
  kEdgeRidge = 1 << 0,
  kEdgeBoundary = 1 << 1,
  kEdgeLabelInterface = 1 << 2,  // the two triangles carry different labels
  kEdgeRequired = 1 << 3,
};

using TriangleVertices = std::array<std::uint32_t, 3>;

class SurfaceMesh {
 public:
  SurfaceMesh() = default;

  // Builds adjacency from an indexed triangle soup.  `labels` is empty (all 0) or one per
  // triangle.  Unreferenced vertices are dropped (their count is in dropped_vertex_count()).
  // Throws Error, naming `source` and the element, on: an index out of range, a triangle
  // with a repeated vertex, an edge shared by more than two triangles (non-manifold edge),
  // or two triangles crossing one edge in the same direction (inconsistent orientation).
  // A vertex where several fans of triangles meet is kept and tagged kVertexNonManifold.
  static SurfaceMesh from_triangles(std::vector<Vector3> positions,
                                    const std::vector<TriangleVertices>& triangles,
                                    std::vector<std::int32_t> labels = {},
                                    const std::string& source = "surface");

  // ----- sizes -----------------------------------------------------------------------
  // Slots, including deleted ones; iterate 0..slot_count and skip !is_*_alive().
  std::uint32_t vertex_slot_count() const { return static_cast<std::uint32_t>(positions_.size()); }
  std::uint32_t triangle_slot_count() const { return static_cast<std::uint32_t>(labels_.size()); }
  std::uint32_t vertex_count() const { return vertex_slot_count() - static_cast<std::uint32_t>(free_vertices_.size()); }
  std::uint32_t triangle_count() const { return triangle_slot_count() - static_cast<std::uint32_t>(free_triangles_.size()); }
  std::uint32_t dropped_vertex_count() const { return dropped_vertex_count_; }
  bool is_vertex_alive(VertexId v) const { return vertex_corner_[v.index()].valid(); }
  bool is_triangle_alive(TriangleId t) const { return corner_vertex_[3 * t.index()] != kNoVertex; }

  // ----- corner arithmetic ---------------------------------------------------------------
  static Corner corner(TriangleId t, int slot) { return Corner(3 * t.index() + static_cast<std::uint32_t>(slot)); }
  static TriangleId triangle_of(Corner c) { return TriangleId(c.index() / 3); }
  static Corner next(Corner c) { return Corner(c.index() % 3 == 2 ? c.index() - 2 : c.index() + 1); }
  static Corner prev(Corner c) { return Corner(c.index() % 3 == 0 ? c.index() + 2 : c.index() - 1); }
  VertexId vertex(Corner c) const { return VertexId(corner_vertex_[c.index()]); }
  Corner opposite(Corner c) const { return opposite_[c.index()]; }
  TriangleVertices triangle(TriangleId t) const {
    const std::uint32_t* v = &corner_vertex_[3 * t.index()];
    return {v[0], v[1], v[2]};
  }
  // Hints for a loop that will read many scattered triangles: it asks for their memory first
  // (a cache miss each otherwise, taken one after another).
  void prefetch_triangle(TriangleId t) const { __builtin_prefetch(&corner_vertex_[3 * t.index()]); }
  void prefetch_position(VertexId v) const { __builtin_prefetch(&positions_[v.index()]); }
  // One corner at v; for a boundary vertex, the corner whose triangle is the first of the fan
  // walked by for_each_corner_around (its edge vertex(prev(c))-vertex(c) is on the boundary).
  Corner vertex_corner(VertexId v) const { return vertex_corner_[v.index()]; }

  // Calls f(Corner) for every corner at v, starting at vertex_corner(v) and crossing, each step,
  // the edge vertex(c)-vertex(next(c)) (clockwise seen from outside). For a non-manifold vertex
  // only the fan of vertex_corner(v) is visited.
  template <class Function>
  void for_each_corner_around(VertexId v, Function&& f) const {
    const Corner start = vertex_corner_[v.index()];
    Corner c = start;
    do {
      f(c);
      const Corner across = opposite_[prev(c).index()];
      if (!across.valid()) return;
      c = prev(across);
    } while (c != start);
  }
  // Number of triangles in the fan of v (for a boundary vertex, edges = triangles + 1).
  int valence(VertexId v) const;
  // True when the fan of v is open.
  bool is_boundary_vertex(VertexId v) const { return !opposite_[next(vertex_corner_[v.index()]).index()].valid(); }

  // ----- attributes ------------------------------------------------------------------------
  const Vector3& position(VertexId v) const { return positions_[v.index()]; }
  void set_position(VertexId v, const Vector3& p) { positions_[v.index()] = p; }
  std::span<Vector3> positions() { return positions_; }
  std::span<const Vector3> positions() const { return positions_; }
  std::uint8_t vertex_tags(VertexId v) const { return vertex_tags_[v.index()]; }
  void set_vertex_tags(VertexId v, std::uint8_t tags) { vertex_tags_[v.index()] = tags; }
  std::uint8_t edge_tags(Corner c) const { return edge_tags_[c.index()]; }
  // Sets the tags of the edge opposite c on both of its corners.
  void set_edge_tags(Corner c, std::uint8_t tags);
  std::int32_t label(TriangleId t) const { return labels_[t.index()]; }
  void set_label(TriangleId t, std::int32_t label) { labels_[t.index()] = label; }
  std::span<const std::int32_t> labels() const { return labels_; }

  // ----- geometry -------------------------------------------------------------------------
  Vector3 triangle_normal_unnormalized(TriangleId t) const;  // (p1-p0)x(p2-p0), length = 2·area
  double triangle_area(TriangleId t) const;
  // Axis-aligned box of the live vertices; {min, max}.
  std::array<Vector3, 2> bounding_box() const;
  double bounding_box_diagonal() const;

  // ----- whole-mesh operations -----------------------------------------------------------
  // Removes deleted slots and renumbers; returns old → new vertex index (kNoVertex if deleted).
  std::vector<std::uint32_t> compact();
  // Checks every invariant; returns an empty string when the mesh is valid, otherwise the
  // first violation, phrased with the element ids.
  std::string validate() const;
  // Live triangles as a plain list (compact numbering assumed: call compact() first).
  std::vector<TriangleVertices> triangle_list() const;
  // Recomputes kVertexBoundary / kVertexNonManifold and kEdgeBoundary from the topology.
  void update_topology_tags();

  // ----- low-level editing, for the topology operations ----------------------------------
  VertexId add_vertex(const Vector3& p, std::uint8_t tags = 0);
  TriangleId add_triangle(const TriangleVertices& v, std::int32_t label);  // no adjacency set
  void delete_triangle(TriangleId t);
  void delete_vertex(VertexId v);
  void set_corner_vertex(Corner c, VertexId v) { corner_vertex_[c.index()] = v.index(); }
  // Makes a and b opposite each other (either may be invalid, then the other becomes boundary).
  void link(Corner a, Corner b);
  void set_vertex_corner(VertexId v, Corner c) { vertex_corner_[v.index()] = c; }
  // Re-chooses vertex_corner(v) so that the boundary convention above holds.
  void repair_vertex_corner(VertexId v);

  static constexpr std::uint32_t kNoVertex = VertexId::kInvalidValue;

 private:
  std::vector<Vector3> positions_;
  std::vector<Corner> vertex_corner_;
  std::vector<std::uint8_t> vertex_tags_;
  std::vector<std::uint32_t> corner_vertex_;  // 3 per triangle slot
  std::vector<Corner> opposite_;              // 3 per triangle slot
  std::vector<std::uint8_t> edge_tags_;       // 3 per triangle slot
  std::vector<std::int32_t> labels_;          // 1 per triangle slot
  std::vector<std::uint32_t> free_vertices_;
  std::vector<std::uint32_t> free_triangles_;
  std::uint32_t dropped_vertex_count_ = 0;
};

}  // namespace anatomesh
