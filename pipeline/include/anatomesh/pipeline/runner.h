// The pipeline runner: a readable sequence of stage calls per case, a report per case, and a
// batch that goes on past failing cases.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "anatomesh/core/error.h"
#include "anatomesh/core/image.h"
#include "anatomesh/core/logger.h"
#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/extraction/extract_surface.h"
#include "anatomesh/mesh_io/solution_io.h"
#include "anatomesh/mesh_io/volume_io.h"
#include "anatomesh/metric/geometric_metric.h"
#include "anatomesh/phantoms/phantoms.h"
#include "anatomesh/pipeline/config.h"
#include "anatomesh/reconstruction/reconstruct.h"
#include "anatomesh/remeshing/remesh.h"
#include "anatomesh/simplification/simplify.h"
#include "anatomesh/smoothing/taubin_smoothing.h"
#include "anatomesh/volume/tetrahedralize.h"

namespace anatomesh::pipeline {

struct CaseResult {
  std::string name;
  bool success = false;
  std::string error;                       // the failure, when !success
  std::filesystem::path output_directory;  // <output_directory>/<name>
  std::vector<std::filesystem::path> outputs;
  nlohmann::json report;                   // what report.json holds
};

struct BatchResult {
  std::vector<CaseResult> cases;
  std::size_t failure_count() const;
};

// Runs one case end to end and writes <output_directory>/<name>/report.json, also on failure.
// Outputs are written only when every stage succeeded, each atomically.
CaseResult run_case(const CaseConfig& config, const Logger& logger);
BatchResult run_batch(const Config& config, const Logger& logger);

// The image a case starts from: its input file or its phantom.
Image load_case_image(const CaseConfig& config);
// Resolves a path of the config against the config's folder.
std::filesystem::path resolve_path(const CaseConfig& config, const std::string& path);

// Each stage's options from the case's keys (the one place that maps keys to option fields).
PhantomOptions phantom_options(const CaseConfig& config);
// With neither surface.labels nor surface.threshold: every positive label present in `image`
// (integer values only; voxels of other values are warned of, and an image of no label but such
// values is refused as a grey image).
ExtractionOptions extraction_options(const CaseConfig& config, const Image& image, const Logger& logger);
// What a case's image is called in messages: its input file, or "the sphere phantom".
std::string image_source(const CaseConfig& config);
// The image's geometry for a report (size, spacing, origin, direction) and its count of voxels
// that are not numbers (NaN, ±inf), which the extraction counts as outside: a count above zero
// is also logged as a warning naming `source`.
nlohmann::json image_json(const Image& image, const std::string& source, const Logger& logger);
// write_surface, with a warning when the surface has labels other than 0 and the format keeps
// none (STL, OFF): a label map's organs would come back as one surface of label 0.
void write_surface_warning_of_lost_labels(const SurfaceMesh& surface, const std::filesystem::path& path, const Logger& logger);
// Warns of each named face id or region that the volume mesh does not have (a typo in
// volume.face_names would otherwise leave the patch unnamed without a word).
void warn_of_unused_names(const TetMesh& volume, const VolumeWriteOptions& names, const Logger& logger);
// extract_surface, its errors prefixed with image_source(config).
SurfaceMesh extract_case_surface(const Image& image, const ExtractionOptions& options, const CaseConfig& config,
                                 ExtractionReport* report, const Logger& logger);
SmoothingOptions smoothing_options(const CaseConfig& config);
SimplifyOptions simplify_options(const CaseConfig& config);
VolumeOptions volume_options(const CaseConfig& config);
// Names of face ids and regions (volume.face_names, volume.region_names: "ID=NAME" entries).
VolumeWriteOptions volume_write_options(const CaseConfig& config);
ReconstructionOptions reconstruction_options(const CaseConfig& config);
// The metric section's options, without metric.size_file (run_metric_stage reads that file).
MetricOptions metric_options(const CaseConfig& config);

// A stage that broke its promise: the message, plus the measurements that show it.
struct StageFailure : Error {
  StageFailure(const std::string& message, nlohmann::json measured) : Error(message), report(std::move(measured)) {}
  nlohmann::json report;
};

// Extraction promises a closed, manifold, outward surface without self-intersections: throws
// Error naming what `checks` (surface_checks_json) shows broken.
void require_closed_outward(const nlohmann::json& checks, const std::string& stage);

// The smooth and simplify stages with their independent checks, as the runner and the one-shot
// subcommands both run them. Both throw StageFailure when a promise is broken (the smoothing's:
// no vertex of a thin part moved inward past the thickness bound, measured by
// measure_thickness_kept).
nlohmann::json run_smooth_stage(SurfaceMesh& surface, const CaseConfig& config, const Logger& logger);
nlohmann::json run_simplify_stage(SurfaceMesh& surface, const SimplifyOptions& options, const Logger& logger);
// The volume stage, as the runner and the `volume` subcommand both run it: caps the open ends
// (volume.cap_open_ends; `surface` becomes the capped surface), takes the surface sizes from
// volume.surface_metric, else from `computed_metric` (the metric stage's field, one value per
// vertex of `surface`), else from the edge lengths, tetrahedralizes, and checks the boundary and
// validity; the report goes to stage_json.  A surface the pre-flight check refuses throws
// SurfaceRejectedError.
TetMesh run_volume_stage(SurfaceMesh& surface, const CaseConfig& config, nlohmann::json& stage_json, const Logger& logger,
                         const VertexSolution* computed_metric = nullptr, bool already_capped = false);
// volume.cap_open_ends: a flat cap on every open boundary loop, each with its own face id (after the
// largest label, by decreasing perimeter); returns the caps for the report.
nlohmann::json cap_surface_open_ends(SurfaceMesh& surface, const Logger& logger);
// The metric stage, as the runner and the `metric` subcommand both run it: the geometric metric
// of a compact copy of `surface` (the .sol's vertex i is that copy's vertex i, so it is returned
// with the field), with metric.size_file intersected; sizes, anisotropy and times go to stage_json.
struct MetricStageResult {
  SurfaceMesh surface;
  MetricField field;
};
MetricStageResult run_metric_stage(const SurfaceMesh& surface, const CaseConfig& config, nlohmann::json& stage_json,
                                   const Logger& logger);
// The remesh stage, as the runner and the `remesh` subcommand both run it: the geometric metric of
// the (compacted) surface for the remesh keys, sized for ε/2, intersected with remesh.metric_file
// when given, then the unit-mesh remesher; `surface` becomes the computational mesh and the field
// returned is its metric, vertex by vertex. Its promises are measured apart from the remesher (two-
// sided Hausdorff, topology, self-intersections, per-label area within 1%, or ε² for labels under 100 ε²), reported in stage_json,
// and a broken one throws StageFailure.
MetricField run_remesh_stage(SurfaceMesh& surface, const CaseConfig& config, nlohmann::json& stage_json, const Logger& logger);
// The triangles `error` names, written to `path` (.vtp) for the user to inspect.
void write_preflight_findings(const SurfaceMesh& surface, const SurfaceRejectedError& error, const std::filesystem::path& path);
// The surface stage of a point-cloud input (the reconstruct section), as the runner and the
// `reconstruct` subcommand both run it: the reconstruction report and the surface checks.
nlohmann::json run_reconstruct_stage(SurfaceMesh& surface, PointCloud cloud, const CaseConfig& config, const Logger& logger);

// SHA-256 of a file (or of every file of a folder, in name order), lowercase hex.
std::string sha256_file(const std::filesystem::path& path);
std::string sha256_bytes(std::string_view bytes);

}  // namespace anatomesh::pipeline
