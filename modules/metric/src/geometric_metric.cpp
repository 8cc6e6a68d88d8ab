// Sizes from curvature and tolerance, user sizes, gradation by metric spreading along edges, and
// the metric stage (Frey 2004 §3.1, §4.1; Borouchaki, Hecht & Frey 1998 for the H-correction).
#include "anatomesh/metric/geometric_metric.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <sstream>

#include "anatomesh/core/error.h"
#include "anatomesh/core/timer.h"
#include "anatomesh/core/triangle_grid.h"
#include "anatomesh/features/detect_features.h"
#include "anatomesh/metric/metric_operations.h"

namespace anatomesh {
namespace {

std::string number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

// Every edge once in each direction, as compressed rows.
struct VertexNeighbours {
  std::vector<std::uint32_t> first;
  std::vector<std::uint32_t> list;
};

VertexNeighbours vertex_neighbours(const SurfaceMesh& mesh) {
  const std::uint32_t slots = mesh.vertex_slot_count();
  std::vector<std::array<std::uint32_t, 2>> edges;
  edges.reserve(3 * static_cast<std::size_t>(mesh.triangle_count()) / 2 + 16);
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    for (int slot = 0; slot < 3; ++slot) {
      const Corner c = SurfaceMesh::corner(TriangleId(t), slot);
      const Corner other = mesh.opposite(c);
      if (other.valid() && other < c) continue;  // the other triangle lists this edge
      edges.push_back({mesh.vertex(SurfaceMesh::next(c)).index(), mesh.vertex(SurfaceMesh::prev(c)).index()});
    }
  }
  VertexNeighbours result;
  result.first.assign(slots + 1, 0);
  for (const auto& e : edges) {
    ++result.first[e[0] + 1];
    ++result.first[e[1] + 1];
  }
  for (std::uint32_t i = 0; i < slots; ++i) result.first[i + 1] += result.first[i];
  result.list.resize(result.first[slots]);
  std::vector<std::uint32_t> fill(result.first.begin(), result.first.end() - 1);
  for (const auto& e : edges) {
    result.list[fill[e[0]]++] = e[1];
    result.list[fill[e[1]]++] = e[0];
  }
  return result;
}

bool positive_definite(const SymmetricMatrix3& m) {
  if (!std::isfinite(m.xx) || !std::isfinite(m.xy) || !std::isfinite(m.xz) || !std::isfinite(m.yy) || !std::isfinite(m.yz) ||
      !std::isfinite(m.zz)) {
    return false;
  }
  // Sylvester's criterion: all leading principal minors positive.
  return m.xx > 0.0 && m.xx * m.yy - m.xy * m.xy > 0.0 && m.determinant() > 0.0;
}

// A correction smaller than this relative amount is noise: without a floor the work list could
// chase ever smaller improvements on nearly balanced edges.
constexpr double kRelativeTolerance = 1e-7;

// Corner proximity (MetricOptions::corner_proximity): for each corner, the distance to the nearest
// other corner, both made by ridges and boundaries alone (a corner on a label interface is left
// out, see the option). Candidates come from a spatial hash of those corners with cells of four
// mean feature edges, within two cells: farther corners do not need looking for, the curvature sizes
// there being already smaller than the distance on every surface measured.
bool touches_label_interface(const SurfaceMesh& mesh, VertexId v) {
  bool touches = false;
  mesh.for_each_corner_around(v, [&](Corner c) {
    if ((mesh.edge_tags(SurfaceMesh::prev(c)) | mesh.edge_tags(SurfaceMesh::next(c))) & kEdgeLabelInterface) touches = true;
  });
  return touches;
}

std::vector<double> corner_proximity_distances(const SurfaceMesh& mesh) {
  const std::uint32_t slots = mesh.vertex_slot_count();
  std::vector<double> result(slots, std::numeric_limits<double>::infinity());
  std::vector<std::uint32_t> corners;
  double edge_sum = 0.0;
  std::size_t edge_count = 0;
  for (std::uint32_t i = 0; i < slots; ++i) {
    const VertexId v(i);
    if (!mesh.is_vertex_alive(v) || !(mesh.vertex_tags(v) & kVertexRidge)) continue;
    VertexId ends[8];
    const int count = std::min(feature_line_neighbours(mesh, v, ends, 8), 8);
    for (int k = 0; k < count; ++k) {
      edge_sum += distance(mesh.position(v), mesh.position(ends[k]));
      ++edge_count;
    }
    if ((mesh.vertex_tags(v) & kVertexCorner) && !touches_label_interface(mesh, v)) corners.push_back(i);
  }
  if (corners.size() < 2 || edge_count == 0) return result;
  // The core's spatial hash, each corner a point-sized box in it.
  const double cell = 4.0 * edge_sum / static_cast<double>(edge_count);
  TriangleGrid grid(cell, slots);
  for (std::uint32_t i : corners) {
    const Vector3& p = mesh.position(VertexId(i));
    grid.insert(i, p, p, p);
  }
  const double radius = 2.0 * cell;
  const Vector3 reach{radius, radius, radius};
  for (std::uint32_t i : corners) {
    const Vector3& p = mesh.position(VertexId(i));
    double best = std::numeric_limits<double>::infinity();
    grid.for_each_near(p - reach, p + reach, [&](std::uint32_t w) {
      if (w == i) return;
      const double gap = distance(p, mesh.position(VertexId(w)));
      if (gap <= radius) best = std::min(best, gap);
    });
    result[i] = best;
  }
  return result;
}

}  // namespace

