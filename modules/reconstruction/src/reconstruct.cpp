// The reconstruction driver: checks the cloud, then runs the passes in order (scale, outliers,
// grid, normals, reconstruction, repair, outward orientation) and converts to a SurfaceMesh.
#include "anatomesh/reconstruction/reconstruct.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <numbers>
#include <sstream>

#include "anatomesh/core/error.h"
#include "anatomesh/core/timer.h"
#include "cgal_stages.h"

namespace anatomesh {
namespace {

using namespace reconstruction_detail;

// The cloud's spread along its principal axes is judged relative to the largest one: below this
// ratio an axis is flat to rounding error (a scanner's noise is orders of magnitude larger).
constexpr double kFlatRatio = 1e-7;

std::string point_text(const Vector3& p) {
  std::ostringstream text;
  text << "(" << p.x << ", " << p.y << ", " << p.z << ")";
  return text.str();
}

void check_options(const ReconstructionOptions& options, const std::string& source) {
  auto fail = [&](const std::string& what) { throw Error(source + ": reconstruction option " + what); };
  if (!(options.scale > 0.0) || !std::isfinite(options.scale)) fail("scale must be positive");
  if (options.neighbors < 6 || options.neighbors > 200) fail("neighbors must be in [6, 200]");
  if (!(options.outlier_percentage >= 0.0 && options.outlier_percentage <= 50.0)) fail("outlier_percentage must be in [0, 50]");
  if (!(options.outlier_spacing_factor >= 1.0)) fail("outlier_spacing_factor must be at least 1");
  if (!(options.grid_cell_mm >= 0.0)) fail("grid_cell must not be negative");
  if (!(options.advancing_front_radius_ratio_bound > 0.0)) fail("advancing_front_radius_ratio_bound must be positive");
  if (!(options.advancing_front_beta > 0.0 && options.advancing_front_beta < std::numbers::pi)) fail("advancing_front_beta must be in (0, pi)");
  if (!(options.advancing_front_max_perimeter_spacings >= 0.0)) fail("advancing_front_max_perimeter must not be negative");
  if (options.scale_space_iterations < 1) fail("scale_space_iterations must be at least 1");
  if (!(options.poisson_distance_spacing_factor > 0.0)) fail("poisson_distance_spacing_factor must be positive");
}

void require_enough_points(std::size_t count, const std::string& source, const std::string& when) {
  if (count < kMinimumReconstructionPoints) {
    throw Error(source + ": too few points" + when + ": " + std::to_string(count) + " (at least " +
                std::to_string(kMinimumReconstructionPoints) + " are needed to reconstruct a surface)");
  }
}

// A surface needs points that span three dimensions: principal axes of the covariance.
void require_three_dimensional(const std::vector<Vector3>& points, const std::string& source) {
  Vector3 mean;
  for (const Vector3& p : points) mean += p;
  mean = mean / static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Vector3& p : points) {
    const Eigen::Vector3d d(p.x - mean.x, p.y - mean.y, p.z - mean.z);
    covariance += d * d.transpose();
  }
  covariance /= static_cast<double>(points.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d spread = solver.eigenvalues().cwiseMax(0.0).cwiseSqrt();  // ascending
  if (spread[2] == 0.0) throw Error(source + ": all " + std::to_string(points.size()) + " points coincide at " + point_text(points[0]));
  if (spread[1] <= kFlatRatio * spread[2]) {
    throw Error(source + ": all " + std::to_string(points.size()) + " points are collinear; a surface cannot be reconstructed");
  }
  if (spread[0] <= kFlatRatio * spread[2]) {
    throw Error(source + ": all " + std::to_string(points.size()) +
                " points are coplanar; they enclose no volume and give no surface to reconstruct");
  }
}

// Signed volume of the triangles seen from their centroid: positive when they face out.
double signed_volume(const TriangleSoup& soup) {
  Vector3 centre;
  for (const Vector3& p : soup.points) centre += p;
  centre = centre / static_cast<double>(std::max<std::size_t>(1, soup.points.size()));
  double volume = 0.0;
  for (const auto& t : soup.triangles) {
    volume += dot(soup.points[t[0]] - centre, cross(soup.points[t[1]] - centre, soup.points[t[2]] - centre));
  }
  return volume / 6.0;
}

}  // namespace

std::optional<ReconstructionMethod> parse_reconstruction_method(std::string_view name) {
  if (name == "advancing-front") return ReconstructionMethod::kAdvancingFront;
  if (name == "scale-space") return ReconstructionMethod::kScaleSpace;
  if (name == "poisson") return ReconstructionMethod::kPoisson;
  return std::nullopt;
}

std::string_view reconstruction_method_name(ReconstructionMethod method) {
  switch (method) {
    case ReconstructionMethod::kAdvancingFront: return "advancing-front";
    case ReconstructionMethod::kScaleSpace: return "scale-space";
    case ReconstructionMethod::kPoisson: return "poisson";
  }
  return "?";
}

SurfaceMesh reconstruct_surface(PointCloud cloud, const ReconstructionOptions& options, ReconstructionReport* report_out,
                                const Logger& logger) {
  const std::string& source = cloud.source;
  check_options(options, source);
  seed_cgal_random();
  ReconstructionReport report;
  report.method = std::string(reconstruction_method_name(options.method));
  report.input_points = cloud.positions.size();
  if (cloud.positions.empty()) throw Error(source + ": the point cloud is empty");
  if (!cloud.normals.empty() && cloud.normals.size() != cloud.positions.size()) {
    throw Error(source + ": " + std::to_string(cloud.normals.size()) + " normals for " + std::to_string(cloud.positions.size()) + " points");
  }
  for (std::size_t i = 0; i < cloud.positions.size(); ++i) {
    const Vector3& p = cloud.positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      throw Error(source + ": point " + std::to_string(i) + " has a non-finite coordinate " + point_text(p));
    }
  }
  require_enough_points(cloud.positions.size(), source, "");
  const Stopwatch preprocessing;
  std::vector<Vector3>& points = cloud.positions;
  std::vector<Vector3>& normals = cloud.normals;
  if (options.scale != 1.0) {
    for (Vector3& p : points) p *= options.scale;
  }
  require_three_dimensional(points, source);

