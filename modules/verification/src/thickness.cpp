// Widths along the inward vertex normals, through CGAL's AABB tree, in parallel with TBB.
#include "anatomesh/verification/thickness.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "anatomesh/core/error.h"
#include "anatomesh/core/timer.h"

namespace anatomesh {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Segment = Kernel::Segment_3;
using Triangle = Kernel::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

constexpr double kNotFound = std::numeric_limits<double>::infinity();

Point to_point(const Vector3& p) { return {p.x, p.y, p.z}; }

// One surface ready for the queries: its live triangles in CGAL's form and their vertex slots in
// the same order.
struct RaySurface {
  std::vector<Triangle> triangles;
  std::vector<TriangleVertices> vertices;

  explicit RaySurface(const SurfaceMesh& mesh) {
    triangles.reserve(mesh.triangle_count());
    vertices.reserve(mesh.triangle_count());
    for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
      if (!mesh.is_triangle_alive(TriangleId(t))) continue;
      const TriangleVertices v = mesh.triangle(TriangleId(t));
      triangles.emplace_back(to_point(mesh.position(VertexId(v[0]))), to_point(mesh.position(VertexId(v[1]))),
                             to_point(mesh.position(VertexId(v[2]))));
      vertices.push_back(v);
    }
  }
};

// The unit outward (area-weighted) normal of each vertex slot, zero where there is none. Only the
// first surface's are needed: both rays of a vertex go along them.
std::vector<Vector3> unit_vertex_normals(const SurfaceMesh& mesh) {
  std::vector<Vector3> normals(mesh.vertex_slot_count(), Vector3{});
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    const TriangleVertices v = mesh.triangle(TriangleId(t));
    const Vector3 &a = mesh.position(VertexId(v[0])), &b = mesh.position(VertexId(v[1])), &c = mesh.position(VertexId(v[2]));
    const Vector3 twice_area_normal = cross(b - a, c - a);
    for (std::uint32_t w : v) normals[w] += twice_area_normal;
  }
  for (Vector3& n : normals) {
    const double length = norm(n);
    n = length > 0.0 ? n / length : Vector3{};
  }
  return normals;
}

// The distance from vertex v of `surface` along -outward to the nearest triangle not at v,
// within `reach`; kNotFound when there is none.
double far_side(const RaySurface& surface, const Tree& tree, std::uint32_t v, const Vector3& position, const Vector3& outward,
                double reach, std::vector<Tree::Intersection_and_primitive_id<Segment>::Type>& hits) {
  if (outward == Vector3{}) return kNotFound;
  const Point origin = to_point(position);
  const Segment segment(origin, to_point(position - reach * outward));
  hits.clear();
  tree.all_intersections(segment, std::back_inserter(hits));
  double nearest = kNotFound;
  for (const auto& [intersection, id] : hits) {
    const TriangleVertices& w = surface.vertices[static_cast<std::size_t>(id - surface.triangles.begin())];
    if (w[0] == v || w[1] == v || w[2] == v) continue;
    // A segment lying in the triangle's plane meets it in a segment: its nearer end counts.
    double squared = kNotFound;
    if (const Point* point = boost::get<Point>(&intersection)) {
      squared = CGAL::squared_distance(origin, *point);
    } else if (const Segment* overlap = boost::get<Segment>(&intersection)) {
      squared = std::min(CGAL::squared_distance(origin, overlap->source()), CGAL::squared_distance(origin, overlap->target()));
    }
    if (squared > 0.0) nearest = std::min(nearest, std::sqrt(squared));
  }
  return nearest;
}

double mean_edge_length(const SurfaceMesh& mesh) {
  double sum = 0.0;
  std::size_t count = 0;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    const TriangleVertices v = mesh.triangle(TriangleId(t));
    for (int i = 0; i < 3; ++i) sum += distance(mesh.position(VertexId(v[i])), mesh.position(VertexId(v[(i + 1) % 3])));
    count += 3;
  }
  return count > 0 ? sum / static_cast<double>(count) : 0.0;
}

}  // namespace

