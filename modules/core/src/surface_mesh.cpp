// Construction, compaction and invariant checking of the corner-table SurfaceMesh.
#include "anatomesh/core/surface_mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "anatomesh/core/error.h"

namespace anatomesh {
namespace {

std::string describe_edge(const std::vector<Vector3>& positions, std::uint32_t a, std::uint32_t b) {
  std::ostringstream text;
  const Vector3& pa = positions[a];
  const Vector3& pb = positions[b];
  text << "edge (" << a << ", " << b << ") at (" << pa.x << ", " << pa.y << ", " << pa.z << ")-(" << pb.x << ", "
       << pb.y << ", " << pb.z << ")";
  return text.str();
}

}  // namespace

SurfaceMesh SurfaceMesh::from_triangles(std::vector<Vector3> positions, const std::vector<TriangleVertices>& triangles,
                                        std::vector<std::int32_t> labels, const std::string& source) {
  const std::size_t input_vertex_count = positions.size();
  if (triangles.size() >= std::numeric_limits<std::uint32_t>::max() / 3 ||
      input_vertex_count >= std::numeric_limits<std::uint32_t>::max()) {
    throw Error(source + ": too many elements for 32-bit indices");
  }
  if (!labels.empty() && labels.size() != triangles.size()) {
    throw Error(source + ": " + std::to_string(labels.size()) + " labels for " + std::to_string(triangles.size()) +
                " triangles");
  }
  if (labels.empty()) labels.assign(triangles.size(), 0);

  // Validate indices and drop unreferenced vertices (scanned point sets often carry some).
  std::vector<std::uint32_t> new_index(input_vertex_count, kNoVertex);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const auto& tri = triangles[t];
    for (int i = 0; i < 3; ++i) {
      if (tri[i] >= input_vertex_count) {
        throw Error(source + ": triangle " + std::to_string(t) + " references vertex " + std::to_string(tri[i]) +
                    ", but there are only " + std::to_string(input_vertex_count) + " vertices");
      }
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
      throw Error(source + ": triangle " + std::to_string(t) + " repeats a vertex (" + std::to_string(tri[0]) + ", " +
                  std::to_string(tri[1]) + ", " + std::to_string(tri[2]) + ")");
    }
    for (int i = 0; i < 3; ++i) new_index[tri[i]] = 0;
  }
  std::uint32_t kept = 0;
  for (std::size_t v = 0; v < input_vertex_count; ++v) {
    if (new_index[v] != kNoVertex) {
      new_index[v] = kept;
      positions[kept] = positions[v];
      ++kept;
    }
  }
  positions.resize(kept);
  for (const Vector3& p : positions) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      throw Error(source + ": a vertex has a non-finite coordinate");
    }
  }

  SurfaceMesh mesh;
  mesh.dropped_vertex_count_ = static_cast<std::uint32_t>(input_vertex_count - kept);
  mesh.positions_ = std::move(positions);
  mesh.labels_ = std::move(labels);
  const std::size_t corner_count = 3 * triangles.size();
  mesh.corner_vertex_.resize(corner_count);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (int i = 0; i < 3; ++i) mesh.corner_vertex_[3 * t + i] = new_index[triangles[t][i]];
  }
  mesh.opposite_.assign(corner_count, Corner::invalid());
  mesh.edge_tags_.assign(corner_count, 0);
  mesh.vertex_tags_.assign(kept, 0);
  mesh.vertex_corner_.assign(kept, Corner::invalid());

  // Match the two corners facing each edge: bucket corners by the smaller vertex of their
  // opposite edge (compressed rows), then pair within each small bucket. Linear time, and far
  // faster than a hash map of edges on million-triangle surfaces.
  std::vector<std::uint32_t> bucket_start(kept + 1, 0);
  auto edge_of = [&](std::uint32_t c) {
    const std::uint32_t a = mesh.corner_vertex_[next(Corner(c)).index()];
    const std::uint32_t b = mesh.corner_vertex_[prev(Corner(c)).index()];
    return std::pair{a, b};
  };
  for (std::uint32_t c = 0; c < corner_count; ++c) {
    const auto [a, b] = edge_of(c);
    ++bucket_start[std::min(a, b) + 1];
  }
  for (std::uint32_t v = 0; v < kept; ++v) bucket_start[v + 1] += bucket_start[v];
  std::vector<std::uint32_t> bucket(corner_count);
  {
    std::vector<std::uint32_t> fill(bucket_start.begin(), bucket_start.end() - 1);
    for (std::uint32_t c = 0; c < corner_count; ++c) {
      const auto [a, b] = edge_of(c);
      bucket[fill[std::min(a, b)]++] = c;
    }
  }
  for (std::uint32_t v = 0; v < kept; ++v) {
    for (std::uint32_t i = bucket_start[v]; i < bucket_start[v + 1]; ++i) {
      const std::uint32_t c = bucket[i];
      if (mesh.opposite_[c].valid()) continue;
      const auto [a, b] = edge_of(c);
      const std::uint32_t other_end = std::max(a, b);
      std::uint32_t match = Corner::kInvalidValue;
      int sharing = 1;
      for (std::uint32_t j = i + 1; j < bucket_start[v + 1]; ++j) {
        const std::uint32_t d = bucket[j];
        const auto [da, db] = edge_of(d);
        if (std::max(da, db) != other_end) continue;
        ++sharing;
        if (sharing > 2) {
          throw Error(source + ": non-manifold " + describe_edge(mesh.positions_, a, b) + " is shared by more than two triangles (" +
                      std::to_string(c / 3) + ", " + std::to_string(match / 3) + ", " + std::to_string(d / 3) + ", ...)");
        }
        if (da == a) {
          throw Error(source + ": triangles " + std::to_string(c / 3) + " and " + std::to_string(d / 3) +
                      " have inconsistent orientation across " + describe_edge(mesh.positions_, a, b));
        }
        match = d;
      }
      if (match != Corner::kInvalidValue) {
        mesh.opposite_[c] = Corner(match);
        mesh.opposite_[match] = Corner(c);
      }
    }
  }
  for (std::uint32_t c = 0; c < corner_count; ++c) {
    if (!mesh.opposite_[c].valid()) mesh.edge_tags_[c] |= kEdgeBoundary;
    mesh.vertex_corner_[mesh.corner_vertex_[c]] = Corner(c);
  }
  for (std::uint32_t v = 0; v < kept; ++v) mesh.repair_vertex_corner(VertexId(v));
  mesh.update_topology_tags();
  return mesh;
}