  if (options.outlier_percentage > 0.0) {
    const double spacing = average_spacing(points, options.neighbors);
    report.outliers_removed =
        remove_outliers(points, normals, options.neighbors, options.outlier_percentage, options.outlier_spacing_factor * spacing);
    logger.debug(source + ": " + std::to_string(report.outliers_removed) + " outliers removed");
  }
  if (options.grid_cell_mm > 0.0) {
    report.simplification_removed = grid_simplify(points, normals, options.grid_cell_mm);
    logger.debug(source + ": grid simplification kept " + std::to_string(points.size()) + " points");
  }
  require_enough_points(points.size(), source, " after outlier removal and simplification");
  report.average_spacing_mm = average_spacing(points, options.neighbors);

  if (options.method == ReconstructionMethod::kPoisson) {
    if (cloud.has_normals()) {
      for (std::size_t i = 0; i < normals.size(); ++i) {
        const Vector3 n = normalized(normals[i]);
        if (!(squared_norm(n) > 0.5) || !std::isfinite(n.x + n.y + n.z)) {
          throw Error(source + ": point " + std::to_string(i) + " has a zero or non-finite normal; Poisson needs oriented normals");
        }
        normals[i] = n;
      }
    } else {
      report.normals_estimated = true;
      report.unoriented_points_removed = estimate_oriented_normals(points, normals, options.neighbors);
      require_enough_points(points.size(), source, " with oriented normals");
    }
  }
  report.points_used = points.size();
  report.seconds_preprocessing = preprocessing.seconds();

  const Stopwatch reconstruction;
  TriangleSoup soup;
  switch (options.method) {
    case ReconstructionMethod::kAdvancingFront:
      soup = advancing_front_reconstruction(points, options.advancing_front_radius_ratio_bound, options.advancing_front_beta,
                                            options.advancing_front_max_perimeter_spacings * report.average_spacing_mm);
      break;
    case ReconstructionMethod::kScaleSpace:
      soup = scale_space_reconstruction(points, options.scale_space_iterations, options.neighbors);
      break;
    case ReconstructionMethod::kPoisson:
      try {
        soup = poisson_reconstruction(points, normals, report.average_spacing_mm, options.poisson_distance_spacing_factor);
      } catch (const Error& error) {
        throw Error(source + ": " + error.what());
      }
      break;
  }
  report.raw_triangles = soup.triangles.size();
  report.seconds_reconstruction = reconstruction.seconds();
  if (soup.triangles.empty()) {
    throw Error(source + ": the " + report.method + " reconstruction produced no triangle from " + std::to_string(points.size()) + " points");
  }

  const Stopwatch repair;
  soup = repair_triangle_soup(std::move(soup), {.fill_holes = options.fill_holes, .largest_component = options.largest_component},
                              report);
  if (soup.triangles.empty()) throw Error(source + ": no triangle of the " + report.method + " reconstruction survived the repair");
  if (signed_volume(soup) < 0.0) {
    for (auto& t : soup.triangles) std::swap(t[1], t[2]);
  }
  std::vector<TriangleVertices> triangles(soup.triangles.begin(), soup.triangles.end());
  SurfaceMesh mesh = SurfaceMesh::from_triangles(std::move(soup.points), triangles,
                                                 std::vector<std::int32_t>(triangles.size(), options.label), source);
  report.seconds_repair = repair.seconds();
  report.vertices = mesh.vertex_count();
  report.triangles = mesh.triangle_count();
  std::size_t boundary_edges = 0;
  for (std::uint32_t c = 0; c < 3 * mesh.triangle_slot_count(); ++c) {
    if (!mesh.opposite(Corner(c)).valid()) ++boundary_edges;
  }
  report.closed = boundary_edges == 0;
  // A Poisson surface is a level set, closed by construction; an open one (or a lone triangle)
  // is what the mesher leaves of a level set it did not find (measured: a sphere of 25 points
  // gave an open patch, one of 300 a single triangle far outside the cloud).
  if (options.method == ReconstructionMethod::kPoisson && !report.closed) {
    throw Error(source + ": the poisson reconstruction is not closed (" + std::to_string(boundary_edges) + " boundary edges in " +
                std::to_string(report.triangles) + " triangles): the cloud is too sparse for its spacing, or its normals are not "
                "oriented consistently");
  }
  logger.info(source + ": " + report.method + " reconstruction: " + std::to_string(report.triangles) + " triangles from " +
              std::to_string(report.points_used) + " points, " + std::to_string(report.holes.size()) + " hole(s), " +
              std::to_string(report.holes_filled) + " filled");
  if (report_out) *report_out = std::move(report);
  return mesh;
}

}  // namespace anatomesh
