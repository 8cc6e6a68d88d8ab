// Topology and orientation checks of a triangle surface, computed from the triangle list alone.
#include "anatomesh/verification/surface_check.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <span>
#include <string>
#include <vector>

#include <tbb/parallel_for.h>

#include "anatomesh/core/error.h"
#include "anatomesh/verification/winding_number.h"

#include "exact_predicates.h"
#include "mesh_arrays.h"

namespace anatomesh {
namespace {


constexpr std::uint32_t kUnset = 0xffffffffu;

// One side of an edge: slot `slot` of live triangle `triangle` runs from vertex[slot]
// to vertex[slot+1]; `forward` says whether that is from the smaller to the larger id.
struct HalfEdge {
  std::uint64_t key;
  std::uint32_t triangle;
  std::uint8_t slot;
  bool forward;
};

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

// The checks over a triangle list: indices into `positions`, `live.ids` naming the triangles in
// the examples.
SurfaceCheckReport check_triangle_list(std::span<const Vector3> positions, const verification_detail::LiveTriangles& live) {
  SurfaceCheckReport report;
  const auto& triangles = live.vertices;
  const std::size_t face_count = triangles.size();
  const auto vertex_slots = static_cast<std::uint32_t>(positions.size());
  report.triangle_count = face_count;
  if (face_count == 0) return report;

  std::vector<char> referenced(vertex_slots, 0);
  Vector3 low = positions[triangles[0][0]], high = low;
  for (const auto& t : triangles) {
    for (std::uint32_t v : t) {
      if (!referenced[v]) {
        referenced[v] = 1;
        ++report.vertex_count;
        low = component_min(low, positions[v]);
        high = component_max(high, positions[v]);
      }
    }
  }

  // Degenerate and duplicate triangles.
  constexpr std::size_t kExamples = SurfaceCheckReport::kExampleCount;
  // Each triangle as its sorted vertices and its position in the live list.
  std::vector<std::pair<TriangleVertices, std::uint32_t>> sorted_triangles(face_count);
  for (std::size_t f = 0; f < face_count; ++f) {
    const auto& t = triangles[f];
    const Vector3& p0 = positions[t[0]];
    const Vector3& p1 = positions[t[1]];
    const Vector3& p2 = positions[t[2]];
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0] || exact::collinear(p0, p1, p2)) {
      if (report.degenerate_triangle_count++ < kExamples) report.degenerate_triangle_examples.push_back(live.ids[f]);
    }
    report.area_mm2 += 0.5 * norm(cross(p1 - p0, p2 - p0));
    sorted_triangles[f] = {t, static_cast<std::uint32_t>(f)};
    std::sort(sorted_triangles[f].first.begin(), sorted_triangles[f].first.end());
  }
  std::sort(sorted_triangles.begin(), sorted_triangles.end());
  for (std::size_t f = 1; f < face_count; ++f) {
    if (sorted_triangles[f].first == sorted_triangles[f - 1].first) {
      ++report.duplicate_triangle_count;
      report.duplicate_triangle_examples.push_back(live.ids[sorted_triangles[f].second]);
    }
  }
  std::sort(report.duplicate_triangle_examples.begin(), report.duplicate_triangle_examples.end());
  if (report.duplicate_triangle_examples.size() > kExamples) report.duplicate_triangle_examples.resize(kExamples);

