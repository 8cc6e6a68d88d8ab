// Surface reconstruction from a scanner point cloud (the paper's §2.3 input kind): outlier
// removal, optional grid simplification, normal estimation and orientation where needed, then a
// Delaunay-based reconstruction (advancing front, Cohen-Steiner & Da 2004; scale space, Digne et
// al. 2011) or Poisson (Kazhdan et al. 2006), made manifold, oriented outward and optionally
// closed by filling its holes.
//
// The result is an ordinary SurfaceMesh that enters the smooth → simplify → volume chain.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "anatomesh/core/logger.h"
#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/reconstruction/point_cloud.h"

namespace anatomesh {

enum class ReconstructionMethod {
  kAdvancingFront,  // Delaunay triangles chosen by an advancing front; keeps the input points
  kScaleSpace,      // points smoothed at a coarser scale, meshed, mapped back to the input points
  kPoisson,         // implicit indicator function from oriented normals: closed by construction
};
// "advancing-front", "scale-space", "poisson".
std::optional<ReconstructionMethod> parse_reconstruction_method(std::string_view name);
std::string_view reconstruction_method_name(ReconstructionMethod method);

struct ReconstructionOptions {
  ReconstructionMethod method = ReconstructionMethod::kAdvancingFront;
  // Multiplies every coordinate on input, e.g. 1000 for a scan in metres; (0, 1e9].  Every
  // length below (and the result) is in the scaled units, i.e. millimetres.
  double scale = 1.0;
  // k of the k-nearest-neighbour queries: average spacing, outlier scores, normal fitting,
  // MST orientation, scale-space smoothing; [6, 200].  18 is CGAL's recommendation for jets.
  int neighbors = 18;
  // Outlier removal (CGAL remove_outliers): a point's score is the RMS distance to its k
  // nearest neighbours; at most `outlier_percentage` % of the points with the highest scores are
  // removed, and of those only the ones whose score exceeds `outlier_spacing_factor` times the
  // cloud's average spacing, so that a clean scan loses nothing.  [0, 50] %; factor [1, 100].
  double outlier_percentage = 5.0;
  double outlier_spacing_factor = 3.0;
  // Grid simplification (CGAL grid_simplify_point_set): one point per cubic cell of this edge,
  // mm; 0 = keep every point.  Thins overlapping scans to an even density.
  double grid_cell_mm = 0.0;
  // Advancing front: the largest radius-edge ratio of a candidate triangle (CGAL's default 5),
  // and beta, the sharpest dihedral angle (radians) the front may turn through (CGAL's 0.52).
  double advancing_front_radius_ratio_bound = 5.0;
  double advancing_front_beta = 0.52;
  // Advancing front: a triangle whose perimeter exceeds this many average spacings is refused,
  // so that the front does not bridge concavities or unscanned regions with long triangles far
  // from the object (they are left as holes instead); 0 = no bound, CGAL's behaviour.  [0, 1000].
  double advancing_front_max_perimeter_spacings = 30.0;
  // Scale space: smoothing iterations (each moves every point onto its weighted PCA plane).
  int scale_space_iterations = 4;
  // Poisson: the surface mesher's distance bound as a multiple of the average spacing (CGAL's
  // 0.375; smaller follows the points more closely at more triangles); (0, 10].
  double poisson_distance_spacing_factor = 0.375;
  // Fill every hole the reconstruction leaves (CGAL triangulate_refine_and_fair_hole, falling back
  // to a plain triangulation) so the surface closes and can be volume-meshed.
  bool fill_holes = false;
  // Keep only the connected component with the most triangles (a scan of one object); otherwise
  // components are only dropped when they have fewer than 1% of the largest one's triangles,
  // which removes the slivers reconstruction leaves in noisy regions.
  bool largest_component = true;
  std::int32_t label = 1;  // label of every output triangle
};

struct HoleReport {
  std::size_t edge_count = 0;
  double perimeter_mm = 0.0;
  bool filled = false;
};

struct ReconstructionReport {
  std::string method;
  std::size_t input_points = 0;
  std::size_t outliers_removed = 0;
  std::size_t simplification_removed = 0;    // by the grid
  std::size_t points_used = 0;                // what the reconstruction was given
  double average_spacing_mm = 0.0;            // after outlier removal and simplification
  bool normals_estimated = false;             // jet fitting + MST (Poisson without input normals)
  std::size_t unoriented_points_removed = 0;  // points the MST could not reach
  std::size_t raw_triangles = 0;              // as the reconstruction produced them
  // Repair of the raw output into a manifold, consistently oriented mesh.
  std::size_t non_manifold_vertices_split = 0;  // pinch vertices duplicated so fans separate
  std::size_t degenerate_triangles_removed = 0;
  std::size_t components_found = 0;
  std::size_t components_removed = 0;
  std::size_t triangles_removed = 0;  // in removed components, degenerate or unrepairable
  std::vector<HoleReport> holes;      // boundary loops after repair, before filling
  std::size_t holes_filled = 0;
  std::size_t hole_triangles_added = 0;
  bool closed = false;
  std::size_t vertices = 0;
  std::size_t triangles = 0;
  double seconds_preprocessing = 0.0;  // outliers, simplification, normals
  double seconds_reconstruction = 0.0;
  double seconds_repair = 0.0;
};

// Reconstructs a surface from `cloud` (positions in the cloud's units; `options.scale` converts
// them to mm).  Throws Error naming cloud.source and, where there is one, the point, when the
// cloud is empty, has a non-finite coordinate, has fewer than kMinimumReconstructionPoints
// points (also after outlier removal and simplification), when all points coincide, lie on one
// line or in one plane (no volume to enclose), when Poisson is asked for with normals that are
// zero or cannot be oriented, or when the reconstruction yields no triangle.
SurfaceMesh reconstruct_surface(PointCloud cloud, const ReconstructionOptions& options = {},
                                ReconstructionReport* report = nullptr, const Logger& logger = null_logger());

// Below this a point set cannot define a surface worth meshing (a tetrahedron's four points
// give no neighbourhood for k-NN statistics).
inline constexpr std::size_t kMinimumReconstructionPoints = 20;

}  // namespace anatomesh
