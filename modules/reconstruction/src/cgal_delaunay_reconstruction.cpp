// Delaunay-based interpolating reconstructions: CGAL's advancing front (Cohen-Steiner & Da 2004),
// which grows a surface over the 3D Delaunay triangulation of the points choosing the most
// plausible triangle at each front edge, and scale space (Digne et al. 2011), which runs the same
// mesher on jet-smoothed copies of the points and maps the triangles back onto the input points.
// Both share Delaunay_triangulation_3 and the front's headers, so they share one translation unit.
#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Scale_space_reconstruction_3/Advancing_front_mesher.h>
#include <CGAL/Scale_space_reconstruction_3/Jet_smoother.h>
#include <CGAL/Scale_space_surface_reconstruction_3.h>

#include <array>
#include <cmath>
#include <iterator>
#include <vector>

#include "cgal_stages.h"

namespace anatomesh::reconstruction_detail {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;

std::vector<Point> to_cgal(const std::vector<Vector3>& points) {
  std::vector<Point> result;
  result.reserve(points.size());
  for (const Vector3& p : points) result.emplace_back(p.x, p.y, p.z);
  return result;
}

// The front's priority (CGAL's: the radius of the smallest Delaunay sphere through the facet),
// except that a facet whose perimeter exceeds `bound` is never taken.  Without it the front
// bridges concavities and unscanned regions with triangles tens of spacings long that lie far
// from the object; with it those regions stay holes, which are reported and can be filled.
struct BoundedPerimeterPriority {
  double bound = 0.0;  // 0 = no bound
  template <class Front, class Cell>
  double operator()(const Front& front, Cell& cell, const int& index) const {
    if (bound > 0.0) {
      double perimeter = 0.0;
      for (int i = 1; i <= 3; ++i) {
        perimeter += std::sqrt(CGAL::squared_distance(cell->vertex((index + i) % 4)->point(),
                                                      cell->vertex((index + i % 3 + 1) % 4)->point()));
        if (perimeter > bound) return front.infinity();
      }
    }
    return front.smallest_radius_delaunay_sphere(cell, index);
  }
};

template <class Facets>
TriangleSoup soup_on_input_points(const std::vector<Vector3>& points, const Facets& facets) {
  TriangleSoup soup;
  soup.points = points;
  soup.triangles.reserve(facets.size());
  for (const auto& facet : facets) {
    soup.triangles.push_back({static_cast<std::uint32_t>(facet[0]), static_cast<std::uint32_t>(facet[1]),
                              static_cast<std::uint32_t>(facet[2])});
  }
  return soup;
}

}  // namespace

TriangleSoup advancing_front_reconstruction(const std::vector<Vector3>& points, double radius_ratio_bound, double beta,
                                            double max_perimeter) {
  const std::vector<Point> cgal_points = to_cgal(points);
  std::vector<std::array<std::size_t, 3>> facets;
  // The facets index the input range, so the result sits on the input points unchanged.
  CGAL::advancing_front_surface_reconstruction(cgal_points.begin(), cgal_points.end(), std::back_inserter(facets),
                                               BoundedPerimeterPriority{max_perimeter}, radius_ratio_bound, beta);
  return soup_on_input_points(points, facets);
}

TriangleSoup scale_space_reconstruction(const std::vector<Vector3>& points, int iterations, int neighbors) {
  const std::vector<Point> cgal_points = to_cgal(points);
  CGAL::Scale_space_surface_reconstruction_3<Kernel> reconstruction(cgal_points.begin(), cgal_points.end());
  // Jet smoothing projects each point onto its fitted quadric: at a coarser scale the noise of
  // overlapping scans is gone and the mesher sees one sheet instead of several.
  reconstruction.increase_scale(static_cast<std::size_t>(iterations),
                                CGAL::Scale_space_reconstruction_3::Jet_smoother<Kernel>(static_cast<unsigned int>(neighbors)));
  // The front mesher (not the alpha-shape one) because it yields an oriented, manifold
  // surface, which the rest of the chain needs; the alpha shape leaves pinches and double sheets.
  reconstruction.reconstruct_surface(CGAL::Scale_space_reconstruction_3::Advancing_front_mesher<Kernel>());
  std::vector<std::array<std::size_t, 3>> facets(reconstruction.facets_begin(), reconstruction.facets_end());
  // The facets index the points in input order: mapped back to the unsmoothed positions.
  return soup_on_input_points(points, facets);
}

}  // namespace anatomesh::reconstruction_detail