void SurfaceMesh::repair_vertex_corner(VertexId v) {
  // Walk backwards (across the edge vertex(prev(c))-vertex(c)) until the fan opens or closes.
  const Corner start = vertex_corner_[v.index()];
  if (!start.valid()) return;
  Corner c = start;
  while (true) {
    const Corner across = opposite_[next(c).index()];
    if (!across.valid()) break;
    const Corner previous = next(across);
    if (previous == start) break;  // closed fan: any corner will do
    c = previous;
  }
  vertex_corner_[v.index()] = c;
}

int SurfaceMesh::valence(VertexId v) const {
  int count = 0;
  for_each_corner_around(v, [&](Corner) { ++count; });
  return count;
}

void SurfaceMesh::update_topology_tags() {
  std::vector<std::uint32_t> corner_count(positions_.size(), 0);
  for (std::uint32_t c = 0; c < corner_vertex_.size(); ++c) {
    if (corner_vertex_[c] == kNoVertex) continue;
    ++corner_count[corner_vertex_[c]];
    if (opposite_[c].valid()) {
      edge_tags_[c] &= static_cast<std::uint8_t>(~kEdgeBoundary);
    } else {
      edge_tags_[c] |= kEdgeBoundary;
    }
  }
  for (std::uint32_t v = 0; v < positions_.size(); ++v) {
    if (!vertex_corner_[v].valid()) continue;
    std::uint8_t tags = vertex_tags_[v] & static_cast<std::uint8_t>(~(kVertexBoundary | kVertexNonManifold));
    if (is_boundary_vertex(VertexId(v))) tags |= kVertexBoundary;
    if (static_cast<std::uint32_t>(valence(VertexId(v))) != corner_count[v]) tags |= kVertexNonManifold;
    vertex_tags_[v] = tags;
  }
}

