// Dense two-sided sampling with CGAL AABB-tree queries and CGAL point-triangle distances, in
// parallel with TBB.
#include "anatomesh/verification/hausdorff.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/centroid.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "anatomesh/core/error.h"
#include "anatomesh/core/timer.h"

namespace anatomesh {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
using Point_and_primitive_id = Tree::Point_and_primitive_id;

Point to_point(const Vector3& p) { return {p.x, p.y, p.z}; }

std::vector<Triangle> to_cgal_triangles(const SurfaceMesh& mesh) {
  std::vector<Triangle> triangles;
  triangles.reserve(mesh.triangle_count());
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    const auto v = mesh.triangle(TriangleId(t));
    triangles.emplace_back(to_point(mesh.position(VertexId(v[0]))), to_point(mesh.position(VertexId(v[1]))),
                           to_point(mesh.position(VertexId(v[2]))));
  }
  return triangles;
}

int divisions(const Triangle& t, double spacing) {
  const double longest = std::sqrt(std::max({CGAL::squared_distance(t[0], t[1]), CGAL::squared_distance(t[1], t[2]),
                                             CGAL::squared_distance(t[2], t[0])}));
  return std::max(2, static_cast<int>(std::ceil(longest / spacing)));
}

std::size_t sample_count(const std::vector<Triangle>& triangles, double spacing) {
  std::size_t count = 0;
  for (const Triangle& t : triangles) {
    const auto n = static_cast<std::size_t>(divisions(t, spacing));
    count += (n + 1) * (n + 2) / 2;
  }
  return count;
}

struct SideResult {
  double max_distance = 0.0, sum = 0.0;
  std::size_t count = 0, over = 0;
  Point worst = Point(0, 0, 0);  // the sample at max_distance
};

SideResult merged(SideResult x, const SideResult& y) {
  if (y.max_distance > x.max_distance) {
    x.max_distance = y.max_distance;
    x.worst = y.worst;
  }
  x.sum += y.sum;
  x.count += y.count;
  x.over += y.over;
  return x;
}

// A ball around each triangle of the surface measured against: |p - centre| - radius is a lower
// bound on the distance from p to the triangle, which spares the exact distance to most of a
// tile's candidates.
struct Ball {
  Point centre;
  double radius = 0.0;
};

std::vector<Ball> enclosing_balls(const std::vector<Triangle>& triangles) {
  std::vector<Ball> balls;
  balls.reserve(triangles.size());
  for (const Triangle& t : triangles) {
    const Point centre = CGAL::centroid(t[0], t[1], t[2]);
    const double radius = std::sqrt(std::max({CGAL::squared_distance(centre, t[0]), CGAL::squared_distance(centre, t[1]),
                                              CGAL::squared_distance(centre, t[2])}));
    balls.push_back({centre, radius});
  }
  return balls;
}

// The triangles of the other surface whose bounding boxes meet a box: a superset of those the
// box meets, which leaves each sample's minimum exact, found without CGAL's exact box-triangle
// test (that test was a third of this measurement's instructions on the frog liver's
// computational mesh, callgrind). Stops once more than `limit` are found.
struct BoxOverlapTraversal {
  using Node = CGAL::AABB_node<CGAL::AABB_traits<Kernel, Primitive>>;
  std::vector<Iterator>& found;
  std::size_t limit;
  bool go_further() const { return found.size() <= limit; }
  void intersection(const CGAL::Bbox_3& box, const Primitive& primitive) {
    if (CGAL::do_overlap(box, primitive.datum().bbox())) found.push_back(primitive.id());
  }
  bool do_intersect(const CGAL::Bbox_3& box, const Node& node) const { return CGAL::do_overlap(box, node.bbox()); }
};

