// The feature lines of the reference (geometric) mesh as chains of edge curves, so that the
// remesher can place a point on a line between two of its vertices: a given fraction of the path
// along the line, by chord length (its middle for most splits and moves). The closest point of the support cannot do this: above a concave
// ridge (a valley) the nearest support point lies on one of the two sheets, not on the crease.
#pragma once

#include <cstdint>
#include <vector>

#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/features/detect_features.h"

namespace anatomesh::remeshing {


// A point on a feature line of the reference: a reference vertex (edge invalid), or the point at
// parameter t in (0, 1) of a reference feature edge, named by its canonical corner (the smaller of
// its two corners), from vertex(next(edge)) to vertex(prev(edge)).
struct CurveLocation {
  Corner edge = Corner::invalid();
  double t = 0.0;
  VertexId vertex;
};

class FeatureCurves {
 public:
  explicit FeatureCurves(const SurfaceMesh& reference);

  // The point at `fraction` (0 at `from`, 1 at `to`) of the length of the path along the feature
  // lines from `from` to `to` (the shorter one when both directions arrive), walking through
  // vertices with exactly two feature edges that are not corners. False when no path of at most
  // `max_edges` edges joins them.
  bool point_along(const CurveLocation& from, const CurveLocation& to, double fraction, CurveLocation& point, int max_edges = 4096);

  // The reference triangle next to a location, a start for closest-point searches.
  TriangleId triangle_near(const CurveLocation& location) const;
  // Endpoint weights: the location is (1 − t)·start + t·end of edge, or the vertex alone.
  VertexId start_vertex(Corner edge) const { return reference_->vertex(SurfaceMesh::next(edge)); }
  VertexId end_vertex(Corner edge) const { return reference_->vertex(SurfaceMesh::prev(edge)); }

 private:
  struct Segment {
    Corner edge;
    double t_from, t_to, length;
  };
  // Whether `location` lies on `edge` (inside it or at one of its ends); sets its parameter.
  bool touches(const CurveLocation& location, Corner edge, double& t) const;
  double edge_length(Corner edge) const;
  // Walks from vertex `at`, arriving through `previous` (invalid at the start), until `to`.
  bool walk(VertexId at, Corner previous, const CurveLocation& to, int max_edges, std::vector<Segment>& path) const;

  const SurfaceMesh* reference_;
  std::vector<std::uint32_t> first_;   // CSR offsets per vertex slot into edges_
  std::vector<Corner> edges_;          // canonical corners of the feature edges at each vertex
  std::vector<Segment> path_, best_;   // scratch
};

}  // namespace anatomesh::remeshing
