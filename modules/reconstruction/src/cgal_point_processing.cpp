// CGAL point-set processing: average spacing, outlier removal, grid simplification, jet normals
// with MST orientation (Hoppe et al. 1992).  One translation unit for all of it: these share the
// kd-tree headers, so together they cost little more to compile than one of them.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Random.h>
#include <CGAL/compute_average_spacing.h>
#include <CGAL/grid_simplify_point_set.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/property_map.h>
#include <CGAL/remove_outliers.h>

#include <utility>
#include <vector>

#include "cgal_stages.h"

namespace anatomesh::reconstruction_detail {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Direction = Kernel::Vector_3;
using PointWithNormal = std::pair<Point, Direction>;
using PointMap = CGAL::First_of_pair_property_map<PointWithNormal>;
using NormalMap = CGAL::Second_of_pair_property_map<PointWithNormal>;

std::vector<PointWithNormal> to_cgal(const std::vector<Vector3>& points, const std::vector<Vector3>& normals) {
  std::vector<PointWithNormal> result(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    result[i].first = Point(points[i].x, points[i].y, points[i].z);
    if (!normals.empty()) result[i].second = Direction(normals[i].x, normals[i].y, normals[i].z);
  }
  return result;
}

// Copies [begin, end) back; normals only when the caller keeps them.
void from_cgal(const std::vector<PointWithNormal>& source, std::size_t end, std::vector<Vector3>& points,
               std::vector<Vector3>& normals, bool with_normals) {
  points.resize(end);
  normals.resize(with_normals ? end : 0);
  for (std::size_t i = 0; i < end; ++i) {
    points[i] = {source[i].first.x(), source[i].first.y(), source[i].first.z()};
    if (with_normals) normals[i] = {source[i].second.x(), source[i].second.y(), source[i].second.z()};
  }
}

}  // namespace

void seed_cgal_random() { CGAL::get_default_random() = CGAL::Random(0); }

double average_spacing(const std::vector<Vector3>& points, int neighbors) {
  const std::vector<PointWithNormal> cgal_points = to_cgal(points, {});
  return CGAL::compute_average_spacing<CGAL::Sequential_tag>(
      cgal_points, static_cast<unsigned int>(neighbors), CGAL::parameters::point_map(PointMap()));
}

std::size_t remove_outliers(std::vector<Vector3>& points, std::vector<Vector3>& normals, int neighbors, double percentage,
                            double distance_threshold) {
  std::vector<PointWithNormal> cgal_points = to_cgal(points, normals);
  const auto first_removed = CGAL::remove_outliers<CGAL::Sequential_tag>(
      cgal_points, static_cast<unsigned int>(neighbors),
      CGAL::parameters::point_map(PointMap()).threshold_percent(percentage).threshold_distance(distance_threshold));
  const auto kept = static_cast<std::size_t>(first_removed - cgal_points.begin());
  const std::size_t removed = points.size() - kept;
  from_cgal(cgal_points, kept, points, normals, !normals.empty());
  return removed;
}

std::size_t grid_simplify(std::vector<Vector3>& points, std::vector<Vector3>& normals, double cell) {
  std::vector<PointWithNormal> cgal_points = to_cgal(points, normals);
  const auto first_removed = CGAL::grid_simplify_point_set(cgal_points, cell, CGAL::parameters::point_map(PointMap()));
  const auto kept = static_cast<std::size_t>(first_removed - cgal_points.begin());
  const std::size_t removed = points.size() - kept;
  from_cgal(cgal_points, kept, points, normals, !normals.empty());
  return removed;
}

std::size_t estimate_oriented_normals(std::vector<Vector3>& points, std::vector<Vector3>& normals, int neighbors) {
  std::vector<PointWithNormal> cgal_points = to_cgal(points, {});
  const auto parameters = CGAL::parameters::point_map(PointMap()).normal_map(NormalMap());
  CGAL::jet_estimate_normals<CGAL::Sequential_tag>(cgal_points, static_cast<unsigned int>(neighbors), parameters);
  // The MST propagates one orientation from the point of largest z (oriented +z) along the
  // Riemannian graph of k neighbours; points in pieces the graph does not connect stay unoriented.
  const auto first_unoriented = CGAL::mst_orient_normals(cgal_points, static_cast<unsigned int>(neighbors), parameters);
  const auto oriented = static_cast<std::size_t>(first_unoriented - cgal_points.begin());
  const std::size_t removed = points.size() - oriented;
  from_cgal(cgal_points, oriented, points, normals, true);
  return removed;
}

}  // namespace anatomesh::reconstruction_detail