double geometric_size(double curvature, double hausdorff, double h_min, double h_max) {
  const double magnitude = std::fabs(curvature);
  double size = h_max;
  if (magnitude > 0.0) {
    const double radius = 1.0 / magnitude;
    size = radius >= hausdorff ? 2.0 * std::sqrt(hausdorff * (2.0 * radius - hausdorff)) : 2.0 * radius;
  }
  return std::clamp(size, h_min, h_max);
}

MetricField geometric_metric(const SurfaceMesh& mesh, const CurvatureField& curvature, const GeometricMetricParameters& parameters) {
  MetricField field;
  field.anisotropic = parameters.anisotropic;
  field.metrics.assign(mesh.vertex_slot_count(), SymmetricMatrix3::isotropic(parameters.h_max));
  for (std::uint32_t i = 0; i < mesh.vertex_slot_count(); ++i) {
    const VertexId v(i);
    if (!mesh.is_vertex_alive(v)) continue;
    SymmetricMatrix3 metric;
    for (int side = 0; side < curvature.side_count(v); ++side) {
      const PrincipalCurvatures& estimate = curvature.estimate(v, side);
      const double h1 = geometric_size(estimate.curvature_min, parameters.hausdorff, parameters.h_min, parameters.h_max);
      const double h2 = geometric_size(estimate.curvature_max, parameters.hausdorff, parameters.h_min, parameters.h_max);
      const double smallest = std::min(h1, h2);
      const SymmetricMatrix3 side_metric =
          parameters.anisotropic
              ? metric_from_sizes(estimate.direction_min, estimate.direction_max, estimate.normal, h1, h2, smallest)
              : SymmetricMatrix3::isotropic(smallest);
      if (side == 0) {
        metric = side_metric;
      } else if (parameters.anisotropic) {
        metric = intersect_metrics(metric, side_metric);
      } else {
        metric = metric.xx >= side_metric.xx ? metric : side_metric;
      }
    }
    field.metrics[i] = metric;
  }
  return field;
}

