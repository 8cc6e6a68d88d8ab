// The runner: per case, read → surface → smooth → volume → write, with a report of every step.
#include "anatomesh/pipeline/runner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "anatomesh/core/error.h"
#include "anatomesh/core/timer.h"
#include "anatomesh/extraction/extract_surface.h"
#include "anatomesh/image_io/image_io.h"
#include "anatomesh/mesh_io/atomic_file.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/mesh_io/volume_io.h"
#include "anatomesh/metric/metric_operations.h"
#include "anatomesh/phantoms/phantoms.h"
#include "anatomesh/pipeline/report.h"
#include "anatomesh/smoothing/taubin_smoothing.h"
#include "anatomesh/pipeline/label_boundary_distance.h"
#include "anatomesh/pipeline/slice_input.h"
#include "anatomesh/verification/self_intersection.h"
#include "anatomesh/reconstruction/point_cloud.h"
#include "anatomesh/mesh_io/solution_io.h"
#include "anatomesh/volume/cap_open_ends.h"
#include "anatomesh/volume/tetrahedralize.h"

namespace anatomesh::pipeline {
namespace {

constexpr const char* kVersion = "0.1.0";

bool is_image_path(const std::filesystem::path& path) {
  if (std::filesystem::is_directory(path)) return true;  // a DICOM series folder
  const std::string extension = lowercase_extension(path);
  for (const char* image_extension : {".nii", ".nii.gz", ".mha", ".mhd", ".nrrd", ".nhdr", ".dcm"}) {
    if (extension == image_extension) return true;
  }
  return false;
}

void write_json_atomically(const nlohmann::json& json, const std::filesystem::path& path) {
  write_file_atomically(path, [&](const std::filesystem::path& temporary) {
    std::ofstream stream(temporary, std::ios::binary);
    stream << json.dump(2) << "\n";
    stream.close();
    if (!stream) throw Error(path.string() + ": could not write the report");
  });
}

// The files an input consists of: a MetaImage or detached NRRD header names its data files
// (one, a LIST, or a printf pattern with min max step), and a report must pin those too.
std::vector<std::filesystem::path> input_files(const std::filesystem::path& input) {
  std::vector<std::filesystem::path> files{input};
  const std::string extension = lowercase_extension(input);
  if (extension != ".mhd" && extension != ".nhdr") return files;
  std::ifstream stream(input);
  std::string line;
  const auto folder = input.parent_path();
  const std::string key = extension == ".mhd" ? "ElementDataFile" : "data file:";
  bool list = false;
  while (std::getline(stream, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (list) {
      if (!line.empty()) files.push_back(folder / line);
      continue;
    }
    if (extension == ".nhdr" && line.rfind("datafile:", 0) == 0) line = "data file:" + line.substr(9);
    if (line.rfind(key, 0) != 0) continue;
    std::string value = line.substr(line.find(extension == ".mhd" ? '=' : ':') + 1);
    std::istringstream words(value);
    std::string first;
    words >> first;
    if (first == "LIST") {
      list = true;
      continue;
    }
    if (first == "LOCAL") continue;
    long minimum = 0, maximum = 0, step = 0;
    if (first.find('%') != std::string::npos && (words >> minimum >> maximum >> step) && step != 0) {
      for (long i = minimum; step > 0 ? i <= maximum : i >= maximum; i += step) {
        std::vector<char> name(first.size() + 32);
        std::snprintf(name.data(), name.size(), first.c_str(), i);
        files.push_back(folder / name.data());
      }
    } else {
      files.push_back(folder / first);
    }
  }
  return files;
}

}  // namespace

PhantomOptions phantom_options(const CaseConfig& config) {
  PhantomOptions options;
  options.shape = *parse_phantom_shape(config.get_string("phantom.shape"));
  options.size_mm = config.get_real("phantom.size");
  const auto spacing = config.get_real_list("phantom.spacing");
  options.spacing = {spacing[0], spacing[1], spacing[2]};
  options.rotation_deg = config.get_real("phantom.rotation_deg");
  options.flip_k = config.get_bool("phantom.flip_k");
  options.noise = config.get_real("phantom.noise");
  options.seed = static_cast<std::uint32_t>(config.get_integer("phantom.seed"));
  return options;
}

// Ids for a message: "3 7 12".
static std::string id_list(const std::set<std::int32_t>& ids) {
  std::string text;
  for (const std::int32_t id : ids) text += (text.empty() ? "" : " ") + std::to_string(id);
  return text;
}

// The labels the live triangles of `surface` carry.
static std::set<std::int32_t> labels_on(const SurfaceMesh& surface) {
  std::set<std::int32_t> labels;
  for (std::uint32_t t = 0; t < surface.triangle_slot_count(); ++t) {
    if (surface.is_triangle_alive(TriangleId(t))) labels.insert(surface.label(TriangleId(t)));
  }
  return labels;
}

void write_surface_warning_of_lost_labels(const SurfaceMesh& surface, const std::filesystem::path& path, const Logger& logger) {
  if (!surface_format_keeps_labels(path)) {
    const std::set<std::int32_t> labels = labels_on(surface);
    if (labels.size() > 1 || (labels.size() == 1 && *labels.begin() != 0)) {
      logger.warning(path.string() + ": this format keeps no triangle labels; the surface's " + std::to_string(labels.size()) +
                     " label(s) are not written (.vtp, .vtk, .ply, .obj and .mesh keep them)");
    }
  }
  write_surface(surface, path);
}

void warn_of_unused_names(const TetMesh& volume, const VolumeWriteOptions& names, const Logger& logger) {
  const std::set<std::int32_t> face_ids(volume.boundary_labels.begin(), volume.boundary_labels.end());
  const std::set<std::int32_t> regions(volume.region_labels.begin(), volume.region_labels.end());
  for (const auto& [id, name] : names.face_names) {
    if (!face_ids.count(id)) {
      logger.warning("volume.face_names: face id " + std::to_string(id) + " ('" + name + "') is not in the mesh; its face ids are " + id_list(face_ids));
    }
  }
  for (const auto& [id, name] : names.region_names) {
    if (!regions.count(id)) {
      logger.warning("volume.region_names: region " + std::to_string(id) + " ('" + name + "') is not in the mesh; its regions are " + id_list(regions));
    }
  }
}

// A user should know of voxels that are not numbers (a masked float map, a corrupt file): the
// extraction counts them as outside.
nlohmann::json image_json(const Image& image, const std::string& source, const Logger& logger) {
  const auto non_finite = static_cast<std::size_t>(
      std::count_if(image.values.begin(), image.values.end(), [](float value) { return !std::isfinite(value); }));
  if (non_finite > 0) {
    logger.warning(source + ": " + std::to_string(non_finite) + " voxels are not numbers (NaN or infinite); they count as outside");
  }
  return {{"size", image.size},
          {"spacing_mm", {image.spacing.x, image.spacing.y, image.spacing.z}},
          {"origin_mm", {image.origin.x, image.origin.y, image.origin.z}},
          {"direction", image.direction},
          {"non_finite_voxels", non_finite}};
}

namespace {
std::string value_text(float value) {
  std::ostringstream stream;
  stream << value;
  return stream.str();
}
}  // namespace

ExtractionOptions extraction_options(const CaseConfig& config, const Image& image, const Logger& logger) {
  ExtractionOptions options;
  std::size_t fractional = 0;  // voxels of a value that is no label (not an integer)
  float fractional_example = 0.0f;
  if (!config.has_value("surface.labels") && !config.has_value("surface.threshold")) {
    // Neither given: every label of the map above background 0. Only integer values are labels:
    // rounded, a grey image's 1.5 and 2.7 became labels 2 and 3, which the extraction then
    // reported missing.
    std::vector<bool> seen;
    for (float value : image.values) {
      if (!std::isfinite(value)) continue;
      if (value != std::floor(value)) {
        if (fractional++ == 0) fractional_example = value;
        continue;
      }
      if (value <= 0.0f || value > 65535.0f) continue;
      const auto label = static_cast<std::size_t>(value);
      if (label >= seen.size()) seen.resize(label + 1, false);
      seen[label] = true;
    }
    for (std::size_t label = 1; label < seen.size(); ++label) {
      if (seen[label]) options.labels.push_back(static_cast<std::int32_t>(label));
    }
    if (options.labels.empty() && fractional > 0) {
      throw Error(image_source(config) + ": not a label map: " + std::to_string(fractional) + " voxels hold values that are not integers (" +
                  value_text(fractional_example) + ", ...) and none holds a label above 0; for a grey image give surface.threshold");
    }
    if (fractional > 0) {
      logger.warning(image_source(config) + ": " + std::to_string(fractional) + " voxels hold values that are not integers (" +
                     value_text(fractional_example) + ", ...); they belong to no label");
    }
  }
  for (std::int64_t label : config.get_integer_list("surface.labels")) options.labels.push_back(static_cast<std::int32_t>(label));
  if (config.has_value("surface.threshold")) {
    options.threshold = config.get_real("surface.threshold");
    options.inside = config.get_string("surface.inside") == "below" ? InsideSide::kBelow : InsideSide::kAbove;
  }
  options.largest_component = config.get_bool("surface.largest_component");
  if (options.labels.empty() && !options.threshold) {
    // Neither given and no label in the map: say so, naming the image (the extraction's own
    // message asked for labels or a threshold, as if the user had left out a key).
    throw Error(image_source(config) + ": no voxel holds a label above 0: nothing to extract; "
                "for a grey image give surface.threshold");
  }
  return options;
}

std::string image_source(const CaseConfig& config) {
  if (config.has_value("phantom.shape")) return "the " + config.get_string("phantom.shape") + " phantom";
  return config.has_value("input") ? config.get_string("input") : std::string("the image");
}

SurfaceMesh extract_case_surface(const Image& image, const ExtractionOptions& options, const CaseConfig& config,
                                 ExtractionReport* report, const Logger& logger) {
  ExtractionReport own_report;
  ExtractionReport& extraction = report ? *report : own_report;
  SurfaceMesh surface;
  try {
    surface = extract_surface(image, options, &extraction, logger);
  } catch (const Error& error) {
    // The extraction knows the voxels, not the file they came from.
    throw Error(image_source(config) + ": " + error.what());
  }
  // The surface is the boundary of the selected labels' union: a label enclosed by the others
  // (a nested shell's inner label) has no triangle on it, and a user should hear of that.
  if (!options.labels.empty()) {
    const std::set<std::int32_t> on_surface = labels_on(surface);
    std::set<std::int32_t> missing;
    for (const std::int32_t label : extraction.labels_found) {
      if (!on_surface.count(label)) missing.insert(label);
    }
    if (!missing.empty()) {
      logger.warning(image_source(config) + ": label(s) " + id_list(missing) +
                     " have no triangle on the surface: they are enclosed by the other selected labels (the surface is the "
                     "boundary of their union) or were dropped with the smaller components");
    }
  }
  return surface;
}

SmoothingOptions smoothing_options(const CaseConfig& config) {
  SmoothingOptions options;
  options.iterations = static_cast<int>(config.get_integer("smooth.iterations"));
  options.lambda = config.get_real("smooth.lambda");
  options.mu = config.get_real("smooth.mu");
  options.weighting = config.get_string("smooth.weighting") == "inverse_distance" ? SmoothingWeighting::kInverseDistance
                                                                                   : SmoothingWeighting::kUniform;
  options.keep_boundaries = config.get_bool("smooth.keep_boundaries");
  options.keep_label_interfaces = config.get_bool("smooth.keep_label_interfaces");
  options.prevent_self_intersections = config.get_bool("smooth.prevent_self_intersections");
  options.tangential_iterations = static_cast<int>(config.get_integer("smooth.tangential_iterations"));
  options.min_thickness_fraction = config.get_real("smooth.min_thickness_fraction");
  return options;
}

namespace {

// A section's tolerance: its hausdorff key when given, otherwise its hausdorff_relative (which has
// a default), never both (finalize_case refuses that).
void read_tolerance(const CaseConfig& config, const std::string& section, std::optional<double>& hausdorff,
                    std::optional<double>& hausdorff_relative) {
  if (config.has_value(section + ".hausdorff")) {
    hausdorff = config.get_real(section + ".hausdorff");
  } else {
    hausdorff_relative = config.get_real(section + ".hausdorff_relative");
  }
}

}  // namespace

SimplifyOptions simplify_options(const CaseConfig& config) {
  SimplifyOptions options;
  read_tolerance(config, "simplify", options.hausdorff, options.hausdorff_relative);
  options.normal_angle_deg = config.get_real("simplify.normal_angle_deg");
  options.ridge_angle_deg = config.get_real("simplify.ridge_angle_deg");
  options.min_quality = config.get_real("simplify.min_quality");
  options.passes = static_cast<int>(config.get_integer("simplify.passes"));
  return options;
}

nlohmann::json run_smooth_stage(SurfaceMesh& surface, const CaseConfig& config, const Logger& logger) {
  nlohmann::json json;
  if (config.get_bool("smooth.preserve_ridges")) {
    json["features"] = to_json(detect_features(surface, {.ridge_angle_deg = config.get_real("smooth.ridge_angle_deg")}));
  }
  const SmoothingOptions options = smoothing_options(config);
  const SurfaceMesh input = options.min_thickness_fraction > 0.0 ? surface : SurfaceMesh{};
  json["smoothing"] = to_json(smooth_taubin(surface, options, logger));
  json["checks"] = surface_checks_json(surface);
  // The thickness bound, measured apart from it: how far each vertex of a thin part went in.
  if (options.min_thickness_fraction > 0.0) {
    const ThicknessReport thickness = measure_thickness_kept(input, surface, {.fraction = options.min_thickness_fraction});
    json["thickness"] = to_json(thickness);
    json["promises_kept"] = thickness.vertices_over_bound == 0;
    if (thickness.vertices_over_bound > 0) {
      throw StageFailure("smooth: " + std::to_string(thickness.vertices_over_bound) + " vertices of thin parts moved inward by more than " +
                             std::to_string(thickness.bound) + " of their thickness (at most " +
                             std::to_string(thickness.max_inward_ratio) + ")",
                         json);
    }
  }
  return json;
}

namespace {

// The promises a surface stage (simplify, remesh) keeps, measured apart from it: the two-sided
// distance within its bound (sampling finds the supremum only up to its spacing, so 2% slack is
// allowed), the Euler characteristic and components of its input, manifold if the input was, no
// crossing. Each broken one is a phrase of the returned text; empty when all hold.
std::string broken_surface_promises(const HausdorffReport& distance, double bound_mm, const SurfaceCheckReport& input_checks,
                                    const nlohmann::json& checks) {
  std::string broken;
  if (distance.max_mm > 1.02 * bound_mm) {
    broken += " measured Hausdorff distance " + std::to_string(distance.max_mm) + " mm exceeds the bound " + std::to_string(bound_mm) + " mm;";
  }
  if (checks["euler_characteristic"].get<long>() != input_checks.euler_characteristic ||
      checks["components"].get<std::size_t>() != input_checks.component_count) {
    broken += " topology changed (Euler " + std::to_string(input_checks.euler_characteristic) + " -> " +
              std::to_string(checks["euler_characteristic"].get<long>()) + ", components " +
              std::to_string(input_checks.component_count) + " -> " + std::to_string(checks["components"].get<std::size_t>()) + ");";
  }
  if (input_checks.manifold && !checks["manifold"].get<bool>()) broken += " the result is not manifold;";
  if (checks["self_intersecting_pairs"].get<std::size_t>() > 0) {
    broken += " " + std::to_string(checks["self_intersecting_pairs"].get<std::size_t>()) + " self-intersecting triangle pairs;";
  }
  return broken;
}

}  // namespace

namespace {

// A surface stage promises no crossing in its output and keeps the input's shape: on an input
// that crosses itself it can only fail, after its work, blaming its own output ("18
// self-intersecting triangle pairs"). Refused up front, naming the input's crossing.
void require_no_crossing(const SurfaceMesh& input, const std::string& stage) {
  const SelfIntersectionReport crossings = find_self_intersections(input, 1);
  if (crossings.intersecting_pair_count == 0) return;
  const auto [first, second] = crossings.pairs.front();
  throw Error(stage + ": the input surface crosses itself (" + std::to_string(crossings.intersecting_pair_count) +
              " triangle pairs, e.g. triangles " + std::to_string(first) + " and " + std::to_string(second) +
              "); repair it first (separate the touching parts)");
}

// Inputs a surface stage meshes as they are, where the user hears why the result looks as it
// does: a probe gave two spheres that share one vertex (kept, and non-manifold in the output) and
// a triangle soup with no vertex shared (every size went to h_min, and remesh then blamed a
// crossing).
void warn_of_unusual_input(const SurfaceCheckReport& checks, const std::string& stage, const Logger& logger) {
  if (checks.non_manifold_vertex_count > 0) {
    logger.warning(stage + ": the input has " + std::to_string(checks.non_manifold_vertex_count) +
                   " non-manifold vertex(es), where several fans of triangles meet at one point; they stay where they are and "
                   "the output is non-manifold there too");
  }
  if (checks.closed && checks.consistently_oriented && !checks.outward) {
    logger.warning(stage + ": the input's triangles face inward (its enclosed volume is " + std::to_string(checks.enclosed_volume_mm3) +
                   " mm³); the output keeps that orientation, which the volume stage and solvers read as inside out");
  }
  if (checks.edge_count > 0 && 2 * checks.boundary_edge_count > checks.edge_count) {
    logger.warning(stage + ": " + std::to_string(checks.boundary_edge_count) + " of the input's " + std::to_string(checks.edge_count) +
                   " edges are boundary edges, in " + std::to_string(checks.component_count) +
                   " components: a triangle soup whose coincident vertices are not shared? Weld them first (STL files are "
                   "welded when read)");
  }
}

}  // namespace

nlohmann::json run_simplify_stage(SurfaceMesh& surface, const SimplifyOptions& options, const Logger& logger) {
  const SurfaceCheckReport input_checks = check_surface(surface);
  warn_of_unusual_input(input_checks, "simplify", logger);
  require_no_crossing(surface, "simplify");
  const SurfaceMesh input = surface;
  nlohmann::json json;
  const SimplifyReport report = simplify(surface, options, logger);
  json["simplification"] = to_json(report);
  json["checks"] = surface_checks_json(surface);
  // The promise, measured independently: two-sided Hausdorff by dense sampling.
  const HausdorffReport distance = measure_hausdorff(surface, input, {.tolerance_mm = report.hausdorff_mm});
  json["hausdorff"] = to_json(distance);
  json["hausdorff"]["bound_mm"] = report.hausdorff_mm;
  std::string broken = broken_surface_promises(distance, report.hausdorff_mm, input_checks, json["checks"]);
  json["promises_kept"] = broken.empty();
  if (!broken.empty()) throw StageFailure("simplify: the geometric mesh breaks its promises:" + broken, json);
  return json;
}

ReconstructionOptions reconstruction_options(const CaseConfig& config) {
  ReconstructionOptions options;
  options.method = *parse_reconstruction_method(config.get_string("reconstruct.method"));
  options.scale = config.get_real("reconstruct.scale");
  options.neighbors = static_cast<int>(config.get_integer("reconstruct.neighbors"));
  options.outlier_percentage = config.get_real("reconstruct.outlier_percentage");
  options.outlier_spacing_factor = config.get_real("reconstruct.outlier_spacing_factor");
  options.grid_cell_mm = config.get_real("reconstruct.grid_cell");
  options.fill_holes = config.get_bool("reconstruct.fill_holes");
  options.largest_component = config.get_bool("reconstruct.largest_component");
  options.label = static_cast<std::int32_t>(config.get_integer("reconstruct.label"));
  options.advancing_front_radius_ratio_bound = config.get_real("reconstruct.radius_ratio_bound");
  options.advancing_front_beta = config.get_real("reconstruct.beta");
  options.advancing_front_max_perimeter_spacings = config.get_real("reconstruct.max_perimeter");
  options.scale_space_iterations = static_cast<int>(config.get_integer("reconstruct.scale_space_iterations"));
  options.poisson_distance_spacing_factor = config.get_real("reconstruct.poisson_distance");
  return options;
}

nlohmann::json run_reconstruct_stage(SurfaceMesh& surface, PointCloud cloud, const CaseConfig& config, const Logger& logger) {
  ReconstructionReport reconstruction;
  surface = reconstruct_surface(std::move(cloud), reconstruction_options(config), &reconstruction, logger);
  return {{"reconstruction", to_json(reconstruction)}, {"checks", surface_checks_json(surface)}};
}

namespace {

// The size keys the metric and remesh sections share (MMG's hmin, hmax, hsiz, hgrad, and the
// anisotropy and ridge angle).
void read_metric_sizes(const CaseConfig& config, const std::string& section, MetricOptions& options) {
  if (config.has_value(section + ".h_min")) options.h_min = config.get_real(section + ".h_min");
  if (config.has_value(section + ".h_max")) options.h_max = config.get_real(section + ".h_max");
  if (config.has_value(section + ".h_size")) options.h_size = config.get_real(section + ".h_size");
  options.gradation = config.get_real(section + ".gradation");
  options.anisotropic = config.get_bool(section + ".anisotropic");
  options.ridge_angle_deg = config.get_real(section + ".ridge_angle_deg");
  options.corner_proximity = config.get_bool(section + ".corner_proximity");
}

// The user metric named by `key` (a .sol, relative to the config), one value per vertex slot of the
// surface it is for; empty when the key is not given.
std::vector<SymmetricMatrix3> read_user_metric(const CaseConfig& config, const std::string& key, const SurfaceMesh& surface) {
  if (!config.has_value(key)) return {};
  const std::filesystem::path file = resolve_path(config, config.get_string(key));
  const VertexSolution solution = read_medit_solution(file);
  const std::size_t vertex_count = surface.vertex_slot_count(), dropped = surface.dropped_vertex_count();
  if (dropped > 0 && solution.size() == vertex_count + dropped) {
    // A field written for the file's own vertex list, unreferenced vertices and all: which value
    // belongs to which used vertex is not known once they are dropped (a probe's bunny: 35,947
    // listed, 34,834 used), so it is refused with what to give instead.
    throw Error(file.string() + " (" + key + "): has " + std::to_string(solution.size()) + " values, one per vertex of the input file, but " +
                std::to_string(dropped) + " of those vertices are used by no triangle and were dropped: give one value per used vertex, "
                "in the file's order (" + std::to_string(vertex_count) + " values)");
  }
  return user_metric_from_solution(solution, vertex_count, file.string() + " (" + key + ")");
}

}  // namespace

MetricOptions metric_options(const CaseConfig& config) {
  MetricOptions options;
  if (config.has_value("metric.hausdorff")) {
    options.hausdorff = config.get_real("metric.hausdorff");
  } else {
    options.hausdorff_relative = config.get_real("metric.hausdorff_relative");
  }
  read_metric_sizes(config, "metric", options);
  options.curvature.rings = static_cast<int>(config.get_integer("metric.rings"));
  return options;
}

MetricStageResult run_metric_stage(const SurfaceMesh& surface, const CaseConfig& config, nlohmann::json& stage_json,
                                   const Logger& logger) {
  MetricStageResult result{surface, {}};
  result.surface.compact();
  warn_of_unusual_input(check_surface(result.surface), "metric", logger);
  MetricOptions options = metric_options(config);
  options.user_metric = read_user_metric(config, "metric.size_file", result.surface);
  MetricReport report;
  result.field = compute_metric(result.surface, options, &report, logger);
  stage_json["metric"] = {{"vertices", report.vertex_count},
                          {"hausdorff_mm", report.hausdorff_mm},
                          {"h_min_mm", report.h_min_mm},
                          {"h_max_mm", report.h_max_mm},
                          {"gradation", report.gradation},
                          {"anisotropic", report.anisotropic},
                          {"ridge_edges", report.ridge_edge_count},
                          {"ridge_vertices_with_sides", report.multi_side_vertex_count},
                          {"fallback_estimates", report.fallback_estimate_count},
                          {"corner_proximity", options.corner_proximity},
                          {"proximity_sized_vertices", report.proximity_sized_vertex_count},
                          {"h_min_raised_vertices", report.h_min_raised_vertex_count},
                          {"size_min_mm", report.size_min_mm},
                          {"size_max_mm", report.size_max_mm},
                          {"size_mean_mm", report.size_mean_mm},
                          {"anisotropy_min", report.anisotropy_min},
                          {"anisotropy_mean", report.anisotropy_mean},
                          {"anisotropy_max", report.anisotropy_max},
                          {"gradation_corrected_vertices", report.gradation_report.corrected_vertices},
                          {"gradation_floored_vertices", report.gradation_report.floored_vertices},
                          {"gradation_edge_checks", report.gradation_report.edge_checks},
                          {"curvature_seconds", report.curvature_seconds},
                          {"metric_seconds", report.metric_seconds},
                          {"gradation_seconds", report.gradation_report.seconds},
                          {"seconds", report.seconds}};
  return result;
}

namespace {

nlohmann::json to_json(const UnitMeshReport& r) {
  nlohmann::json lengths = nlohmann::json::array();
  for (std::size_t b = 0; b < r.length_histogram.size(); ++b) {
    const double lower = b == 0 ? 0.0 : UnitMeshReport::kLengthBinEdges[b - 1];
    const double upper = b < UnitMeshReport::kLengthBinEdges.size() ? UnitMeshReport::kLengthBinEdges[b] : -1.0;
    lengths.push_back({{"from", lower}, {"to", upper < 0.0 ? nlohmann::json("inf") : nlohmann::json(upper)}, {"edges", r.length_histogram[b]}});
  }
  return {{"edges", r.edge_count},
          {"triangles", r.triangle_count},
          {"mean_edge_length", r.mean_edge_length},
          {"min_edge_length", r.min_edge_length},
          {"max_edge_length", r.max_edge_length},
          {"fraction_unit_edges", r.fraction_unit_edges},
          {"mean_quality", r.mean_quality},
          {"min_quality", r.min_quality},
          {"max_gradation", r.max_gradation},
          {"mean_gradation", r.mean_gradation},
          {"edge_length_histogram", lengths},
          {"quality_histogram", r.quality_histogram}};
}

}  // namespace

MetricField run_remesh_stage(SurfaceMesh& surface, const CaseConfig& config, nlohmann::json& stage_json, const Logger& logger) {
  surface.compact();
  const SurfaceCheckReport input_checks = check_surface(surface);
  warn_of_unusual_input(input_checks, "remesh", logger);
  require_no_crossing(surface, "remesh");
  const SurfaceMesh input = surface;
  RemeshOptions options;
  read_tolerance(config, "remesh", options.hausdorff, options.hausdorff_relative);
  options.ridge_angle_deg = config.get_real("remesh.ridge_angle_deg");
  options.normal_angle_deg = config.get_real("remesh.normal_angle_deg");
  options.min_quality = config.get_real("remesh.min_quality");
  options.iterations = static_cast<int>(config.get_integer("remesh.iterations"));
  options.max_triangles = static_cast<std::size_t>(config.get_integer("remesh.max_triangles"));
  const double epsilon = resolve_remesh_hausdorff(surface, options);
  // The metric for ε/2: a chord of length √2 (the longest a unit mesh keeps) then deviates by ε.
  MetricOptions metric;
  metric.hausdorff = 0.5 * epsilon;
  read_metric_sizes(config, "remesh", metric);
  metric.line_hausdorff = config.get_real("remesh.line_tolerance") * epsilon;
  metric.user_metric = read_user_metric(config, "remesh.metric_file", surface);

  // One attempt on `surface`: metric, remesher, and the promises measured apart from the
  // remesher; what it broke goes to broken_areas (label areas) and broken (the rest).
  MetricField result;
  std::string broken, broken_areas;
  const nlohmann::json incoming = stage_json;  // what the caller put there (caps, the stage's name)
  const auto attempt = [&] {
    stage_json = incoming;
    MetricReport metric_report;
    const MetricField field = compute_metric(surface, metric, &metric_report, logger);
    RemeshReport report;
    result = remesh(surface, field, options, &report, logger);
    nlohmann::json refusals;
    for (std::size_t r = 0; r < report.refusal_counts.size(); ++r) {
      refusals[std::string(remesh_refusal_name(static_cast<RemeshRefusal>(r)))] = report.refusal_counts[r];
    }
    stage_json["remeshing"] = {{"input_vertices", report.input_vertex_count},
                               {"input_triangles", report.input_triangle_count},
                               {"output_vertices", report.output_vertex_count},
                               {"output_triangles", report.output_triangle_count},
                               {"hausdorff_mm", report.hausdorff_mm},
                               {"metric_hausdorff_mm", metric_report.hausdorff_mm},
                               {"line_hausdorff_mm", metric.line_hausdorff},
                               {"line_sized_vertices", metric_report.line_sized_vertex_count},
                               {"corner_proximity", metric.corner_proximity},
                               {"proximity_sized_vertices", metric_report.proximity_sized_vertex_count},
                               {"h_min_raised_vertices", metric_report.h_min_raised_vertex_count},
                               {"h_min_mm", metric_report.h_min_mm},
                               {"h_max_mm", metric_report.h_max_mm},
                               {"gradation", metric_report.gradation},
                               {"anisotropic", report.anisotropic},
                               {"iterations", report.iterations_run},
                               {"estimated_triangles", report.estimated_triangle_count},
                               {"splits", report.split_count},
                               {"collapses", report.collapse_count},
                               {"flips", report.flip_count},
                               {"relocations", report.relocation_count},
                               {"ridge_merges", report.ridge_merge_count},
                               {"unlinked_merges", report.unlinked_merge_count},
                               {"cap_folds", report.cap_fold_count},
                               {"double_cap_folds", report.double_cap_fold_count},
                               {"middle_collapses", report.middle_collapse_count},
                               {"chord_splits", report.chord_split_count},
                               {"refusals", refusals},
                               {"features", to_json(report.features)},
                               {"input_in_metric", to_json(report.input_unit_mesh)},
                               {"output_in_metric", to_json(report.output_unit_mesh)},
                               {"metric_seconds", metric_report.seconds},
                               {"support_seconds", report.support_seconds},
                               {"seconds", report.seconds}};
    stage_json["checks"] = surface_checks_json(surface);
    stage_json["quality"] = to_json(measure_triangle_quality(surface));
    const HausdorffReport distance = measure_hausdorff(surface, input, {.tolerance_mm = epsilon});
    stage_json["hausdorff"] = to_json(distance);
    stage_json["hausdorff"]["bound_mm"] = epsilon;
    broken = broken_surface_promises(distance, epsilon, input_checks, stage_json["checks"]);
    broken_areas.clear();
    const auto areas_before = area_per_label(input), areas_after = area_per_label(surface);
    nlohmann::json label_areas = nlohmann::json::array();
    for (const auto& [label, area] : areas_before) {
      const double after = areas_after.count(label) ? areas_after.at(label) : 0.0;
      const double change = area > 0.0 ? after / area - 1.0 : 0.0;
      label_areas.push_back({{"label", label}, {"input_mm2", area}, {"output_mm2", after}, {"change", change}});
      // 1% of the area, or ε² for a label so small (under 100 ε²) that moving its outline by the
      // allowed ε alone changes it by more (the frog's label 29: 1.9 mm² at ε = 0.67 mm).
      if (std::abs(after - area) > std::max(0.01 * area, epsilon * epsilon)) {
        broken_areas += " label " + std::to_string(label) + " area changed by " + std::to_string(100.0 * change) + "%;";
      }
    }
    stage_json["label_areas"] = label_areas;
  };
  attempt();
  if (metric.corner_proximity && broken.empty() && !broken_areas.empty()) {
    // Corner proximity adds points on the smooth support, whose label areas are the smooth
    // surface's and can pass the bound measured against the chordal geometric mesh (the frog's
    // label 4 at 0.5%): mesh again without it, and say so.
    const std::string reason = "with corner proximity" + broken_areas;
    logger.warning("remesh: " + reason + " meshing again without corner proximity");
    metric.corner_proximity = false;
    surface = input;
    attempt();
    stage_json["corner_proximity_fallback"] = reason;
  }
  broken += broken_areas;
  stage_json["promises_kept"] = broken.empty();
  if (!broken.empty()) throw StageFailure("remesh: the computational mesh breaks its promises:" + broken, stage_json);
  // Unit edges are the aim, not a promise: a surface whose features the metric cannot follow (a
  // 100 x 0.01 x 0.01 mm box, every operation refused) came back unchanged and silent.
  const double unit = stage_json["remeshing"]["output_in_metric"]["fraction_unit_edges"].get<double>();
  // A given h_min gives way to the distance bound: an edge whose collapse would take the surface
  // farther than ε from its input stays, however short. A probe asked for h_min 2 mm on a torus
  // meshed at ε = 0.04 mm and got edges of a tenth of that, warned of only by the unit-edge share.
  if (config.has_value("remesh.h_min")) {
    const double h_min = config.get_real("remesh.h_min");
    std::size_t edges = 0, short_edges = 0;
    for (std::uint32_t c = 0; c < 3 * surface.triangle_slot_count(); ++c) {
      const Corner corner(c);
      if (!surface.is_triangle_alive(SurfaceMesh::triangle_of(corner))) continue;
      const Corner other = surface.opposite(corner);
      if (other.valid() && other.index() < c) continue;
      ++edges;
      const double length = distance(surface.position(surface.vertex(SurfaceMesh::next(corner))),
                                     surface.position(surface.vertex(SurfaceMesh::prev(corner))));
      short_edges += length < h_min / std::sqrt(2.0) ? 1 : 0;
    }
    stage_json["edges_shorter_than_h_min"] = short_edges;
    if (edges > 0 && 10 * short_edges > edges) {
      logger.warning("remesh: " + std::to_string(short_edges) + " of " + std::to_string(edges) + " edges are shorter than h_min/sqrt(2) (h_min " +
                     std::to_string(h_min) + " mm): the Hausdorff tolerance (" + std::to_string(epsilon) +
                     " mm) keeps them, since collapsing them would take the surface farther from its input; a larger tolerance lets "
                     "h_min act");
    }
  }
  if (unit < 0.5) {
    logger.warning("remesh: only " + std::to_string(100.0 * unit) +
                   "% of the edges are unit in the metric; see the refusals in the report (features closer than the sizes, "
                   "or a tolerance too tight to move)");
  }
  return result;
}

VolumeOptions volume_options(const CaseConfig& config) {
  VolumeOptions options;
  options.quality = config.get_real("volume.quality");
  options.min_dihedral_deg = config.get_real("volume.min_dihedral_deg");
  options.max_volume_mm3 = config.get_real("volume.max_volume");
  options.timeout_seconds = config.get_real("volume.timeout_seconds");
  options.preflight = config.get_bool("volume.preflight");
  options.gradation = config.get_real("volume.volume_gradation");
  options.optimization_level = static_cast<int>(config.get_integer("volume.optimization_level"));
  options.repair_slivers = config.get_bool("volume.repair_slivers");
  return options;
}

namespace {

// Sizes at the vertex slots of `surface`: its first `metric_vertex_count` vertices from the
// .sol (a scalar size, or the smallest size of a tensor), the others (cap
// points) from their edge lengths.
std::vector<double> sizes_from_metric(const VertexSolution& solution, const std::string& source, const SurfaceMesh& surface,
                                      std::size_t metric_vertex_count) {
  if (solution.size() != metric_vertex_count || surface.vertex_slot_count() != surface.vertex_count()) {
    throw Error(source + " has " + std::to_string(solution.size()) + " values for a surface of " +
                std::to_string(metric_vertex_count) + " vertices");
  }
  // Tensors as the metric and remesh stages read them: one that is not positive definite is
  // refused there, and was taken here by its smallest eigenvalue's size.
  if (solution.kind != VertexSolution::Kind::kScalar) user_metric_from_solution(solution, metric_vertex_count, source);
  std::vector<double> sizes = mean_incident_edge_lengths(surface);
  for (std::size_t v = 0; v < metric_vertex_count; ++v) {
    const double size = solution.kind == VertexSolution::Kind::kScalar
                            ? solution.scalars[v]
                            : size_range(solution.tensors[v])[0];
    if (!(std::isfinite(size) && size > 0.0)) {
      throw Error(source + ": the size at vertex " + std::to_string(v + 1) + " is not a positive length");
    }
    sizes[v] = size;
  }
  return sizes;
}

}  // namespace

VolumeWriteOptions volume_write_options(const CaseConfig& config) {
  VolumeWriteOptions options;
  options.face_names = parse_id_names(config, "volume.face_names");
  options.region_names = parse_id_names(config, "volume.region_names");
  return options;
}

nlohmann::json cap_surface_open_ends(SurfaceMesh& surface, const Logger& logger) {
  std::int32_t largest_label = 0;
  for (std::uint32_t t = 0; t < surface.triangle_slot_count(); ++t) {
    if (surface.is_triangle_alive(TriangleId(t))) largest_label = std::max(largest_label, surface.label(TriangleId(t)));
  }
  CapReport caps;
  surface = cap_open_ends(surface, largest_label + 1, &caps);
  nlohmann::json list = nlohmann::json::array();
  for (const CapReport::Cap& cap : caps.caps) {
    list.push_back({{"face_id", cap.face_id}, {"boundary_edges", cap.boundary_edge_count}, {"perimeter_mm", cap.perimeter_mm},
                    {"area_mm2", cap.area_mm2}, {"triangles", cap.triangle_count},
                    {"centre_mm", {cap.centre.x, cap.centre.y, cap.centre.z}}});
  }
  logger.info("capped " + std::to_string(caps.caps.size()) + " open ends");
  return list;
}

TetMesh run_volume_stage(SurfaceMesh& surface, const CaseConfig& config, nlohmann::json& stage_json, const Logger& logger,
                         const VertexSolution* computed_metric, bool already_capped) {
  const std::size_t input_vertex_count = surface.vertex_count();
  if (config.get_bool("volume.cap_open_ends") && !already_capped) stage_json["caps"] = cap_surface_open_ends(surface, logger);
  VolumeOptions options = volume_options(config);
  if (config.has_value("volume.surface_metric")) {
    const std::filesystem::path path = resolve_path(config, config.get_string("volume.surface_metric"));
    options.surface_sizes = sizes_from_metric(read_medit_solution(path), path.string() + " (volume.surface_metric)", surface,
                                              input_vertex_count);
    stage_json["size_source"] = "volume.surface_metric";
  } else if (computed_metric) {
    options.surface_sizes = sizes_from_metric(*computed_metric, "the metric stage's field", surface, input_vertex_count);
    stage_json["size_source"] = "metric stage";
  } else {
    stage_json["size_source"] = "edge lengths";
  }
  VolumeReport volume_report;
  TetMesh volume = tetrahedralize_surface(surface, options, &volume_report, logger);
  stage_json["volume"] = to_json(volume_report);
  const std::string boundary = compare_volume_boundary(volume, surface);
  stage_json["boundary_matches_surface"] = boundary.empty();
  if (!boundary.empty()) throw Error("volume: the tetrahedral boundary differs from the surface: " + boundary);
  const std::string invalid = volume.validate();
  if (!invalid.empty()) throw Error("volume: invalid tetrahedral mesh: " + invalid);
  return volume;
}

void write_preflight_findings(const SurfaceMesh& surface, const SurfaceRejectedError& error, const std::filesystem::path& path) {
  std::vector<Vector3> positions(surface.positions().begin(), surface.positions().end());
  std::vector<std::array<std::uint32_t, 3>> triangles(surface.triangle_slot_count(), {0, 0, 0});
  for (std::uint32_t t = 0; t < surface.triangle_slot_count(); ++t) {
    if (surface.is_triangle_alive(TriangleId(t))) triangles[t] = surface.triangle(TriangleId(t));
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> flagged;
  for (const auto& triangle : error.offending_triangles()) flagged.emplace_back(triangle.triangle, triangle.problems);
  write_flagged_triangles(positions, triangles, flagged, path);
}

// Extraction promises a closed, manifold, outward surface; a broken promise fails the case.
void require_closed_outward(const nlohmann::json& checks, const std::string& stage) {
  std::string broken;
  if (!checks["closed"].get<bool>()) broken += " not closed (" + std::to_string(checks["boundary_edges"].get<std::size_t>()) + " open edges);";
  if (!checks["manifold"].get<bool>()) broken += " not manifold;";
  if (!checks["outward"].get<bool>()) broken += " not outward-oriented;";
  if (checks["self_intersecting_pairs"].get<std::size_t>() > 0) {
    broken += " " + std::to_string(checks["self_intersecting_pairs"].get<std::size_t>()) + " self-intersecting triangle pairs;";
  }
  if (!broken.empty()) throw Error(stage + ": the surface fails its checks:" + broken);
}

std::size_t BatchResult::failure_count() const {
  return static_cast<std::size_t>(std::count_if(cases.begin(), cases.end(), [](const CaseResult& c) { return !c.success; }));
}

std::filesystem::path resolve_path(const CaseConfig& config, const std::string& path) {
  const std::filesystem::path given(path);
  if (given.is_absolute() || config.config_directory.empty()) return given;
  return config.config_directory / given;
}

Image load_case_image(const CaseConfig& config) {
  if (config.has_value("phantom.shape")) return make_phantom(phantom_options(config));
  return read_image(resolve_path(config, config.get_string("input")));
}

// The files a case writes besides its configured surface and volume files (MMG's convention: a
// mesh and its solution share a base name).
constexpr const char* kMetricMesh = "metric.mesh";
constexpr const char* kMetricSolution = "metric.sol";
constexpr const char* kComputationalMesh = "computational.mesh";
constexpr const char* kComputationalSolution = "computational.sol";

// Removes what an earlier run of this case may have left in its folder: the files its report.json
// lists as outputs (the config may have changed since), every file this config can write, the
// OpenFOAM case's constant/polyMesh (the folder a write replaces whole; the rest of the case,
// system/ and the user's own settings, stays), and the report itself. Only plain names in the
// case folder are touched. Returns what it removed.
std::vector<std::filesystem::path> remove_earlier_outputs(const CaseConfig& config, const std::filesystem::path& folder) {
  std::vector<std::string> names = config.get_string_list("output.surface_files");
  for (const std::string& file : config.get_string_list("output.volume_files")) names.push_back(file);
  for (const char* file : {kMetricMesh, kMetricSolution, kComputationalMesh, kComputationalSolution}) names.emplace_back(file);
  try {
    std::ifstream earlier(folder / "report.json");
    if (earlier) {
      const nlohmann::json report = nlohmann::json::parse(earlier);
      for (const auto& output : report.value("outputs", nlohmann::json::array())) {
        if (!output.is_string()) continue;
        const std::filesystem::path path(output.get<std::string>());
        if (path.parent_path().lexically_normal() == folder.lexically_normal() && path.filename() != "report.json") {
          names.push_back(path.filename().string());
        }
      }
    }
  } catch (const std::exception&) {
    // Not a report this program wrote: the config's names are still removed.
  }
  names.emplace_back("report.json");
  std::vector<std::filesystem::path> removed;
  for (const std::string& name : names) {
    const std::filesystem::path stale = folder / name;
    std::error_code error;
    if (std::filesystem::is_regular_file(stale, error) && std::filesystem::remove(stale, error)) removed.push_back(stale);
  }
  if (config.has_value("output.openfoam_directory")) {
    const std::filesystem::path poly_mesh = folder / config.get_string("output.openfoam_directory") / "constant" / "polyMesh";
    std::error_code error;
    if (std::filesystem::is_directory(poly_mesh, error) && std::filesystem::remove_all(poly_mesh, error) > 0 && !error) {
      removed.push_back(poly_mesh);
    }
  }
  return removed;
}

CaseResult run_case(const CaseConfig& config, const Logger& logger) {
  CaseResult result;
  result.name = config.get_string("name");
  result.output_directory = resolve_path(config, config.get_string("output_directory")) / result.name;
  nlohmann::json& report = result.report;
  std::vector<std::filesystem::path> earlier_outputs;  // removed, from an earlier run of this case
  report["anatomesh_version"] = kVersion;
  report["case"] = result.name;
  report["config"] = config.to_json();
  report["stages"] = nlohmann::json::array();
  const Stopwatch total;
  std::string current_stage = "read";  // named in the report when the case fails
  try {
    // Keys refused when the config was read: nothing to run. The case fails as any other, so its
    // folder gets the report that says why (a probe found only a console line) and loses an
    // earlier run's outputs, which that report would otherwise stand beside.
    if (!config.invalid.empty()) {
      current_stage = "config";
      throw Error(config.invalid);
    }
    // Outputs that cannot be written fail the case now, not after its meshing: a file where the
    // OpenFOAM case folder or a mesh file is to go (a folder in its place).
    current_stage = "write";
    if (config.has_value("output.openfoam_directory")) {
      const std::filesystem::path folder = result.output_directory / config.get_string("output.openfoam_directory");
      std::error_code error;
      if (std::filesystem::exists(folder, error) && !std::filesystem::is_directory(folder, error)) {
        throw Error(folder.string() + ": is a file, not an OpenFOAM case folder (output.openfoam_directory)");
      }
    }
    for (const char* key : {"output.surface_files", "output.volume_files"}) {
      for (const std::string& file : config.get_string_list(key)) {
        std::error_code error;
        if (std::filesystem::is_directory(result.output_directory / file, error)) {
          throw Error((result.output_directory / file).string() + ": is a folder, not a file name (" + key + ")");
        }
      }
    }
    current_stage = "read";
    // ----- read ---------------------------------------------------------------------------
    const Stopwatch read_time;
    Image image;
    bool have_image = false;
    SurfaceMesh surface;
    bool have_surface = false;
    PointCloud points;
    bool have_points = false;
    std::optional<ExtractionOptions> slice_inside;  // a slice stack's or contour field's inside, decided on reading
    nlohmann::json read_stage{{"stage", "read"}};
    if (config.has_value("phantom.shape")) {
      image = load_case_image(config);
      have_image = true;
      report["inputs"] = {{{"phantom", config.get_string("phantom.shape")}}};
      read_stage["image"] = image_json(image, image_source(config), logger);
    } else if (const SliceInputKind slice_kind =
                   slice_input_kind(config.get_string("input_kind"), resolve_path(config, config.get_string("input")));
               slice_kind != SliceInputKind::kNone) {
      // A slice stack or contour file: every slice file is hashed, then the volume (or contour
      // field) goes through the same surface stage as an image.
      const std::filesystem::path input = resolve_path(config, config.get_string("input"));
      report["inputs"] = nlohmann::json::array();
      std::vector<std::filesystem::path> files = slice_input_files(config, slice_kind, input);
      if (files.size() == 1 && files[0] == input) files = input_files(input);  // a header names its data files
      for (const auto& file : files) {
        report["inputs"].push_back(nlohmann::json{{"path", file.string()}, {"sha256", sha256_file(file)}});
      }
      SliceInput prepared = read_slice_input(config, slice_kind, input, logger);
      image = std::move(prepared.image);
      slice_inside = std::move(prepared.inside);
      have_image = true;
      read_stage["image"] = image_json(image, image_source(config), logger);
      read_stage[slice_kind == SliceInputKind::kContours ? "contours" : "slices"] = prepared.report;
    } else {
      const std::filesystem::path input = resolve_path(config, config.get_string("input"));
      if (!std::filesystem::exists(input)) throw Error(input.string() + ": input not found (key 'input')");
      report["inputs"] = nlohmann::json::array();
      for (const auto& file : input_files(input)) {
        if (!std::filesystem::exists(file)) throw Error(input.string() + ": names data file " + file.string() + ", which is missing");
        report["inputs"].push_back(nlohmann::json{{"path", file.string()}, {"sha256", sha256_file(file)}});
      }
      const std::string kind = config.get_string("input_kind");
      bool as_image = kind == "image" || (kind == "auto" && is_image_path(input));
      const bool as_points = kind == "points" || (kind == "auto" && is_point_cloud_file(input));
      if (kind == "auto" && lowercase_extension(input) == ".vtk") {
        // Legacy VTK holds images or polydata: try the image reader first.
        try {
          image = read_image(input);
          as_image = true;
        } catch (const Error&) {
          as_image = false;
        }
        have_image = as_image;
      }
      if (as_image && !have_image) {
        image = read_image(input);
        have_image = true;
      }
      if (have_image) {
        read_stage["image"] = image_json(image, image_source(config), logger);
      } else if (as_points) {
        points = read_point_cloud(input);
        have_points = true;
        read_stage["points"] = {{"points", points.positions.size()}, {"normals", points.has_normals()}};
      } else {
        surface = read_surface(input);
        have_surface = true;
        read_stage["surface"] = {{"vertices", surface.vertex_count()}, {"triangles", surface.triangle_count()}};
      }
    }
    read_stage["seconds"] = read_time.seconds();
    report["stages"].push_back(read_stage);
    logger.info(result.name + ": input read");

    // ----- stages ---------------------------------------------------------------------------
    std::vector<std::string> stages = config.get_string_list("stages");
    if (have_surface && !config.is_set("stages")) std::erase(stages, "surface");
    TetMesh volume;
    bool have_volume = false;
    std::optional<VertexSolution> metric_solution;  // the same field as a .sol, for the volume stage
    std::optional<MetricStageResult> metric;  // the metric stage's field and the surface it belongs to
    std::optional<MetricField> computational;  // the remesh stage's metric at the computational mesh's vertices
    std::optional<SurfaceMesh> computational_surface;  // and that mesh (the volume stage may cap it)
    std::string metric_sizes_from = "metric stage";
    bool surface_capped = false;  // volume.cap_open_ends already applied (before the remesh stage)
    // What counts as inside, decided once: without labels or threshold it scans every voxel.
    const ExtractionOptions inside =
        slice_inside ? *slice_inside : (have_image ? extraction_options(config, image, logger) : ExtractionOptions{});
    // A stage that broke a promise leaves its measurements in the report before the case fails.
    const auto keeping_failure_report = [&report](nlohmann::json& stage_json, const auto& run) {
      try {
        run();
      } catch (const StageFailure& failure) {
        stage_json.update(failure.report);
        report["stages"].push_back(stage_json);
        throw;
      }
    };
    for (const std::string& stage : stages) {
      current_stage = stage;
      const Stopwatch stage_time;
      nlohmann::json stage_json{{"stage", stage}};
      if (stage == "surface" && have_points) {
        // A point cloud's surface comes from the reconstruction (the reconstruct section).
        stage_json.update(run_reconstruct_stage(surface, std::move(points), config, logger));
        have_points = false;
        have_surface = true;
      } else if (stage == "surface") {
        if (!have_image) throw Error("stage 'surface' needs an image input, but " + config.get_string("input") + " is a surface mesh");
        ExtractionReport extraction;
        surface = extract_case_surface(image, inside, config, &extraction, logger);
        have_surface = true;
        stage_json["extraction"] = to_json(extraction);
        stage_json["checks"] = surface_checks_json(surface);
        const LabelBoundaryDistance distance = measure_label_boundary_distance(surface, image, inside);
        stage_json["label_boundary_distance"] = {{"max_mm", distance.max_distance_mm},
                                                 {"mean_mm", distance.mean_distance_mm},
                                                 {"bound_mm", 0.5 * image.voxel_diagonal()},
                                                 {"vertices_over_bound", distance.vertices_over_bound}};
        require_closed_outward(stage_json["checks"], "surface");
        if (distance.vertices_over_bound > 0) {
          throw Error("surface: " + std::to_string(distance.vertices_over_bound) +
                      " vertices lie farther than half a voxel diagonal from the label boundary (max " +
                      std::to_string(distance.max_distance_mm) + " mm)");
        }
      } else if (stage == "smooth") {
        if (!have_surface) throw Error("stage 'smooth' needs a surface");
        keeping_failure_report(stage_json, [&] { stage_json.update(run_smooth_stage(surface, config, logger)); });
        if (have_image) {
          const LabelBoundaryDistance distance = measure_label_boundary_distance(surface, image, inside);
          stage_json["label_boundary_distance"] = {{"max_mm", distance.max_distance_mm}, {"mean_mm", distance.mean_distance_mm}};
        }
      } else if (stage == "simplify") {
        if (!have_surface) throw Error("stage 'simplify' needs a surface");
        keeping_failure_report(stage_json, [&] { stage_json.update(run_simplify_stage(surface, simplify_options(config), logger)); });
      } else if (stage == "metric") {
        if (!have_surface) throw Error("stage 'metric' needs a surface");
        metric = run_metric_stage(surface, config, stage_json, logger);
        // The field belongs to the compacted copy (same geometry); the volume stage takes its
        // sizes vertex by vertex, so it meshes that copy.
        surface = metric->surface;
        metric_solution = to_solution(metric->field);
      } else if (stage == "remesh") {
        if (!have_surface) throw Error("stage 'remesh' needs a surface");
        // Caps for the volume are made before the remesh, so that they are remeshed with the wall
        // (their rims are feature lines) instead of entering TetGen as long thin fans.
        if (config.get_bool("volume.cap_open_ends") && std::find(stages.begin(), stages.end(), "volume") != stages.end()) {
          stage_json["caps"] = cap_surface_open_ends(surface, logger);
          surface_capped = true;
        }
        keeping_failure_report(stage_json, [&] {
          computational = run_remesh_stage(surface, config, stage_json, logger);
          computational_surface = surface;
        });
        // The volume stage takes its sizes from the computational mesh's metric.
        metric_solution = to_solution(*computational);
        metric_sizes_from = "remesh stage";
      } else if (stage == "volume") {
        if (!have_surface) throw Error("stage 'volume' needs a surface");
        try {
          volume = run_volume_stage(surface, config, stage_json, logger, metric_solution ? &*metric_solution : nullptr, surface_capped);
          if (metric_solution && stage_json.value("size_source", "") == "metric stage") stage_json["size_source"] = metric_sizes_from;
          // Labels of a label map that touch inside the object share one subdomain, which takes the
          // largest of them by area: the surface is their union's boundary, with no interface
          // between them. A user meshing organs asked for a region each, and hears of it.
          if (inside.labels.size() > 1 && !inside.threshold) {
            const std::set<std::int32_t> regions(volume.region_labels.begin(), volume.region_labels.end());
            std::set<std::int32_t> without_region;
            for (const std::int32_t label : labels_on(surface)) {
              if (std::find(inside.labels.begin(), inside.labels.end(), label) != inside.labels.end() && !regions.count(label)) {
                without_region.insert(label);
              }
            }
            if (!without_region.empty()) {
              stage_json["labels_without_region"] = without_region;
              logger.warning(result.name + ": label(s) " + id_list(without_region) +
                             " have no region of their own in the volume: labels that touch inside the object share the subdomain "
                             "they bound, which takes the largest of them by area (the surface is the boundary of their union); "
                             "their triangles keep their face ids");
            }
          }
        } catch (const SurfaceRejectedError& rejected) {
          // The one file a failed case leaves besides report.json: what the user must repair.
          const std::filesystem::path findings = result.output_directory / "volume.preflight.vtp";
          std::filesystem::create_directories(result.output_directory);
          write_preflight_findings(surface, rejected, findings);
          throw Error(std::string(rejected.what()) + " (the offending triangles are in " + findings.string() + ")");
        }
        have_volume = true;
      }
      stage_json["seconds"] = stage_time.seconds();
      report["stages"].push_back(stage_json);
      logger.info(result.name + ": " + stage + " done in " + std::to_string(stage_time.seconds()) + " s");
    }

    // ----- write: only when every stage succeeded, each file atomically --------------------
    current_stage = "write";
    std::filesystem::create_directories(result.output_directory);
    // The earlier run's report and outputs go first. A write stopped half-way (Ctrl-C, a full
    // disk) then leaves this run's files without a report, never beside an earlier report that
    // says success for files that are no longer the ones it describes.
    earlier_outputs = remove_earlier_outputs(config, result.output_directory);
    if (have_surface) {
      for (const std::string& file : config.get_string_list("output.surface_files")) {
        write_surface_warning_of_lost_labels(surface, result.output_directory / file, logger);
        result.outputs.push_back(result.output_directory / file);
      }
    }
    if (metric) {
      write_surface(metric->surface, result.output_directory / kMetricMesh);
      result.outputs.push_back(result.output_directory / kMetricMesh);
      write_medit_solution(to_solution(metric->field), result.output_directory / kMetricSolution);
      result.outputs.push_back(result.output_directory / kMetricSolution);
    }
    if (computational) {
      write_surface(*computational_surface, result.output_directory / kComputationalMesh);
      result.outputs.push_back(result.output_directory / kComputationalMesh);
      write_medit_solution(to_solution(*computational), result.output_directory / kComputationalSolution);
      result.outputs.push_back(result.output_directory / kComputationalSolution);
    }
    if (have_volume) {
      const VolumeWriteOptions names = volume_write_options(config);
      warn_of_unused_names(volume, names, logger);
      for (const std::string& file : config.get_string_list("output.volume_files")) {
        write_volume(volume, result.output_directory / file, names);
        result.outputs.push_back(result.output_directory / file);
      }
      if (config.has_value("output.openfoam_directory")) {
        const std::filesystem::path folder = result.output_directory / config.get_string("output.openfoam_directory");
        const bool existed = std::filesystem::exists(folder);
        const OpenFoamReport foam = write_openfoam(volume, folder, names);
        if (!existed) result.outputs.push_back(folder);
        report["openfoam"] = to_json(foam);
      }
    }
    result.success = true;
  } catch (const std::exception& error) {
    result.success = false;
    result.error = error.what();
    for (const auto& written : result.outputs) {
      std::error_code ignored;
      std::filesystem::remove_all(written, ignored);  // no half set of outputs from a failed case
    }
    result.outputs.clear();
    // Nor a previous run's meshes beside this run's failed report: they would pass for its
    // results (a re-run that failed left volume.vtu of the run before, with a report saying
    // there are no outputs).
    for (const auto& removed : remove_earlier_outputs(config, result.output_directory)) earlier_outputs.push_back(removed);
  }
  // What an earlier run left that this one did not write again, the earlier report aside (a
  // run that wrote no metric leaves no metric.sol of the run before beside its report).
  nlohmann::json stale = nlohmann::json::array();
  for (const auto& removed : earlier_outputs) {
    if (removed.filename() == "report.json" || std::find(result.outputs.begin(), result.outputs.end(), removed) != result.outputs.end()) continue;
    // The OpenFOAM folder's polyMesh is rewritten whenever the folder is an output.
    const bool foam_rewritten = removed.filename() == "polyMesh" && result.success && config.has_value("output.openfoam_directory");
    if (!foam_rewritten) stale.push_back(removed.string());
  }
  if (!stale.empty()) {
    report["stale_outputs_removed"] = stale;
    logger.warning(result.name + ": removed " + std::to_string(stale.size()) + " output(s) of an earlier run, which this run did not replace");
  }
  report["success"] = result.success;
  if (!result.success) {
    report["error"] = result.error;
    report["failed_stage"] = current_stage;
  }
  nlohmann::json outputs = nlohmann::json::array();
  for (const auto& path : result.outputs) outputs.push_back(path.string());
  report["outputs"] = outputs;
  report["total_seconds"] = total.seconds();
  try {
    std::filesystem::create_directories(result.output_directory);
    write_json_atomically(report, result.output_directory / "report.json");
  } catch (const std::exception& error) {
    if (result.success) {
      result.success = false;
      result.error = std::string("could not write report.json: ") + error.what();
    }
  }
  return result;
}

BatchResult run_batch(const Config& config, const Logger& logger) {
  BatchResult batch;
  for (const CaseConfig& one : config.cases) {
    batch.cases.push_back(run_case(one, logger));
    if (!batch.cases.back().success) logger.warning(one.get_string("name") + " failed: " + batch.cases.back().error);
  }
  return batch;
}

}  // namespace anatomesh::pipeline