void SurfaceMesh::set_edge_tags(Corner c, std::uint8_t tags) {
  edge_tags_[c.index()] = tags;
  const Corner o = opposite_[c.index()];
  if (o.valid()) edge_tags_[o.index()] = tags;
}

Vector3 SurfaceMesh::triangle_normal_unnormalized(TriangleId t) const {
  const std::uint32_t* v = &corner_vertex_[3 * t.index()];
  const Vector3& p0 = positions_[v[0]];
  return cross(positions_[v[1]] - p0, positions_[v[2]] - p0);
}

double SurfaceMesh::triangle_area(TriangleId t) const { return 0.5 * norm(triangle_normal_unnormalized(t)); }

std::array<Vector3, 2> SurfaceMesh::bounding_box() const {
  const double big = std::numeric_limits<double>::infinity();
  Vector3 low{big, big, big};
  Vector3 high{-big, -big, -big};
  for (std::uint32_t v = 0; v < positions_.size(); ++v) {
    if (!vertex_corner_[v].valid()) continue;
    low = component_min(low, positions_[v]);
    high = component_max(high, positions_[v]);
  }
  return {low, high};
}

double SurfaceMesh::bounding_box_diagonal() const {
  if (vertex_count() == 0) return 0.0;
  const auto box = bounding_box();
  return distance(box[0], box[1]);
}

VertexId SurfaceMesh::add_vertex(const Vector3& p, std::uint8_t tags) {
  if (!free_vertices_.empty()) {
    const std::uint32_t v = free_vertices_.back();
    free_vertices_.pop_back();
    positions_[v] = p;
    vertex_tags_[v] = tags;
    vertex_corner_[v] = Corner::invalid();  // set by the caller once a triangle uses it
    return VertexId(v);
  }
  positions_.push_back(p);
  vertex_tags_.push_back(tags);
  vertex_corner_.push_back(Corner::invalid());
  return VertexId(static_cast<std::uint32_t>(positions_.size() - 1));
}

TriangleId SurfaceMesh::add_triangle(const TriangleVertices& v, std::int32_t label) {
  std::uint32_t t;
  if (!free_triangles_.empty()) {
    t = free_triangles_.back();
    free_triangles_.pop_back();
    labels_[t] = label;
  } else {
    t = static_cast<std::uint32_t>(labels_.size());
    labels_.push_back(label);
    corner_vertex_.resize(corner_vertex_.size() + 3);
    opposite_.resize(opposite_.size() + 3);
    edge_tags_.resize(edge_tags_.size() + 3);
  }
  for (int i = 0; i < 3; ++i) {
    corner_vertex_[3 * t + i] = v[i];
    opposite_[3 * t + i] = Corner::invalid();
    edge_tags_[3 * t + i] = 0;
  }
  return TriangleId(t);
}

void SurfaceMesh::delete_triangle(TriangleId t) {
  for (int i = 0; i < 3; ++i) {
    const std::uint32_t c = 3 * t.index() + i;
    corner_vertex_[c] = kNoVertex;
    opposite_[c] = Corner::invalid();
  }
  free_triangles_.push_back(t.index());
}

void SurfaceMesh::delete_vertex(VertexId v) {
  vertex_corner_[v.index()] = Corner::invalid();
  vertex_tags_[v.index()] = 0;
  free_vertices_.push_back(v.index());
}

