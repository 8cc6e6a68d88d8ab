#include "feature_curves.h"

#include <limits>

namespace anatomesh::remeshing {

using M = SurfaceMesh;

FeatureCurves::FeatureCurves(const SurfaceMesh& reference) : reference_(&reference) {
  const std::uint32_t vertex_slots = reference.vertex_slot_count();
  first_.assign(vertex_slots + 1, 0);
  const auto for_each_feature_edge = [&](auto&& f) {
    for (std::uint32_t c = 0; c < 3 * reference.triangle_slot_count(); ++c) {
      const Corner corner(c);
      if (!reference.is_triangle_alive(M::triangle_of(corner))) continue;
      if (!(reference.edge_tags(corner) & kFeatureEdgeTags)) continue;
      const Corner opposite = reference.opposite(corner);
      if (opposite.valid() && opposite.index() < c) continue;  // each edge once, by its smaller corner
      f(corner);
    }
  };
  for_each_feature_edge([&](Corner c) {
    ++first_[start_vertex(c).index() + 1];
    ++first_[end_vertex(c).index() + 1];
  });
  for (std::uint32_t v = 0; v < vertex_slots; ++v) first_[v + 1] += first_[v];
  edges_.resize(first_[vertex_slots]);
  std::vector<std::uint32_t> fill(first_.begin(), first_.end() - 1);
  for_each_feature_edge([&](Corner c) {
    edges_[fill[start_vertex(c).index()]++] = c;
    edges_[fill[end_vertex(c).index()]++] = c;
  });
}

double FeatureCurves::edge_length(Corner edge) const {
  return distance(reference_->position(start_vertex(edge)), reference_->position(end_vertex(edge)));
}

bool FeatureCurves::touches(const CurveLocation& location, Corner edge, double& t) const {
  if (location.edge.valid()) {
    if (location.edge != edge) return false;
    t = location.t;
    return true;
  }
  if (location.vertex == start_vertex(edge)) {
    t = 0.0;
    return true;
  }
  if (location.vertex == end_vertex(edge)) {
    t = 1.0;
    return true;
  }
  return false;
}

TriangleId FeatureCurves::triangle_near(const CurveLocation& location) const {
  if (location.edge.valid()) return M::triangle_of(location.edge);
  return M::triangle_of(reference_->vertex_corner(location.vertex));
}

bool FeatureCurves::walk(VertexId at, Corner previous, const CurveLocation& to, int max_edges, std::vector<Segment>& path) const {
  for (int step = 0; step < max_edges; ++step) {
    const std::uint32_t begin = first_[at.index()], end = first_[at.index() + 1];
    // Arrived: `to` is this vertex, or lies on one of its feature edges.
    if (!to.edge.valid() && to.vertex == at) return true;
    for (std::uint32_t i = begin; i < end; ++i) {
      double t_to = 0.0;
      if (edges_[i] != previous && touches(to, edges_[i], t_to)) {
        const double t_from = start_vertex(edges_[i]) == at ? 0.0 : 1.0;
        path.push_back({edges_[i], t_from, t_to, std::abs(t_to - t_from) * edge_length(edges_[i])});
        return true;
      }
    }
    // A line goes on only through a vertex with two feature edges that is not a corner.
    if (end - begin != 2 || (reference_->vertex_tags(at) & kVertexCorner)) return false;
    const Corner next_edge = edges_[begin] == previous ? edges_[begin + 1] : edges_[begin];
    if (next_edge == previous) return false;
    const bool forward = start_vertex(next_edge) == at;
    path.push_back({next_edge, forward ? 0.0 : 1.0, forward ? 1.0 : 0.0, edge_length(next_edge)});
    at = forward ? end_vertex(next_edge) : start_vertex(next_edge);
    previous = next_edge;
  }
  return false;
}

bool FeatureCurves::point_along(const CurveLocation& from, const CurveLocation& to, double fraction, CurveLocation& point, int max_edges) {
  best_.clear();
  double best_length = std::numeric_limits<double>::infinity();
  const auto consider = [&] {
    double length = 0.0;
    for (const Segment& s : path_) length += s.length;
    if (length < best_length) {
      best_length = length;
      best_.swap(path_);
    }
  };
  // Both on one edge: the path is the piece of that edge between them.
  const auto try_edge = [&](Corner edge) {
    double t_from = 0.0, t_to = 0.0;
    if (touches(from, edge, t_from) && touches(to, edge, t_to)) {
      path_.clear();
      path_.push_back({edge, t_from, t_to, std::abs(t_to - t_from) * edge_length(edge)});
      consider();
    }
  };
  if (from.edge.valid()) {
    try_edge(from.edge);
    // Leave the edge through either end.
    for (const bool toward_end : {false, true}) {
      path_.clear();
      const Corner edge = from.edge;
      path_.push_back({edge, from.t, toward_end ? 1.0 : 0.0, (toward_end ? 1.0 - from.t : from.t) * edge_length(edge)});
      if (walk(toward_end ? end_vertex(edge) : start_vertex(edge), edge, to, max_edges, path_)) consider();
    }
  } else {
    for (std::uint32_t i = first_[from.vertex.index()]; i < first_[from.vertex.index() + 1]; ++i) {
      const Corner edge = edges_[i];
      try_edge(edge);
      path_.clear();
      const bool forward = start_vertex(edge) == from.vertex;
      path_.push_back({edge, forward ? 0.0 : 1.0, forward ? 1.0 : 0.0, edge_length(edge)});
      if (walk(forward ? end_vertex(edge) : start_vertex(edge), edge, to, max_edges, path_)) consider();
    }
  }
  if (best_.empty() || !(best_length > 0.0)) return false;
  double remaining = fraction * best_length;
  for (const Segment& s : best_) {
    if (remaining <= s.length || &s == &best_.back()) {
      const double along_segment = s.length > 0.0 ? std::min(1.0, remaining / s.length) : 0.0;
      const double t = s.t_from + along_segment * (s.t_to - s.t_from);
      if (t <= 0.0) {
        point = {Corner::invalid(), 0.0, start_vertex(s.edge)};
      } else if (t >= 1.0) {
        point = {Corner::invalid(), 0.0, end_vertex(s.edge)};
      } else {
        point = {s.edge, t, VertexId()};
      }
      return true;
    }
    remaining -= s.length;
  }
  return false;
}

}  // namespace anatomesh::remeshing