  // Edges: sort the half-edges so that the sides of one edge are adjacent.
  std::vector<HalfEdge> half_edges;
  half_edges.reserve(3 * face_count);
  for (std::size_t f = 0; f < face_count; ++f) {
    for (std::uint8_t slot = 0; slot < 3; ++slot) {
      const std::uint32_t a = triangles[f][slot], b = triangles[f][(slot + 1) % 3];
      if (a == b) continue;  // a repeated vertex spans no edge
      half_edges.push_back({edge_key(a, b), static_cast<std::uint32_t>(f), slot, a < b});
    }
  }
  std::sort(half_edges.begin(), half_edges.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.key != y.key ? x.key < y.key : x.triangle < y.triangle;
  });

  // Corners (3f + slot) of one vertex are united across every two-sided edge; the corners
  // of a vertex then form one set per fan, so several sets mean a pinch point.
  DisjointSets fans(3 * face_count);
  DisjointSets components(face_count);
  std::vector<char> on_non_manifold_edge(vertex_slots, 0);
  std::vector<std::size_t> boundary_runs;  // index of the half-edge of each boundary edge
  bool consistent = true;
  auto corner_at = [&](const HalfEdge& h, std::uint32_t vertex) {
    const std::uint32_t from = triangles[h.triangle][h.slot];
    return 3 * h.triangle + (from == vertex ? h.slot : (h.slot + 1) % 3);
  };
  for (std::size_t begin = 0; begin < half_edges.size();) {
    std::size_t end = begin + 1;
    while (end < half_edges.size() && half_edges[end].key == half_edges[begin].key) ++end;
    const std::size_t sides = end - begin;
    const auto u = static_cast<std::uint32_t>(half_edges[begin].key >> 32);
    const auto w = static_cast<std::uint32_t>(half_edges[begin].key & 0xffffffffu);
    ++report.edge_count;
    for (std::size_t h = begin + 1; h < end; ++h) components.unite(half_edges[begin].triangle, half_edges[h].triangle);
    if (sides == 1) {
      if (report.boundary_edge_count++ < kExamples) report.boundary_edge_examples.emplace_back(u, w);
      boundary_runs.push_back(begin);
    } else if (sides == 2) {
      const HalfEdge& first = half_edges[begin];
      const HalfEdge& second = half_edges[begin + 1];
      if (first.forward == second.forward) consistent = false;
      fans.unite(corner_at(first, u), corner_at(second, u));
      fans.unite(corner_at(first, w), corner_at(second, w));
    } else {
      if (report.non_manifold_edge_count++ < kExamples) report.non_manifold_edge_examples.emplace_back(u, w);
      on_non_manifold_edge[u] = on_non_manifold_edge[w] = 1;
    }
    begin = end;
  }
  report.consistently_oriented = consistent;

  // Pinch points: a vertex whose corners fall into more than one fan.
  std::vector<std::uint32_t> first_fan(vertex_slots, kUnset);
  std::vector<char> non_manifold_vertex(on_non_manifold_edge);
  for (std::size_t f = 0; f < face_count; ++f) {
    for (std::uint32_t slot = 0; slot < 3; ++slot) {
      const std::uint32_t v = triangles[f][slot];
      const std::uint32_t fan = fans.find(static_cast<std::uint32_t>(3 * f + slot));
      if (first_fan[v] == kUnset) {
        first_fan[v] = fan;
      } else if (first_fan[v] != fan) {
        non_manifold_vertex[v] = 1;
      }
    }
  }
  for (std::uint32_t v = 0; v < vertex_slots; ++v) {
    if (!non_manifold_vertex[v]) continue;
    if (report.non_manifold_vertex_count++ < kExamples) report.non_manifold_vertex_examples.push_back(v);
  }
  report.manifold = report.non_manifold_edge_count == 0 && report.non_manifold_vertex_count == 0;
  report.closed = report.boundary_edge_count == 0;

  // Components and their Euler characteristics, boundary loops and signed volumes.
  std::vector<std::uint32_t> component_of_root(face_count, kUnset);
  std::vector<std::uint32_t> component(face_count);
  for (std::size_t f = 0; f < face_count; ++f) {
    const std::uint32_t root = components.find(static_cast<std::uint32_t>(f));
    if (component_of_root[root] == kUnset) component_of_root[root] = static_cast<std::uint32_t>(report.component_count++);
    component[f] = component_of_root[root];
  }
  const std::size_t component_count = report.component_count;
  std::vector<long> faces(component_count, 0), edges(component_count, 0), vertices(component_count, 0);
  std::vector<long> boundary_loops(component_count, 0);
  std::vector<char> has_boundary(component_count, 0);
  std::vector<double> signed_volume(component_count, 0.0);
  std::vector<std::size_t> largest_face(component_count, 0);
  std::vector<double> largest_area(component_count, -1.0);
  // Volumes relative to the box centre, not the origin, to keep the cancellation small.
  const Vector3 centre = 0.5 * (low + high);
  for (std::size_t f = 0; f < face_count; ++f) {
    const auto& t = triangles[f];
    ++faces[component[f]];
    const Vector3 p0 = positions[t[0]] - centre;
    const Vector3 p1 = positions[t[1]] - centre;
    const Vector3 p2 = positions[t[2]] - centre;
    signed_volume[component[f]] += dot(p0, cross(p1, p2)) / 6.0;
    const double area = norm(cross(p1 - p0, p2 - p0));
    if (area > largest_area[component[f]]) {
      largest_area[component[f]] = area;
      largest_face[component[f]] = f;
    }
  }
  for (std::size_t begin = 0; begin < half_edges.size();) {
    std::size_t end = begin + 1;
    while (end < half_edges.size() && half_edges[end].key == half_edges[begin].key) ++end;
    ++edges[component[half_edges[begin].triangle]];
    begin = end;
  }
  // A vertex normally lies in one component; a vertex pinching two components counts in both.
  std::vector<std::uint32_t> vertex_component(vertex_slots, kUnset);
  std::vector<std::uint64_t> extra_memberships;
  for (std::size_t f = 0; f < face_count; ++f) {
    for (std::uint32_t v : triangles[f]) {
      if (vertex_component[v] == kUnset) {
        vertex_component[v] = component[f];
        ++vertices[component[f]];
      } else if (vertex_component[v] != component[f]) {
        extra_memberships.push_back((static_cast<std::uint64_t>(v) << 32) | component[f]);
      }
    }
  }
  std::sort(extra_memberships.begin(), extra_memberships.end());
  extra_memberships.erase(std::unique(extra_memberships.begin(), extra_memberships.end()), extra_memberships.end());
  for (std::uint64_t membership : extra_memberships) ++vertices[membership & 0xffffffffu];

  // Boundary loops: boundary edges connected through their end vertices.
  DisjointSets loops(vertex_slots);
  for (std::size_t run : boundary_runs) {
    loops.unite(static_cast<std::uint32_t>(half_edges[run].key >> 32),
                static_cast<std::uint32_t>(half_edges[run].key & 0xffffffffu));
  }
  std::vector<std::uint64_t> loop_of_component;
  for (std::size_t run : boundary_runs) {
    const std::uint32_t c = component[half_edges[run].triangle];
    has_boundary[c] = 1;
    loop_of_component.push_back((static_cast<std::uint64_t>(c) << 32) |
                                loops.find(static_cast<std::uint32_t>(half_edges[run].key >> 32)));
  }
  std::sort(loop_of_component.begin(), loop_of_component.end());
  loop_of_component.erase(std::unique(loop_of_component.begin(), loop_of_component.end()), loop_of_component.end());
  for (std::uint64_t entry : loop_of_component) ++boundary_loops[entry >> 32];

  report.euler_characteristic = static_cast<long>(report.vertex_count) - static_cast<long>(report.edge_count) +
                                static_cast<long>(face_count);
  if (report.manifold && report.consistently_oriented) {
    long genus = 0;
    for (std::size_t c = 0; c < component_count; ++c) {
      genus += (2 - (vertices[c] - edges[c] + faces[c]) - boundary_loops[c]) / 2;
    }
    report.genus = static_cast<int>(genus);
  } else {
    report.genus = -1;
  }

  // Orientation: a closed component with positive volume faces out of the object; one with
  // negative volume is right only as the wall of a cavity, i.e. when the point just behind its
  // largest triangle (inside, by its orientation) lies inside the whole object — winding number
  // 1 — rather than outside it.
  bool any_closed = false, all_outward = true;
  std::vector<std::size_t> cavity_candidates;
  for (std::size_t c = 0; c < component_count; ++c) {
    if (has_boundary[c]) continue;
    any_closed = true;
    report.enclosed_volume_mm3 += signed_volume[c];
    if (!(signed_volume[c] > 0.0)) cavity_candidates.push_back(c);
  }
  std::vector<char> cavity_ok(cavity_candidates.size(), 0);
  tbb::parallel_for(std::size_t{0}, cavity_candidates.size(), [&](std::size_t i) {
    const auto& t = triangles[largest_face[cavity_candidates[i]]];
    const Vector3 p0 = positions[t[0]], p1 = positions[t[1]], p2 = positions[t[2]];
    const Vector3 normal = cross(p1 - p0, p2 - p0);
    const double length = norm(normal);
    if (!(length > 0.0)) return;
    const Vector3 behind = (p0 + p1 + p2) / 3.0 - (1e-3 * std::sqrt(0.5 * length) / length) * normal;
    cavity_ok[i] = std::lround(winding_number(positions, triangles, behind)) == 1;
  });
  for (char ok : cavity_ok) all_outward = all_outward && ok;
  report.cavity_count = cavity_candidates.size();
  report.outward = report.consistently_oriented && any_closed && report.enclosed_volume_mm3 > 0.0 && all_outward;
  return report;
}

}  // namespace

SurfaceCheckReport check_surface(const SurfaceMesh& mesh) {
  return check_triangle_list(mesh.positions(), verification_detail::live_triangles(mesh));
}

SurfaceCheckReport check_surface(std::span<const Vector3> positions, std::span<const TriangleVertices> triangles) {
  verification_detail::LiveTriangles live;
  live.ids.resize(triangles.size());
  std::iota(live.ids.begin(), live.ids.end(), 0u);
  live.vertices.assign(triangles.begin(), triangles.end());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (const std::uint32_t v : triangles[t]) {
      if (v >= positions.size()) {
        throw Error("check_surface: triangle " + std::to_string(t) + " names vertex " + std::to_string(v) + " of " +
                    std::to_string(positions.size()));
      }
    }
  }
  return check_triangle_list(positions, live);
}

std::map<std::int32_t, double> area_per_label(const SurfaceMesh& mesh) {
  std::map<std::int32_t, double> areas;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (mesh.is_triangle_alive(TriangleId(t))) areas[mesh.label(TriangleId(t))] += mesh.triangle_area(TriangleId(t));
  }
  return areas;
}

}  // namespace anatomesh