void SurfaceMesh::link(Corner a, Corner b) {
  if (a.valid()) opposite_[a.index()] = b;
  if (b.valid()) opposite_[b.index()] = a;
}

std::vector<std::uint32_t> SurfaceMesh::compact() {
  std::vector<std::uint32_t> vertex_map(positions_.size(), kNoVertex);
  std::uint32_t vertex_total = 0;
  for (std::uint32_t v = 0; v < positions_.size(); ++v) {
    if (!vertex_corner_[v].valid()) continue;
    vertex_map[v] = vertex_total;
    positions_[vertex_total] = positions_[v];
    vertex_tags_[vertex_total] = vertex_tags_[v];
    ++vertex_total;
  }
  std::vector<std::uint32_t> corner_map(corner_vertex_.size(), Corner::kInvalidValue);
  std::uint32_t triangle_total = 0;
  for (std::uint32_t t = 0; t < labels_.size(); ++t) {
    if (corner_vertex_[3 * t] == kNoVertex) continue;
    for (int i = 0; i < 3; ++i) corner_map[3 * t + i] = 3 * triangle_total + i;
    ++triangle_total;
  }
  for (std::uint32_t t = 0; t < labels_.size(); ++t) {
    if (corner_vertex_[3 * t] == kNoVertex) continue;
    const std::uint32_t target = corner_map[3 * t] / 3;
    labels_[target] = labels_[t];
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t c = 3 * t + i;
      const std::uint32_t d = 3 * target + i;
      corner_vertex_[d] = vertex_map[corner_vertex_[c]];
      const Corner o = opposite_[c];
      opposite_[d] = o.valid() ? Corner(corner_map[o.index()]) : Corner::invalid();
      edge_tags_[d] = edge_tags_[c];
    }
  }
  positions_.resize(vertex_total);
  vertex_tags_.resize(vertex_total);
  labels_.resize(triangle_total);
  corner_vertex_.resize(3 * triangle_total);
  opposite_.resize(3 * triangle_total);
  edge_tags_.resize(3 * triangle_total);
  // Keep each vertex's chosen corner (it encodes the boundary convention).
  std::vector<Corner> new_vertex_corner(vertex_total, Corner::invalid());
  for (std::uint32_t v = 0; v < vertex_map.size(); ++v) {
    if (vertex_map[v] == kNoVertex) continue;
    new_vertex_corner[vertex_map[v]] = Corner(corner_map[vertex_corner_[v].index()]);
  }
  vertex_corner_ = std::move(new_vertex_corner);
  free_vertices_.clear();
  free_triangles_.clear();
  return vertex_map;
}

std::vector<TriangleVertices> SurfaceMesh::triangle_list() const {
  std::vector<TriangleVertices> list;
  list.reserve(triangle_count());
  for (std::uint32_t t = 0; t < labels_.size(); ++t) {
    if (corner_vertex_[3 * t] != kNoVertex) list.push_back(triangle(TriangleId(t)));
  }
  return list;
}