// Samples are measured in tiles: runs of consecutive samples (a triangle's grid taken block by
// block, small triangles one after another) whose bounding box stays within kTileSpan sample
// spacings, and at most kTileSamples of them. Every sample p of a tile is within u + |p - p0| of the other surface, where u is
// the distance from the tile's first sample p0 to any one triangle (the distance is
// 1-Lipschitz); so p's nearest triangle meets the tile's box grown by u + R (R the tile's reach
// from p0), and the exact minimum over the triangles that meet that box is p's exact distance.
// One box query per tile instead of one nearest-point search per sample.
constexpr int kTileDivisions = 4;
constexpr double kTileSpan = 3.0;
constexpr std::size_t kMostCandidates = 256;
constexpr std::size_t kTileSamples = 32;

struct TileMeasure {
  TileMeasure(const std::vector<Triangle>& other, const Tree& other_tree, const std::vector<Ball>& other_balls, double bound)
      : to(other), tree(other_tree), balls(other_balls), tolerance(bound) {}

  const std::vector<Triangle>& to;
  const Tree& tree;
  const std::vector<Ball>& balls;
  double tolerance;
  std::vector<Point> points;
  std::vector<std::size_t> candidates;
  std::vector<Iterator> found;
  std::size_t last_nearest = 0;  // the nearest triangle of the last sample measured
  bool has_nearest = false;
  Point_and_primitive_id hint;  // untiled: the last sample's closest point
  bool has_hint = false;
  double low[3] = {0, 0, 0}, high[3] = {0, 0, 0};
  SideResult result;

  void measured(const Point& p, double distance) {
    if (distance > result.max_distance) {
      result.max_distance = distance;
      result.worst = p;
    }
    result.sum += distance;
    ++result.count;
    if (tolerance > 0.0 && distance > tolerance) ++result.over;
  }

  // Adds p to the tile, measuring the tile first when p would take it beyond `span`.
  void add(const Point& p, double span) {
    if (span <= 0.0) {
      // Untiled: the tree's search for each sample, from the last one's closest point (a hint
      // CGAL requires to lie on the primitives; the answer is exact either way).
      hint = has_hint ? tree.closest_point_and_primitive(p, hint) : tree.closest_point_and_primitive(p);
      has_hint = true;
      measured(p, std::sqrt(CGAL::squared_distance(p, hint.first)));
      return;
    }
    if (!points.empty()) {
      double extent = 0.0;
      for (int axis = 0; axis < 3; ++axis) extent = std::max(extent, std::max(high[axis], p[axis]) - std::min(low[axis], p[axis]));
      if (extent > span || points.size() == kTileSamples) flush(span);
    }
    if (points.empty()) {
      for (int axis = 0; axis < 3; ++axis) low[axis] = high[axis] = p[axis];
    }
    for (int axis = 0; axis < 3; ++axis) {
      low[axis] = std::min(low[axis], p[axis]);
      high[axis] = std::max(high[axis], p[axis]);
    }
    points.push_back(p);
  }

  // Each sample of the tile by the tree's search, the first from `hint` (the first sample's
  // closest point); empties the tile.
  void measure_each(Point_and_primitive_id hint) {
    for (const Point& p : points) {
      hint = tree.closest_point_and_primitive(p, hint);
      measured(p, std::sqrt(CGAL::squared_distance(p, hint.first)));
    }
    last_nearest = static_cast<std::size_t>(hint.second - to.begin());
    points.clear();
  }

