// The CGAL steps of the reconstruction, behind plain-value functions so that CGAL's headers stay
// in the cgal_*.cpp files (each a heavy translation unit) and reconstruct.cpp is plain C++.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "anatomesh/core/vector3.h"
#include "anatomesh/reconstruction/reconstruct.h"

namespace anatomesh::reconstruction_detail {

// ----- cgal_point_processing.cpp ------------------------------------------------------------
// Mean over the points of the distance to their k nearest neighbours (CGAL compute_average_spacing).
// CGAL's default random generator is seeded from the clock (the Poisson mesher and the
// reconstructions draw from it): reseeding it once per reconstruction makes a cloud give the same
// surface on every run, as a report with hashed inputs promises.
void seed_cgal_random();

double average_spacing(const std::vector<Vector3>& points, int neighbors);
// CGAL remove_outliers, see ReconstructionOptions; keeps `normals` (empty or parallel) in step.
// Returns the number of points removed.
std::size_t remove_outliers(std::vector<Vector3>& points, std::vector<Vector3>& normals, int neighbors, double percentage,
                            double distance_threshold);
// CGAL grid_simplify_point_set with cubic cells of edge `cell`; returns the number removed.
std::size_t grid_simplify(std::vector<Vector3>& points, std::vector<Vector3>& normals, double cell);
// Jet-fitted normals, oriented by CGAL's MST propagation; points the propagation cannot reach
// are removed (with their normals); returns their count.
std::size_t estimate_oriented_normals(std::vector<Vector3>& points, std::vector<Vector3>& normals, int neighbors);

// ----- cgal_delaunay_reconstruction.cpp / cgal_poisson.cpp ---------------------------------------
struct TriangleSoup {
  std::vector<Vector3> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};
// max_perimeter: facets longer around than this are refused (0 = no bound).
TriangleSoup advancing_front_reconstruction(const std::vector<Vector3>& points, double radius_ratio_bound, double beta,
                                            double max_perimeter);
TriangleSoup scale_space_reconstruction(const std::vector<Vector3>& points, int iterations, int neighbors);
// Needs one oriented normal per point; `spacing` is the average spacing.
TriangleSoup poisson_reconstruction(const std::vector<Vector3>& points, const std::vector<Vector3>& normals, double spacing,
                                    double distance_spacing_factor);

// ----- cgal_mesh_repair.cpp -----------------------------------------------------------------------
struct RepairOptions {
  bool fill_holes = false;
  bool largest_component = true;
};
// Makes the soup a manifold, consistently oriented mesh (CGAL orient_polygon_soup duplicates the
// points where that is impossible otherwise; pinch vertices are split), drops degenerate
// triangles and small components, measures the boundary loops, fills them when asked, and
// returns the repaired soup.  The orientation is consistent but not yet outward.
TriangleSoup repair_triangle_soup(TriangleSoup soup, const RepairOptions& options, ReconstructionReport& report);

}  // namespace anatomesh::reconstruction_detail