std::string SurfaceMesh::validate() const {
  const std::size_t vertex_slots = positions_.size();
  const std::size_t triangle_slots = labels_.size();
  if (vertex_corner_.size() != vertex_slots || vertex_tags_.size() != vertex_slots) return "vertex columns differ in size";
  if (corner_vertex_.size() != 3 * triangle_slots || opposite_.size() != 3 * triangle_slots ||
      edge_tags_.size() != 3 * triangle_slots) {
    return "corner columns differ in size from 3 x triangle count";
  }
  auto corner_name = [](std::uint32_t c) {
    return "corner " + std::to_string(c) + " (triangle " + std::to_string(c / 3) + ")";
  };
  std::vector<std::uint32_t> corners_at(vertex_slots, 0);
  for (std::uint32_t t = 0; t < triangle_slots; ++t) {
    const std::uint32_t* v = &corner_vertex_[3 * t];
    if (v[0] == kNoVertex) {
      if (v[1] != kNoVertex || v[2] != kNoVertex) return "triangle " + std::to_string(t) + " is half deleted";
      continue;
    }
    for (int i = 0; i < 3; ++i) {
      if (v[i] >= vertex_slots) return corner_name(3 * t + i) + " references vertex " + std::to_string(v[i]) + " out of range";
      if (!vertex_corner_[v[i]].valid()) return corner_name(3 * t + i) + " references deleted vertex " + std::to_string(v[i]);
      ++corners_at[v[i]];
    }
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) return "triangle " + std::to_string(t) + " repeats a vertex";
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t c = 3 * t + i;
      const Corner o = opposite_[c];
      const bool tagged_boundary = (edge_tags_[c] & kEdgeBoundary) != 0;
      if (!o.valid()) {
        if (!tagged_boundary) return corner_name(c) + " faces a boundary edge not tagged boundary";
        continue;
      }
      if (tagged_boundary) return corner_name(c) + " faces an interior edge tagged boundary";
      if (o.index() >= corner_vertex_.size() || corner_vertex_[o.index()] == kNoVertex) {
        return corner_name(c) + " is opposite a deleted or out-of-range corner";
      }
      if (opposite_[o.index()] != Corner(c)) return corner_name(c) + ": opposite is not symmetric";
      if (o.index() / 3 == t) return corner_name(c) + " is opposite a corner of its own triangle";
      const std::uint32_t a = corner_vertex_[next(Corner(c)).index()];
      const std::uint32_t b = corner_vertex_[prev(Corner(c)).index()];
      if (corner_vertex_[next(o).index()] != b || corner_vertex_[prev(o).index()] != a) {
        return corner_name(c) + " and its opposite " + corner_name(o.index()) + " do not share their edge in reverse";
      }
      if (edge_tags_[o.index()] != edge_tags_[c]) return corner_name(c) + ": edge tags differ on the two sides";
    }
  }
  for (std::uint32_t v = 0; v < vertex_slots; ++v) {
    const Corner c = vertex_corner_[v];
    if (!c.valid()) continue;
    if (c.index() >= corner_vertex_.size() || corner_vertex_[c.index()] != v) {
      return "vertex " + std::to_string(v) + ": its corner does not belong to it";
    }
    if (corners_at[v] == 0) return "vertex " + std::to_string(v) + " is alive but unused";
    if (opposite_[next(c).index()].valid()) {
      // Not a fan start, so the fan must be closed: walking forward returns to c.
      Corner current = c;
      std::uint32_t steps = 0;
      while (true) {
        const Corner across = opposite_[prev(current).index()];
        if (!across.valid()) return "vertex " + std::to_string(v) + ": its corner is not the start of its open fan";
        current = prev(across);
        if (current == c) break;
        if (++steps > corners_at[v]) return "vertex " + std::to_string(v) + ": its fan does not close";
      }
    }
    const std::uint32_t fan = static_cast<std::uint32_t>(valence(VertexId(v)));
    const bool non_manifold = fan != corners_at[v];
    if (non_manifold != ((vertex_tags_[v] & kVertexNonManifold) != 0)) {
      return "vertex " + std::to_string(v) + ": non-manifold tag disagrees with its fans (" + std::to_string(fan) + " of " +
             std::to_string(corners_at[v]) + " corners)";
    }
    if (is_boundary_vertex(VertexId(v)) != ((vertex_tags_[v] & kVertexBoundary) != 0)) {
      return "vertex " + std::to_string(v) + ": boundary tag disagrees with its fan";
    }
  }
  for (std::uint32_t v : free_vertices_) {
    if (v >= vertex_slots || vertex_corner_[v].valid()) return "free list holds live vertex " + std::to_string(v);
  }
  for (std::uint32_t t : free_triangles_) {
    if (t >= triangle_slots || corner_vertex_[3 * t] != kNoVertex) return "free list holds live triangle " + std::to_string(t);
  }
  return {};
}

}  // namespace anatomesh