  void flush(double span) {
    if (points.empty()) return;
    const Point& first = points[0];
    // u: the distance to the last sample's nearest triangle when that is near (the tiles follow
    // each other over the surface); else the tree's exact nearest.
    double upper = has_nearest ? std::sqrt(CGAL::squared_distance(first, to[last_nearest])) : 0.0;
    Point_and_primitive_id nearest;
    bool searched = false;
    if (!has_nearest || upper > span) {
      nearest = tree.closest_point_and_primitive(first);
      searched = true;
      last_nearest = static_cast<std::size_t>(nearest.second - to.begin());
      has_nearest = true;
      upper = std::sqrt(CGAL::squared_distance(first, nearest.first));
    }
    if (upper > span) {
      // The other surface farther than the tile is wide: the grown box would meet many of its
      // triangles for every sample (two spheres 2 mm apart at a spacing of 0.5 mm: 3.3 s in
      // tiles, 2.2 s this way). Each sample by the tree's own search.
      measure_each(nearest);
      return;
    }
    double reach = 0.0;
    for (const Point& p : points) reach = std::max(reach, CGAL::squared_distance(first, p));
    // Grown a little beyond u + R, so that rounding in the sums cannot leave the nearest
    // triangle outside.
    const double grow = (upper + std::sqrt(reach)) * (1.0 + 1e-9) + 1e-12 * (1.0 + std::abs(low[0]) + std::abs(low[1]) + std::abs(low[2]));
    const CGAL::Bbox_3 box(low[0] - grow, low[1] - grow, low[2] - grow, high[0] + grow, high[1] + grow, high[2] + grow);
    found.clear();
    BoxOverlapTraversal traversal{found, kMostCandidates};
    tree.traversal(box, traversal);
    if (found.size() > kMostCandidates) {
      // A box that meets much of the surface (a tile over a fold): each sample by the tree's own
      // search instead.
      measure_each(searched ? nearest : tree.closest_point_and_primitive(first));
      return;
    }
    candidates.clear();
    candidates.push_back(last_nearest);
    for (const Iterator& it : found) {
      const auto index = static_cast<std::size_t>(it - to.begin());
      if (index != last_nearest) candidates.push_back(index);
    }
    std::size_t best_index = last_nearest;  // the previous sample's nearest, tried first
    for (const Point& p : points) {
      double best = CGAL::squared_distance(p, to[best_index]);
      double best_distance = std::sqrt(best);
      for (const std::size_t index : candidates) {
        if (index == best_index) continue;
        // |p - centre| >= radius + best distance: no point of the triangle is nearer.
        const Ball& ball = balls[index];
        const double limit = ball.radius + best_distance;
        if (CGAL::squared_distance(p, ball.centre) >= limit * limit) continue;
        const double d = CGAL::squared_distance(p, to[index]);
        if (d < best) {
          best = d;
          best_distance = std::sqrt(d);
          best_index = index;
        }
      }
      measured(p, best_distance);
    }
    last_nearest = best_index;
    points.clear();
  }
};

// Samples every triangle of `from` on its barycentric grid and measures the distance to `to`
// (whose tree and balls are given).
SideResult one_side(const std::vector<Triangle>& from, const std::vector<Triangle>& to, const Tree& tree,
                    const std::vector<Ball>& balls, double spacing, double tolerance) {
  // Tiles only where the samples are finer than the other surface's mean edge: a tile then meets
  // a few of its triangles. With a coarser spacing a tile's box, grown by its reach, meets many
  // (on the frog liver at a spacing of 100 mm tiles took twice the time of searching each sample).
  double edge_sum = 0.0;
  for (const Triangle& t : to) {
    edge_sum += std::sqrt(CGAL::squared_distance(t[0], t[1])) + std::sqrt(CGAL::squared_distance(t[1], t[2])) +
                std::sqrt(CGAL::squared_distance(t[2], t[0]));
  }
  const double mean_edge = edge_sum / (3.0 * static_cast<double>(to.size()));
  const double span = spacing < mean_edge ? kTileSpan * spacing : 0.0;
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, from.size(), 256), SideResult{},
      [&](const tbb::blocked_range<std::size_t>& range, SideResult result) {
        TileMeasure tiles(to, tree, balls, tolerance);
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
          const Triangle& t = from[i];
          const int n = divisions(t, spacing);
          tiles.has_hint = false;  // untiled, each triangle's first sample takes CGAL's own hint
          // Grid point (a, b) in block (a / k, b / k), the blocks one after another: a tile
          // holds nearby samples.
          for (int block_a = 0; block_a <= n; block_a += kTileDivisions) {
            for (int block_b = 0; block_a + block_b <= n; block_b += kTileDivisions) {
              for (int a = block_a; a < block_a + kTileDivisions && a <= n; ++a) {
                for (int b = block_b; b < block_b + kTileDivisions && a + b <= n; ++b) {
                  const int c = n - a - b;
                  const double wa = double(a) / n, wb = double(b) / n, wc = double(c) / n;
                  tiles.add(Point(wa * t[0].x() + wb * t[1].x() + wc * t[2].x(), wa * t[0].y() + wb * t[1].y() + wc * t[2].y(),
                                  wa * t[0].z() + wb * t[1].z() + wc * t[2].z()),
                            span);
                }
              }
            }
          }
        }
        tiles.flush(span);
        return merged(std::move(result), tiles.result);
      },
      [](SideResult x, const SideResult& y) { return merged(std::move(x), y); });
}

}  // namespace

