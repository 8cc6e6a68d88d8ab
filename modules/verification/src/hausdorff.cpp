// Dense two-sided sampling with CGAL AABB-tree distance queries, in parallel with TBB.
#include "anatomesh/verification/hausdorff.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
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

// Samples every triangle of `from` on its barycentric grid and measures the distance to `tree`.
SideResult one_side(const std::vector<Triangle>& from, const Tree& tree, double spacing, double tolerance) {
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, from.size(), 256), SideResult{},
      [&](const tbb::blocked_range<std::size_t>& range, SideResult result) {
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
          const Triangle& t = from[i];
          const int n = divisions(t, spacing);
          // The first sample of a triangle takes CGAL's own hint (its search tree's nearest
          // sample of the primitives); each next sample, a grid step away, takes the closest point
          // found for the one before, a point on the primitives as CGAL requires of a hint. The
          // answer is the exact closest point either way; a near hint only shrinks the search
          // (the search tree's lookup was a fifth of the measurement's time).
          Point_and_primitive_id hint;
          bool has_hint = false;
          for (int a = 0; a <= n; ++a) {
            for (int b = 0; a + b <= n; ++b) {
              const int c = n - a - b;
              const double wa = double(a) / n, wb = double(b) / n, wc = double(c) / n;
              const Point p(wa * t[0].x() + wb * t[1].x() + wc * t[2].x(), wa * t[0].y() + wb * t[1].y() + wc * t[2].y(),
                            wa * t[0].z() + wb * t[1].z() + wc * t[2].z());
              hint = has_hint ? tree.closest_point_and_primitive(p, hint) : tree.closest_point_and_primitive(p);
              has_hint = true;
              const double d = std::sqrt(CGAL::squared_distance(p, hint.first));
              if (d > result.max_distance) {
                result.max_distance = d;
                result.worst = p;
              }
              result.sum += d;
              ++result.count;
              if (tolerance > 0.0 && d > tolerance) ++result.over;
            }
          }
        }
        return result;
      },
      [](SideResult x, const SideResult& y) {
        if (y.max_distance > x.max_distance) {
          x.max_distance = y.max_distance;
          x.worst = y.worst;
        }
        x.sum += y.sum;
        x.count += y.count;
        x.over += y.over;
        return x;
      });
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
  const SideResult forward = one_side(first_triangles, second_tree, spacing, options.tolerance_mm);
  const SideResult backward = one_side(second_triangles, first_tree, spacing, options.tolerance_mm);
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