ThicknessReport measure_thickness_kept(const SurfaceMesh& before, const SurfaceMesh& after, const ThicknessCheckOptions& options) {
  const Stopwatch stopwatch;
  if (before.vertex_slot_count() != after.vertex_slot_count() || before.triangle_slot_count() != after.triangle_slot_count()) {
    throw Error("thickness: the two surfaces must have the same vertices and triangles (" + std::to_string(before.vertex_slot_count()) +
                " and " + std::to_string(after.vertex_slot_count()) + " vertex slots, " + std::to_string(before.triangle_slot_count()) +
                " and " + std::to_string(after.triangle_slot_count()) + " triangle slots)");
  }
  if (!(options.fraction >= 0.0 && options.fraction <= 1.0)) {
    throw Error("thickness: the fraction must be in [0, 1], got " + std::to_string(options.fraction));
  }
  ThicknessReport report;
  report.bound = 0.5 * (1.0 - options.fraction);
  report.search_mm = options.search_mm > 0.0 ? options.search_mm : 8.0 * mean_edge_length(before);
  if (!(report.search_mm > 0.0)) return report;
  const RaySurface first(before), second(after);
  const std::vector<Vector3> outward = unit_vertex_normals(before);
  Tree first_tree(first.triangles.begin(), first.triangles.end());
  Tree second_tree(second.triangles.begin(), second.triangles.end());
  // CGAL builds lazily, and that is not thread-safe: both trees are built before the queries.
  first_tree.build();
  second_tree.build();
  const std::uint32_t vertex_slots = before.vertex_slot_count();
  std::vector<double> width_before(vertex_slots, kNotFound), width_after(vertex_slots, kNotFound);
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, vertex_slots, 512), [&](const tbb::blocked_range<std::uint32_t>& range) {
    std::vector<Tree::Intersection_and_primitive_id<Segment>::Type> hits;
    for (std::uint32_t v = range.begin(); v != range.end(); ++v) {
      if (!before.is_vertex_alive(VertexId(v))) continue;
      width_before[v] = far_side(first, first_tree, v, before.position(VertexId(v)), outward[v], report.search_mm, hits);
      // Only where a thin part was: elsewhere nothing is promised.
      if (width_before[v] < kNotFound) {
        width_after[v] = far_side(second, second_tree, v, after.position(VertexId(v)), outward[v], report.search_mm, hits);
      }
    }
  });
  std::vector<double> width_ratios;
  double thinnest_before = kNotFound, thinnest_after = kNotFound;
  const double allowed = report.bound * (1.0 + 1e-6);
  for (std::uint32_t v = 0; v < vertex_slots; ++v) {
    if (!(width_before[v] < kNotFound)) continue;
    const double inward = -dot(after.position(VertexId(v)) - before.position(VertexId(v)), outward[v]);
    const double inward_ratio = inward / width_before[v];
    if (inward_ratio > allowed) ++report.vertices_over_bound;
    if (inward_ratio > report.max_inward_ratio) {
      report.max_inward_ratio = inward_ratio;
      report.worst_point = after.position(VertexId(v));
    }
    thinnest_before = std::min(thinnest_before, width_before[v]);
    thinnest_after = std::min(thinnest_after, width_after[v]);
    width_ratios.push_back(width_after[v] < kNotFound ? width_after[v] / width_before[v] : 1.0);
  }
  report.thin_vertex_count = width_ratios.size();
  if (!width_ratios.empty()) {
    const auto percentile = width_ratios.begin() + static_cast<std::ptrdiff_t>(width_ratios.size() / 100);
    std::nth_element(width_ratios.begin(), percentile, width_ratios.end());
    report.first_percentile_width_ratio = *percentile;
  }
  report.thinnest_before_mm = thinnest_before < kNotFound ? thinnest_before : 0.0;
  report.thinnest_after_mm = thinnest_after < kNotFound ? thinnest_after : 0.0;
  report.seconds = stopwatch.seconds();
  return report;
}

}  // namespace anatomesh