GradationReport grade_metric(const SurfaceMesh& mesh, MetricField& field, double gradation) {
  const Stopwatch time;
  if (!(gradation >= 1.0) || !std::isfinite(gradation)) throw Error("metric: gradation must be at least 1, got " + number(gradation));
  if (field.metrics.size() != mesh.vertex_slot_count()) {
    throw Error("metric: the field has " + std::to_string(field.metrics.size()) + " metrics but the surface has " +
                std::to_string(mesh.vertex_slot_count()) + " vertex slots");
  }
  GradationReport report;
  const VertexNeighbours neighbours = vertex_neighbours(mesh);
  const double log_gradation = std::log(gradation);
  const std::uint32_t slots = mesh.vertex_slot_count();
  std::vector<std::uint8_t> queued(slots, 0), corrected(slots, 0);
  // A FIFO work list: measured faster here than smallest-size-first (a heap), whose log n per
  // push costs more than the revisits it saves (frog, isotropic: 0.6 s against 4.3 s).
  std::deque<std::uint32_t> work;
  for (std::uint32_t i = 0; i < slots; ++i) {
    if (mesh.is_vertex_alive(VertexId(i))) {
      work.push_back(i);
      queued[i] = 1;
    }
  }
  std::vector<double> sizes;
  if (!field.anisotropic) {
    sizes.resize(slots);
    for (std::uint32_t i = 0; i < slots; ++i) sizes[i] = 1.0 / std::sqrt(field.metrics[i].xx);
  }
  // The smallest size anywhere in the field before grading: a graded field never needs a smaller
  // one (the uniform field of that size meets every bound and lies inside every vertex's metric).
  double smallest_size = std::numeric_limits<double>::infinity();
  std::vector<SymmetricMatrix3> original;
  if (field.anisotropic) {
    original = field.metrics;
    for (std::uint32_t i = 0; i < slots; ++i) {
      if (mesh.is_vertex_alive(VertexId(i))) smallest_size = std::min(smallest_size, size_range(field.metrics[i])[0]);
    }
  }
  while (!work.empty()) {
    const std::uint32_t a = work.front();
    work.pop_front();
    queued[a] = 0;
    const Vector3& pa = mesh.position(VertexId(a));
    for (std::uint32_t k = neighbours.first[a]; k < neighbours.first[a + 1]; ++k) {
      const std::uint32_t b = neighbours.list[k];
      ++report.edge_checks;
      const Vector3 edge = mesh.position(VertexId(b)) - pa;
      bool reduced = false;
      if (!field.anisotropic) {
        const double bound = sizes[a] + norm(edge) * log_gradation;
        if (sizes[b] > bound * (1.0 + kRelativeTolerance)) {
          sizes[b] = bound;
          reduced = true;
        }
      } else {
        // Lengths of AB in M_A and M_B (L/h_A and L/h_B along AB); the spread of A reaches B
        // with length l_A/(1 + l_A ln β), i.e. size h_A + L ln β along AB.
        const SymmetricMatrix3& ma = field.metrics[a];
        const double length_a = std::sqrt(ma.quadratic_form(edge));
        const double length_b = std::sqrt(field.metrics[b].quadratic_form(edge));
        const double growth = 1.0 + length_a * log_gradation;
        if (length_b * growth * (1.0 + kRelativeTolerance) < length_a) {
          field.metrics[b] = intersect_metrics(field.metrics[b], (1.0 / (growth * growth)) * ma);
          reduced = true;
        }
      }
      if (reduced) {
        ++report.corrections;
        corrected[b] = 1;
        if (!queued[b]) {
          queued[b] = 1;
          work.push_back(b);
        }
      }
    }
  }
  if (!field.anisotropic) {
    for (std::uint32_t i = 0; i < slots; ++i) {
      if (corrected[i]) field.metrics[i] = SymmetricMatrix3::isotropic(sizes[i]);
    }
  } else {
    // Intersections by simultaneous reduction are exact for metrics that share their axes, but
    // of two that cross, the result can lie inside the ball both contain; repeated over frames
    // that turn from vertex to vertex (a torus) at a gradation near 1, the sizes drifted to a
    // third of the field's smallest (a probe: 47,736 triangles where isotropic sizes gave 8,944).
    // No size is left below the field's smallest, nor above the vertex's own before grading
    // (grading only ever reduces sizes: the floored metric is intersected with the original).
    const double largest_eigenvalue = 1.0 / (smallest_size * smallest_size);
    for (std::uint32_t i = 0; i < slots; ++i) {
      if (!corrected[i]) continue;
      const SymmetricEigen e = eigen_decomposition(field.metrics[i]);
      if (!(e.values[2] > largest_eigenvalue * (1.0 + kRelativeTolerance))) continue;
      const SymmetricMatrix3 floored = compose_symmetric(
          {std::min(e.values[0], largest_eigenvalue), std::min(e.values[1], largest_eigenvalue), std::min(e.values[2], largest_eigenvalue)},
          e.vectors);
      field.metrics[i] = intersect_metrics(floored, original[i]);
      ++report.floored_vertices;
    }
  }
  for (std::uint8_t flag : corrected) report.corrected_vertices += flag;
  report.seconds = time.seconds();
  return report;
}