HausdorffReport measure_hausdorff(const SurfaceMesh& first, const SurfaceMesh& second, const HausdorffOptions& options) {
  const Stopwatch stopwatch;
  if (first.triangle_count() == 0 || second.triangle_count() == 0) {
    throw Error("hausdorff: both surfaces need triangles (" + std::to_string(first.triangle_count()) + " and " +
                std::to_string(second.triangle_count()) + ")");
  }
  const std::vector<Triangle> first_triangles = to_cgal_triangles(first);
  const std::vector<Triangle> second_triangles = to_cgal_triangles(second);
  double spacing = options.sample_spacing_mm;
  if (!(spacing > 0.0)) {
    spacing = options.tolerance_mm > 0.0 ? 0.25 * options.tolerance_mm
                                         : 1e-3 * std::max(first.bounding_box_diagonal(), second.bounding_box_diagonal());
  }
  // Coarsen the spacing until both sides fit the sample budget; a budget below the minimum of
  // six samples per triangle (vertices and edge midpoints) is raised to that minimum.
  const std::size_t budget = std::max(options.max_samples_per_side, 6 * std::max(first_triangles.size(), second_triangles.size()));
  while (std::max(sample_count(first_triangles, spacing), sample_count(second_triangles, spacing)) > budget) {
    spacing *= 1.25;
  }
  Tree first_tree(first_triangles.begin(), first_triangles.end());
  Tree second_tree(second_triangles.begin(), second_triangles.end());
  // Build both trees before the parallel queries: CGAL builds lazily, and that is not thread-safe.
  first_tree.build();
  second_tree.build();
  first_tree.accelerate_distance_queries();
  second_tree.accelerate_distance_queries();
  const std::vector<Ball> first_balls = enclosing_balls(first_triangles);
  const std::vector<Ball> second_balls = enclosing_balls(second_triangles);
  const SideResult forward = one_side(first_triangles, second_triangles, second_tree, second_balls, spacing, options.tolerance_mm);
  const SideResult backward = one_side(second_triangles, first_triangles, first_tree, first_balls, spacing, options.tolerance_mm);
  HausdorffReport report;
  report.from_first_max_mm = forward.max_distance;
  report.from_second_max_mm = backward.max_distance;
  report.from_first_worst_point = {forward.worst.x(), forward.worst.y(), forward.worst.z()};
  report.from_second_worst_point = {backward.worst.x(), backward.worst.y(), backward.worst.z()};
  report.max_mm = std::max(forward.max_distance, backward.max_distance);
  report.sample_count = forward.count + backward.count;
  report.mean_mm = (forward.sum + backward.sum) / static_cast<double>(report.sample_count);
  report.samples_over_tolerance = forward.over + backward.over;
  report.fraction_over_tolerance = static_cast<double>(report.samples_over_tolerance) / static_cast<double>(report.sample_count);
  report.sample_spacing_mm = spacing;
  report.seconds = stopwatch.seconds();
  return report;
}

}  // namespace anatomesh