MetricField compute_metric(SurfaceMesh& mesh, const MetricOptions& options, MetricReport* report_out, const Logger& logger) {
  const Stopwatch total;
  if (mesh.vertex_count() == 0 || mesh.triangle_count() == 0) throw Error("metric: the surface is empty");
  if (!(options.hausdorff >= 0.0) || !std::isfinite(options.hausdorff)) {
    throw Error("metric: hausdorff must be a positive distance in mm, got " + number(options.hausdorff));
  }
  if (options.hausdorff == 0.0 && !(options.hausdorff_relative > 0.0 && options.hausdorff_relative < 1.0)) {
    throw Error("metric: hausdorff_relative must be in (0, 1) when hausdorff is not given, got " + number(options.hausdorff_relative));
  }
  if (!(options.h_min >= 0.0) || !(options.h_max >= 0.0) || !(options.h_size >= 0.0)) {
    throw Error("metric: h_min, h_max and h_size must not be negative (got " + number(options.h_min) + ", " + number(options.h_max) +
                ", " + number(options.h_size) + " mm)");
  }
  if (options.h_min > 0.0 && options.h_max > 0.0 && options.h_min > options.h_max) {
    throw Error("metric: h_min (" + number(options.h_min) + " mm) exceeds h_max (" + number(options.h_max) + " mm)");
  }
  if (!(options.gradation >= 1.0)) throw Error("metric: gradation must be at least 1, got " + number(options.gradation));
  if (!(options.line_hausdorff >= 0.0) || !std::isfinite(options.line_hausdorff)) {
    throw Error("metric: line_hausdorff must be a distance in mm (0: none), got " + number(options.line_hausdorff));
  }
  if (!options.user_metric.empty() && options.user_metric.size() != mesh.vertex_slot_count()) {
    throw Error("metric: the user metric has " + std::to_string(options.user_metric.size()) + " values but the surface has " +
                std::to_string(mesh.vertex_slot_count()) + " vertices");
  }
  const double diagonal = mesh.bounding_box_diagonal();
  MetricReport report;
  report.vertex_count = mesh.vertex_count();
  report.hausdorff_mm = options.hausdorff > 0.0 ? options.hausdorff : options.hausdorff_relative * diagonal;
  // A bound the user did not give is derived from the box, but never against the one given.
  report.h_min_mm = options.h_min > 0.0 ? options.h_min : 1e-3 * diagonal;
  report.h_max_mm = options.h_max > 0.0 ? options.h_max : 0.1 * diagonal;
  if (options.h_min == 0.0) report.h_min_mm = std::min(report.h_min_mm, report.h_max_mm);
  if (options.h_max == 0.0) report.h_max_mm = std::max(report.h_max_mm, report.h_min_mm);
  if (!(report.h_min_mm > 0.0)) throw Error("metric: the surface has a zero bounding box; give h_min and h_max");
  report.gradation = options.gradation;
  report.anisotropic = options.anisotropic;

  const FeatureReport features = detect_features(mesh, {.ridge_angle_deg = options.ridge_angle_deg});
  report.ridge_edge_count = features.ridge_edge_count;

  CurvatureReport curvature_report;
  const CurvatureField curvature = estimate_curvature(mesh, options.curvature, &curvature_report);
  report.curvature_seconds = curvature_report.seconds;
  report.multi_side_vertex_count = curvature_report.multi_side_vertex_count;
  report.fallback_estimate_count = curvature_report.fallback_estimate_count;
  logger.debug("metric: curvature of " + std::to_string(curvature_report.vertex_count) + " vertices, " +
               std::to_string(curvature_report.multi_side_vertex_count) + " on ridges with one estimate per side");

  const Stopwatch metric_time;
  MetricField field = geometric_metric(mesh, curvature, {.hausdorff = report.hausdorff_mm, .h_min = report.h_min_mm,
                                                         .h_max = report.h_max_mm, .anisotropic = options.anisotropic});
  if (options.h_size > 0.0 || !options.user_metric.empty()) {
    const SymmetricMatrix3 constant = SymmetricMatrix3::isotropic(options.h_size > 0.0 ? options.h_size : 1.0);
    for (std::uint32_t i = 0; i < mesh.vertex_slot_count(); ++i) {
      if (!mesh.is_vertex_alive(VertexId(i))) continue;
      SymmetricMatrix3& metric = field.metrics[i];
      if (options.h_size > 0.0) metric = intersect_metrics(metric, constant);
      if (!options.user_metric.empty()) {
        const SymmetricMatrix3& user = options.user_metric[i];
        if (!positive_definite(user)) throw Error("metric: the user metric of vertex " + std::to_string(i) + " is not positive definite");
        metric = intersect_metrics(metric, user);
      }
      if (!field.anisotropic) {
        // An isotropic field stays isotropic: the smallest size of the intersection.
        metric = SymmetricMatrix3::isotropic(size_range(metric)[0]);
      }
      // No size below h_min, in any direction (MMG's truncation of a given metric).
      const double largest_eigenvalue = 1.0 / (report.h_min_mm * report.h_min_mm);
      SymmetricEigen eigen = eigen_decomposition(metric);
      if (eigen.values[2] > largest_eigenvalue * (1.0 + 1e-12)) {
        for (double& value : eigen.values) value = std::min(value, largest_eigenvalue);
        metric = compose_symmetric(eigen.values, eigen.vectors);
        ++report.h_min_raised_vertex_count;
      }
    }
  }
  if (report.h_min_raised_vertex_count > 0) {
    logger.warning("metric: " + std::to_string(report.h_min_raised_vertex_count) + " vertices had a given size below h_min (" +
                   number(report.h_min_mm) + " mm); raised to it");
  }
  if (options.line_hausdorff > 0.0) {
    for (std::uint32_t i = 0; i < mesh.vertex_slot_count(); ++i) {
      const VertexId v(i);
      if (!mesh.is_vertex_alive(v) || !(mesh.vertex_tags(v) & kVertexRidge) || (mesh.vertex_tags(v) & kVertexCorner)) continue;
      VertexId ends[3];
      if (feature_line_neighbours(mesh, v, ends, 3) != 2) continue;
      const Vector3 to_first = mesh.position(ends[0]) - mesh.position(v), to_second = mesh.position(ends[1]) - mesh.position(v);
      const double first_length = norm(to_first), second_length = norm(to_second);
      if (!(first_length > 0.0) || !(second_length > 0.0)) continue;
      // Turning angle of the line at v: π minus the angle between its two edges.
      const double cosine = std::clamp(dot(to_first, to_second) / (first_length * second_length), -1.0, 1.0);
      const double turning = 3.14159265358979323846 - std::acos(cosine);
      const double curvature = turning / (0.5 * (first_length + second_length));
      const double size = geometric_size(curvature, options.line_hausdorff, report.h_min_mm, report.h_max_mm);
      SymmetricMatrix3& metric = field.metrics[i];
      if (size < size_range(metric)[0] * (1.0 - 1e-12) || field.anisotropic) {
        const SymmetricMatrix3 reduced = intersect_metrics(metric, SymmetricMatrix3::isotropic(size));
        if (!(reduced == metric)) ++report.line_sized_vertex_count;
        metric = field.anisotropic ? reduced : SymmetricMatrix3::isotropic(size_range(reduced)[0]);
      }
    }
  }
  if (options.corner_proximity) {
    const std::vector<double> proximity = corner_proximity_distances(mesh);
    for (std::uint32_t i = 0; i < mesh.vertex_slot_count(); ++i) {
      if (!std::isfinite(proximity[i])) continue;
      const double size = std::max(proximity[i], report.h_min_mm);
      SymmetricMatrix3& metric = field.metrics[i];
      if (!(size < size_range(metric)[1] * (1.0 - 1e-12))) continue;
      const SymmetricMatrix3 reduced = intersect_metrics(metric, SymmetricMatrix3::isotropic(size));
      if (reduced == metric) continue;
      ++report.proximity_sized_vertex_count;
      metric = field.anisotropic ? reduced : SymmetricMatrix3::isotropic(size_range(reduced)[0]);
    }
  }
  report.metric_seconds = metric_time.seconds();

  report.gradation_report = grade_metric(mesh, field, options.gradation);

  double size_sum = 0.0, anisotropy_sum = 0.0;
  report.size_min_mm = report.anisotropy_min = std::numeric_limits<double>::infinity();
  for (std::uint32_t i = 0; i < mesh.vertex_slot_count(); ++i) {
    if (!mesh.is_vertex_alive(VertexId(i))) continue;
    const auto range = size_range(field.metrics[i]);
    report.size_min_mm = std::min(report.size_min_mm, range[0]);
    report.size_max_mm = std::max(report.size_max_mm, range[1]);
    size_sum += range[0];
    const double anisotropy = range[1] / range[0];
    report.anisotropy_min = std::min(report.anisotropy_min, anisotropy);
    report.anisotropy_max = std::max(report.anisotropy_max, anisotropy);
    anisotropy_sum += anisotropy;
  }
  report.size_mean_mm = size_sum / static_cast<double>(report.vertex_count);
  report.anisotropy_mean = anisotropy_sum / static_cast<double>(report.vertex_count);
  report.seconds = total.seconds();
  if (report_out) *report_out = report;
  return field;
}

std::vector<SymmetricMatrix3> user_metric_from_solution(const VertexSolution& solution, std::size_t vertex_count,
                                                        const std::string& source) {
  if (solution.size() != vertex_count) {
    throw Error(source + ": has " + std::to_string(solution.size()) + " values but the surface has " + std::to_string(vertex_count) +
                " vertices");
  }
  std::vector<SymmetricMatrix3> metrics(vertex_count);
  for (std::size_t i = 0; i < vertex_count; ++i) {
    if (solution.kind == VertexSolution::Kind::kScalar) {
      const double size = solution.scalars[i];
      if (!(size > 0.0) || !std::isfinite(size)) {
        throw Error(source + ": size " + number(size) + " of vertex " + std::to_string(i + 1) + " is not " +
                    (std::isnan(size) || std::isinf(size) ? "a finite number" : "positive") + " (a length in mm)");
      }
      metrics[i] = SymmetricMatrix3::isotropic(size);
    } else {
      metrics[i] = solution.tensors[i];
      if (!positive_definite(metrics[i])) throw Error(source + ": the tensor of vertex " + std::to_string(i + 1) + " is not positive definite");
    }
  }
  return metrics;
}

VertexSolution to_solution(const MetricField& field) {
  VertexSolution solution;
  if (field.anisotropic) {
    solution.kind = VertexSolution::Kind::kTensor;
    solution.tensors = field.metrics;
  } else {
    solution.kind = VertexSolution::Kind::kScalar;
    solution.scalars.reserve(field.metrics.size());
    for (const SymmetricMatrix3& m : field.metrics) solution.scalars.push_back(1.0 / std::sqrt(m.xx));
  }
  return solution;
}

}  // namespace anatomesh
