// The anatomesh command line: `run` for configs and batches, one-shot subcommands per stage whose
// flags are generated from the configuration table, `info`, and `config-docs`.
#include <CLI/CLI.hpp>
#include <spdlog/fmt/fmt.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include <unistd.h>

#include "anatomesh/core/error.h"
#include "anatomesh/core/timer.h"
#include "anatomesh/mesh_io/solution_io.h"
#include "anatomesh/metric/metric_operations.h"
#include "anatomesh/image_io/image_io.h"
#include "anatomesh/mesh_io/atomic_file.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/mesh_io/volume_io.h"
#include "anatomesh/pipeline/config.h"
#include "anatomesh/pipeline/label_boundary_distance.h"
#include "anatomesh/pipeline/report.h"
#include "anatomesh/pipeline/runner.h"
#include "anatomesh/pipeline/slice_input.h"
#include "anatomesh/reconstruction/point_cloud.h"

namespace {

using namespace anatomesh;
using namespace anatomesh::pipeline;

class ConsoleLogger final : public Logger {
 public:
  explicit ConsoleLogger(spdlog::level::level_enum level) : sink_(spdlog::stderr_color_mt("anatomesh")) {
    sink_->set_level(level);
    sink_->set_pattern("%^[%l]%$ %v");
  }
  void log(LogLevel level, std::string_view message) const override {
    switch (level) {
      case LogLevel::kDebug: sink_->debug(message); break;
      case LogLevel::kInfo: sink_->info(message); break;
      case LogLevel::kWarning: sink_->warn(message); break;
    }
  }

 private:
  std::shared_ptr<spdlog::logger> sink_;
};

// Flags of one config section, added to a subcommand from the table; values are parsed by the
// same code as YAML so the command line and configs accept exactly the same things.
class SectionFlags {
 public:
  SectionFlags(CLI::App& command, std::string_view section, const std::vector<std::string_view>& skip = {}) {
    for (const KeyDescriptor* key : section_keys(section)) {
      if (std::find(skip.begin(), skip.end(), key->name) != skip.end()) continue;
      std::string help(key->help);
      if (!key->unit.empty()) help += " [" + std::string(key->unit) + "]";
      if (!std::holds_alternative<std::monostate>(key->default_value)) help += " (default " + format_value(key->default_value) + ")";
      if (key->type == ValueType::kBool) {
        const std::string flag = key->cli_flag();
        command.add_flag(flag + ",!--no-" + flag.substr(2), booleans_[key], help);
      } else {
        auto* option = command.add_option(key->cli_flag(), values_[key], help);
        if (key->type == ValueType::kIntegerList || key->type == ValueType::kRealList || key->type == ValueType::kStringList) {
          option->allow_extra_args(true);
        } else {
          option->expected(1);
        }
        if (!key->choices.empty()) {
          std::string choices;
          for (auto choice : key->choices) choices += (choices.empty() ? "" : "|") + std::string(choice);
          option->type_name(choices);
        } else {
          std::string name(type_name(key->type));
          std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
          option->type_name(name);
        }
        options_[key] = option;
      }
      if (key->type == ValueType::kBool) {
        bool_keys_.push_back(key);
      }
    }
    command_ = &command;
  }

  void apply(CaseConfig& config) const {
    for (const auto& [key, option] : options_) {
      if (option->count() == 0) continue;
      config.set(*key, parse_scalar_text(*key, values_.at(key), "command line"), true);
    }
    for (const KeyDescriptor* key : bool_keys_) {
      const std::string flag = key->cli_flag();
      if (command_->count(flag) + command_->count("--no-" + flag.substr(2)) == 0) continue;
      config.set(*key, booleans_.at(key), true);
    }
  }

 private:
  CLI::App* command_ = nullptr;
  std::map<const KeyDescriptor*, std::vector<std::string>> values_;
  std::map<const KeyDescriptor*, CLI::Option*> options_;
  std::map<const KeyDescriptor*, bool> booleans_;
  std::vector<const KeyDescriptor*> bool_keys_;
};

void write_report_file(const std::optional<std::string>& path, const nlohmann::json& report) {
  if (!path) return;
  write_file_atomically(*path, [&](const std::filesystem::path& temporary) {
    std::ofstream stream(temporary, std::ios::binary);
    stream << report.dump(2) << "\n";
    if (!stream) throw Error(*path + ": could not write the report");
  });
}

// Runs a stage of a one-shot command; when it breaks a promise, the report it asked for is
// written with the measurements before the error goes on.
template <class Run>
auto writing_failure_report(const std::optional<std::string>& report_path, Run&& run) -> decltype(run()) {
  try {
    return run();
  } catch (const StageFailure& failure) {
    write_report_file(report_path, failure.report);
    throw;
  }
}

// A stage's error that names no file gets the input's name in front: "surface cannot be
// tetrahedralized: ..." left the user to guess which of a script's files it meant.
std::string naming_input_in(const std::string& input, const std::string& message) {
  return message.find(input) != std::string::npos ? message : input + ": " + message;
}
template <class Run>
auto naming_input(const std::string& input, Run&& run) -> decltype(run()) {
  try {
    return run();
  } catch (const Error& error) {
    throw Error(naming_input_in(input, error.what()));
  }
}

void print_surface_summary(const std::string& what, const nlohmann::json& checks) {
  std::cout << what << ": " << checks["vertices"] << " vertices, " << checks["triangles"] << " triangles, "
            << (checks["closed"].get<bool>() ? "closed" : "open") << ", "
            << (checks["manifold"].get<bool>() ? "manifold" : "NON-MANIFOLD") << ", "
            // Outward is defined for a closed surface (the sign of its enclosed volume) only.
            << (checks["closed"].get<bool>() ? (checks["outward"].get<bool>() ? "outward" : "not outward") : "orientation not defined")
            << ", Euler " << checks["euler_characteristic"]
            << ", " << checks["components"] << " component(s), min quality " << checks["quality"]["min_quality"] << "\n";
}

int run_command(const std::optional<std::string>& config_path, const std::optional<std::string>& output_directory,
                const Logger& logger) {
  Config config = config_path ? load_config(*config_path) : demo_config(output_directory.value_or("anatomesh_output"));
  if (config_path && output_directory) {
    for (CaseConfig& one : config.cases) one.set(*find_key("", "output_directory"), *output_directory, true);
  }
  const BatchResult batch = run_batch(config, logger);
  for (const CaseResult& result : batch.cases) {
    if (result.success) {
      std::cout << "ok      " << result.name << " -> " << result.output_directory.string() << "\n";
      for (const auto& stage : result.report["stages"]) {
        if (stage.contains("checks")) print_surface_summary("  " + stage["stage"].get<std::string>(), stage["checks"]);
        if (stage["stage"] == "metric" && stage.contains("metric")) {
          const auto& metric = stage["metric"];
          std::cout << "  metric: " << metric["vertices"] << " vertices, " << (metric["anisotropic"].get<bool>() ? "tensors" : "sizes")
                    << " " << fmt::format("{:.4g}-{:.4g}", metric["size_min_mm"].get<double>(), metric["size_max_mm"].get<double>())
                    << " mm (h_min " << fmt::format("{:.4g}", metric["h_min_mm"].get<double>()) << ", h_max "
                    << fmt::format("{:.4g}", metric["h_max_mm"].get<double>()) << ")\n";
        }
        if (stage.contains("volume")) {
          const auto& quality = stage["volume"]["quality"];
          std::cout << "  volume: " << quality["tetrahedra"] << " tetrahedra, " << quality["points"] << " points, dihedral "
                    << quality["min_dihedral_deg"] << "-" << quality["max_dihedral_deg"] << " deg, max radius-edge "
                    << quality["max_radius_edge_ratio"] << "\n";
        }
      }
    } else {
      std::cout << "FAILED  " << result.name << ": " << result.error << "\n";
    }
  }
  std::cout << batch.cases.size() - batch.failure_count() << " of " << batch.cases.size() << " case(s) succeeded\n";
  return batch.failure_count() == 0 ? 0 : 1;
}

// Each output of the chosen command is checked before its work: its folder exists and may be
// written, and a surface output's extension is one we write. Checked only at the end, a failure
// came after minutes of meshing and left the outputs written before it (the surface, when the
// report's folder was not writable).
void require_output(const std::string& path) { require_writable_folder(path); }
void require_output(const std::optional<std::string>& path) {
  if (path) require_writable_folder(*path);
}
std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

bool contains(const std::vector<std::string>& list, const std::string& item) { return std::find(list.begin(), list.end(), item) != list.end(); }

// The folder as above, and an extension among `supported` (`kind` names the format family).
void require_output_format(const std::string& path, const std::vector<std::string>& supported, const char* kind) {
  require_writable_folder(path);
  const std::string extension = lowercase(std::filesystem::path(path).extension().string());
  if (!contains(supported, extension)) {
    std::string list;
    for (const std::string& name : supported) list += (list.empty() ? "" : ", ") + name;
    throw Error(path + ": unknown " + kind + " file extension '" + extension + "'; supported: " + list);
  }
}
// An OpenFOAM case folder: an existing folder (its polyMesh is replaced), or a new one in a folder
// that exists and may be written.
void require_openfoam_output(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    if (::access(path.c_str(), W_OK) != 0) throw Error(path + ": cannot write in the OpenFOAM case folder");
    return;
  }
  if (std::filesystem::exists(path, error)) throw Error(path + ": is a file, not an OpenFOAM case folder");
  require_writable_folder(path);
}
void require_surface_output(const std::string& path) { require_output_format(path, supported_surface_extensions(), "surface"); }
void require_volume_output(const std::string& path) { require_output_format(path, supported_volume_extensions(), "volume"); }

// What a file's extension may hold, for `info`: the readers whose extension lists name it (.vtk
// is a surface or an image, .mesh a surface or a volume), whose errors are the ones reported; an
// extension none names tries all three.
struct InfoKinds {
  bool surface = false, volume = false, image = false;
  bool volume_first = false;  // Medit: the volume reader first (a surface is a volume without tetrahedra)
};

InfoKinds info_kinds(const std::filesystem::path& file) {
  if (std::filesystem::is_directory(file)) return {.image = true};  // a DICOM series
  const std::string name = lowercase(file.filename().string());
  const std::string extension = name.ends_with(".nii.gz") ? ".nii.gz" : lowercase(file.extension().string());
  // The Medit readers also take .meshb, to refuse binary Medit by name.
  const bool binary_medit = extension == ".meshb";
  const InfoKinds kinds{.surface = binary_medit || contains(supported_surface_extensions(), extension),
                        .volume = binary_medit || contains(supported_volume_extensions(), extension),
                        .image = contains({".nii", ".nii.gz", ".mha", ".mhd", ".nrrd", ".nhdr", ".vtk"}, extension),
                        .volume_first = binary_medit || extension == ".mesh"};
  if (!kinds.surface && !kinds.volume && !kinds.image) return {.surface = true, .volume = true, .image = true};
  return kinds;
}

int info_command(const std::string& path) {
  const std::filesystem::path file(path);
  if (!std::filesystem::exists(file)) throw Error(path + ": not found");
  if (lowercase(file.extension().string()) == ".sol") {
    // A metric or size file (what metric and remesh write, and what --metric reads): its values
    // and the range of sizes they give, in mm.
    const VertexSolution solution = read_medit_solution(file);
    double smallest = std::numeric_limits<double>::infinity(), largest = 0.0;
    std::size_t not_sizes = 0;
    for (std::size_t v = 0; v < solution.size(); ++v) {
      // A tensor that is not positive definite gives a size that is not a positive number.
      const std::array<double, 2> range = solution.kind == VertexSolution::Kind::kScalar
                                              ? std::array<double, 2>{solution.scalars[v], solution.scalars[v]}
                                              : size_range(solution.tensors[v]);
      if (!(range[0] > 0.0) || !std::isfinite(range[1])) {
        ++not_sizes;
        continue;
      }
      smallest = std::min(smallest, range[0]);
      largest = std::max(largest, range[1]);
    }
    nlohmann::json sol = {{"file", path}, {"kind", "solution"}, {"values", solution.size()},
                          {"type", solution.kind == VertexSolution::Kind::kScalar ? "sizes" : "metric tensors"},
                          {"values_that_are_no_size", not_sizes}};
    if (largest > 0.0) sol["size_range_mm"] = {smallest, largest};
    std::cout << sol.dump(2) << "\n";
    return 0;
  }
  const InfoKinds kinds = info_kinds(file);
  nlohmann::json info;
  std::vector<std::string> errors;
  const auto try_surface = [&] {
    try {
      const SurfaceMesh mesh = read_surface(file);
      const auto box = mesh.bounding_box();
      info = {{"file", path}, {"kind", "surface"}, {"checks", surface_checks_json(mesh)},
              {"bounding_box_mm", {{box[0].x, box[0].y, box[0].z}, {box[1].x, box[1].y, box[1].z}}},
              {"unreferenced_vertices_dropped", mesh.dropped_vertex_count()}};
    } catch (const Error& error) {
      // A file that reads but whose topology no SurfaceMesh holds (an edge of three triangles,
      // two triangles crossing an edge the same way): its checks from the triangle list, which
      // is what `info` is for, instead of the first fault alone.
      try {
        const SurfaceTriangles soup = read_surface_triangles(file);
        const SurfaceCheckReport checks = check_surface(soup.positions, soup.triangles);
        Vector3 low = soup.positions.front(), high = low;
        for (const Vector3& p : soup.positions) {
          low = component_min(low, p);
          high = component_max(high, p);
        }
        info = {{"file", path}, {"kind", "surface"}, {"checks", to_json(checks)},
                {"bounding_box_mm", {{low.x, low.y, low.z}, {high.x, high.y, high.z}}},
                {"topology_error", error.what()}};
      } catch (const Error&) {
        errors.push_back(error.what());
      }
    }
  };
  const auto try_volume = [&] {
    try {
      const TetMesh volume = read_volume(file);
      info = {{"file", path}, {"kind", "volume"}, {"quality", to_json(measure_tet_quality(volume))}, {"valid", volume.validate().empty()}};
    } catch (const Error& error) {
      errors.push_back(error.what());
    }
  };
  // A Medit file with tetrahedra is a volume: the surface reader takes its triangles alone and
  // would report the volume's boundary as a surface. Without tetrahedra the volume reader
  // refuses it and the surface reader follows.
  if (kinds.volume_first) {
    if (kinds.volume) try_volume();
    if (info.is_null() && kinds.surface) try_surface();
  } else {
    if (kinds.surface) try_surface();
    if (info.is_null() && kinds.volume) try_volume();
  }
  if (info.is_null() && kinds.image) {
    try {
      const Image image = read_image(file);
      // The range of the voxels that are numbers; the others are counted apart (a NaN would
      // otherwise stick to the range's first end).
      float low = std::numeric_limits<float>::infinity(), high = -low;
      std::size_t non_finite = 0;
      for (float value : image.values) {
        if (!std::isfinite(value)) {
          ++non_finite;
          continue;
        }
        low = std::min(low, value);
        high = std::max(high, value);
      }
      if (low > high) low = high = 0.0f;
      const Vector3 far = image.index_to_physical({double(image.size[0] - 1), double(image.size[1] - 1), double(image.size[2] - 1)});
      info = {{"file", path}, {"kind", "image"}, {"size", image.size},
              {"spacing_mm", {image.spacing.x, image.spacing.y, image.spacing.z}},
              {"origin_mm", {image.origin.x, image.origin.y, image.origin.z}}, {"direction", image.direction},
              {"far_corner_mm", {far.x, far.y, far.z}}, {"value_range", {low, high}},
              {"non_finite_voxels", non_finite}};
    } catch (const Error& error) {
      errors.push_back(error.what());
    }
  }
  if (info.is_null()) {
    // Both Medit readers parse the same way: one message, not the same twice.
    errors.erase(std::unique(errors.begin(), errors.end()), errors.end());
    if (errors.size() == 1) throw Error(errors.front());
    std::string joined;
    for (const std::string& error : errors) joined += (joined.empty() ? "" : "; ") + error;
    throw Error(path + ": not a readable surface, volume mesh or image (" + joined + ")");
  }
  std::cout << info.dump(2) << "\n";
  return 0;
}

}  // namespace

// Stopped while writing (Ctrl-C, a scheduler's SIGTERM), a run leaves no temporary beside its
// outputs: the handler removes them, then lets the signal end the process as it would have.
extern "C" void remove_temporaries_and_stop(int signal_number) {
  anatomesh::remove_unfinished_temporaries();
  // write(2), not a stream: the one way to print that is safe in a signal handler.
  static constexpr char kMessage[] =
      "anatomesh: stopped by a signal before the run finished; a case stopped while writing its outputs has no report.json\n";
  [[maybe_unused]] const auto written = ::write(STDERR_FILENO, kMessage, sizeof(kMessage) - 1);
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

int main(int argc, char** argv) {
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
    // A signal the caller ignores (SIGINT in a script's background job, SIGHUP under nohup) stays ignored.
    if (std::signal(signal_number, remove_temporaries_and_stop) == SIG_IGN) std::signal(signal_number, SIG_IGN);
  }
  CLI::App app{"anatomesh: medical scan data to simulation-ready surface and volume meshes (Frey 2004)", "anatomesh"};
  app.require_subcommand(1);
  app.fallthrough();  // -v and -q also work after the subcommand
  bool verbose = false;
  bool quiet = false;
  app.add_flag("-v,--verbose", verbose, "Log every step");
  app.add_flag("-q,--quiet", quiet, "Log warnings only");

  // run
  auto* run = app.add_subcommand("run", "Run a YAML config (one case or a batch); with no CONFIG, the built-in phantom demo end to end");
  std::optional<std::string> run_config;
  std::optional<std::string> run_output;
  run->add_option("CONFIG", run_config, "YAML config file");  // a missing file is bad input (exit 1), not a command-line error
  run->add_option("--output-directory", run_output, "Overrides output_directory for every case (a relative path is taken from the config file's folder, as in the config; with no CONFIG, from the current folder)");

  // validate
  auto* validate = app.add_subcommand("validate", "Check a config and print the effective configuration of each case");
  std::string validate_config;
  validate->add_option("CONFIG", validate_config, "YAML config file")->required();

  // phantom
  auto* phantom = app.add_subcommand("phantom", "Write a synthetic label map of known analytic geometry");
  std::string phantom_name;
  std::string phantom_output;
  phantom->add_option("NAME", phantom_name, "sphere | torus | bifurcation_aneurysm | nested_spheres")->required();
  phantom->add_option("-o,--output", phantom_output, "Output image (.nii.gz, .nii, .mha, .mhd, .nrrd, .vtk)")->required();
  SectionFlags phantom_flags(*phantom, "phantom", {"shape"});

  // surface
  auto* surface = app.add_subcommand("surface", "Extract a closed, outward surface from a label map, grey image, slice stack or slice contours");
  std::string surface_input;
  std::string surface_output;
  std::optional<std::string> surface_report;
  surface->add_option("IMAGE", surface_input,
                      "Input image, DICOM folder, slice stack (folder, pattern such as ct%03d.png, NRRD header) or "
                      "contour file (.contours, or .vtp with --input-kind contours)")->required();
  std::optional<std::string> surface_input_kind;
  surface->add_option("--input-kind", surface_input_kind, "How to read IMAGE (default auto)")
      ->type_name("auto|image|slices|contours")
      ->check(CLI::IsMember({"auto", "image", "slices", "contours"}));
  surface->add_option("-o,--output", surface_output, "Output surface (.vtp, .stl, .obj, .ply, .off, .vtk, .mesh)")->required();
  surface->add_option("--report", surface_report, "Also write the stage report as JSON");
  SectionFlags surface_flags(*surface, "surface");
  SectionFlags surface_slice_flags(*surface, "slices");
  SectionFlags surface_contour_flags(*surface, "contours");

  // reconstruct
  auto* reconstruct = app.add_subcommand("reconstruct", "Reconstruct a surface from a point cloud (.ply without faces, .xyz, .pts, .off)");
  std::string reconstruct_input;
  std::string reconstruct_output;
  std::optional<std::string> reconstruct_report;
  reconstruct->add_option("POINTS", reconstruct_input, "Input point cloud")->required();
  reconstruct->add_option("-o,--output", reconstruct_output, "Output surface (.vtp, .stl, .obj, .ply, .off, .vtk, .mesh)")->required();
  reconstruct->add_option("--report", reconstruct_report, "Also write the stage report as JSON");
  SectionFlags reconstruct_flags(*reconstruct, "reconstruct");

  // smooth
  auto* smooth = app.add_subcommand("smooth", "Taubin lambda|mu smoothing of a surface (non-shrinking)");
  std::string smooth_input;
  std::string smooth_output;
  std::optional<std::string> smooth_report;
  smooth->add_option("IN", smooth_input, "Input surface")->required();
  smooth->add_option("-o,--output", smooth_output, "Output surface")->required();
  smooth->add_option("--report", smooth_report, "Also write the stage report as JSON");
  SectionFlags smooth_flags(*smooth, "smooth");

  // simplify
  auto* simplify_command = app.add_subcommand("simplify", "Geometric mesh: fewest triangles within a two-sided Hausdorff distance");
  std::string simplify_input;
  std::string simplify_output;
  std::optional<std::string> simplify_report;
  simplify_command->add_option("IN", simplify_input, "Input surface")->required();
  simplify_command->add_option("-o,--output", simplify_output, "Output surface")->required();
  simplify_command->add_option("--report", simplify_report, "Also write the stage report as JSON");
  SectionFlags simplify_flags(*simplify_command, "simplify");

  // metric
  auto* metric_command = app.add_subcommand("metric", "Geometric metric of a surface (sizes from curvature within a Hausdorff tolerance) as a Medit .sol");
  std::string metric_input;
  std::string metric_output;
  std::optional<std::string> metric_mesh_output;
  std::optional<std::string> metric_report;
  metric_command->add_option("IN", metric_input, "Input surface")->required();
  metric_command->add_option("-o,--output", metric_output, "Output .sol (type 1 sizes, or type 3 tensors with --anisotropic)")->required();
  metric_command->add_option("--mesh-output", metric_mesh_output,
                             "Also write the surface the .sol belongs to (e.g. OUT.mesh, for MMG); needed when IN has unreferenced vertices");
  metric_command->add_option("--report", metric_report, "Also write the stage report as JSON");
  SectionFlags metric_flags(*metric_command, "metric");

  // remesh
  auto* remesh_command = app.add_subcommand(
      "remesh", "Computational mesh: a unit mesh for the geometric metric (and a given one), written as OUT.mesh + OUT.sol");
  std::string remesh_input;
  std::string remesh_output;
  std::optional<std::string> remesh_metric;
  std::optional<std::string> remesh_report;
  remesh_command->add_option("IN", remesh_input, "Input surface (best: the geometric mesh of `anatomesh simplify`)")->required();
  remesh_command->add_option("-o,--output", remesh_output, "Output Medit .mesh; its metric goes to the .sol of the same name")->required();
  remesh_command->add_option("--metric,--metric-file", remesh_metric,
                             "Medit .sol of sizes or tensors, one per vertex of IN that a triangle uses (in IN's order), intersected with the "
                             "geometric metric");
  remesh_command->add_option("--report", remesh_report, "Also write the stage report as JSON");
  SectionFlags remesh_flags(*remesh_command, "remesh", {"metric_file"});

  // volume
  auto* volume = app.add_subcommand("volume", "Fill a closed surface with tetrahedra (TetGen, surface kept)");
  std::string volume_input;
  std::string volume_output;
  std::optional<std::string> volume_report;
  volume->add_option("IN", volume_input, "Input closed surface")->required();
  volume->add_option("-o,--output", volume_output, "Output volume mesh (.vtu, .msh, .mesh)")->required();
  volume->add_option("--report", volume_report, "Also write the stage report as JSON");
  std::optional<std::string> volume_openfoam;
  volume->add_option("--openfoam", volume_openfoam,
                     "Also write an OpenFOAM case folder here (constant/polyMesh: a patch per face id, a cellZone per region)");
  SectionFlags volume_flags(*volume, "volume");

  // info
  auto* info = app.add_subcommand("info", "Counts, bounding box and checks of a mesh, the geometry of an image, or the sizes of a Medit .sol");
  std::string info_file;
  info->add_option("FILE", info_file, "Surface, volume mesh or image")->required();

  auto* docs = app.add_subcommand("config-docs", "Print the table of every config key as Markdown (docs/config.md)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error) == 0 ? 0 : 2;
  }

  ConsoleLogger logger(quiet ? spdlog::level::warn : (verbose ? spdlog::level::debug : spdlog::level::info));
  try {
    if (*run) return run_command(run_config, run_output, logger);
    if (*validate) {
      const Config config = load_config(validate_config);
      std::size_t invalid = 0;
      for (const CaseConfig& one : config.cases) {
        if (!one.invalid.empty()) {
          std::cout << "# case " << one.get_string("name") << ": INVALID: " << one.invalid << "\n\n";
          ++invalid;
          continue;
        }
        std::cout << "# case " << one.get_string("name") << "\n" << one.to_yaml() << "\n";
      }
      if (invalid > 0) {
        throw Error(validate_config + ": " + std::to_string(invalid) + " of " + std::to_string(config.cases.size()) +
                    " case(s) invalid (each is reported failed by run, and the others run)");
      }
      std::cout << validate_config << ": valid, " << config.cases.size() << " case(s)\n";
      return 0;
    }
    if (*docs) {
      std::cout << configuration_markdown();
      return 0;
    }
    if (*info) return info_command(info_file);

    CaseConfig config = default_case();
    config.config_directory = std::filesystem::current_path();
    if (*phantom) require_output(phantom_output);
    if (*surface) {
      require_surface_output(surface_output);
      require_output(surface_report);
    }
    if (*reconstruct) {
      require_surface_output(reconstruct_output);
      require_output(reconstruct_report);
    }
    if (*smooth) {
      require_surface_output(smooth_output);
      require_output(smooth_report);
    }
    if (*simplify_command) {
      require_surface_output(simplify_output);
      require_output(simplify_report);
    }
    if (*metric_command) {
      require_output_format(metric_output, {".sol"}, "metric");
      require_output(metric_report);
      if (metric_mesh_output) require_surface_output(*metric_mesh_output);
    }
    if (*remesh_command) {
      require_output(remesh_output);
      if (lowercase(std::filesystem::path(remesh_output).extension().string()) != ".mesh") {
        throw Error("remesh: the output must be a Medit .mesh (its metric goes beside it as .sol), got " + remesh_output);
      }
      require_output(remesh_report);
    }
    if (*volume) {
      require_volume_output(volume_output);
      require_output(volume_report);
      if (volume_openfoam) require_openfoam_output(*volume_openfoam);
    }
    if (*phantom) {
      if (!parse_phantom_shape(phantom_name)) {
        throw Error("phantom: unknown shape '" + phantom_name + "'; choose sphere, torus, bifurcation_aneurysm or nested_spheres");
      }
      config.set(*find_key("phantom", "shape"), phantom_name, true);
      phantom_flags.apply(config);
      finalize_case(config, "command line");
      const Image image = make_phantom(phantom_options(config));
      write_image(image, phantom_output, "uint8");
      std::cout << "wrote " << phantom_output << ": " << image.size[0] << "x" << image.size[1] << "x" << image.size[2] << " voxels\n";
      return 0;
    }
    if (*surface || *smooth || *volume) {
      config.set(*find_key("", "input"), *surface ? surface_input : (*smooth ? smooth_input : volume_input), true);
    }
    if (*surface) {
      surface_flags.apply(config);
      surface_slice_flags.apply(config);
      surface_contour_flags.apply(config);
      if (surface_input_kind) {
        const KeyDescriptor& key = *find_key("", "input_kind");
        config.set(key, parse_scalar_text(key, {*surface_input_kind}, "command line"), true);
      }
      finalize_case(config, "command line");
      // A slice stack or contour file becomes a volume and its inside first; then as for an image.
      const SliceInputKind slice_kind = slice_input_kind(config.get_string("input_kind"), surface_input);
      Image image;
      ExtractionOptions options;
      if (slice_kind != SliceInputKind::kNone) {
        SliceInput prepared = naming_input(surface_input, [&] { return read_slice_input(config, slice_kind, surface_input, logger); });
        image = std::move(prepared.image);
        options = std::move(prepared.inside);
      } else {
        image = read_image(surface_input);
        options = extraction_options(config, image, logger);
      }
      ExtractionReport extraction;
      const SurfaceMesh mesh = extract_case_surface(image, options, config, &extraction, logger);
      nlohmann::json report{{"image", image_json(image, surface_input, logger)},
                            {"extraction", to_json(extraction)},
                            {"checks", surface_checks_json(mesh)}};
      const LabelBoundaryDistance distance = measure_label_boundary_distance(mesh, image, options);
      report["label_boundary_distance"] = {{"max_mm", distance.max_distance_mm}, {"mean_mm", distance.mean_distance_mm},
                                           {"bound_mm", 0.5 * image.voxel_diagonal()}, {"vertices_over_bound", distance.vertices_over_bound}};
      write_report_file(surface_report, report);
      require_closed_outward(report["checks"], "surface");
      if (distance.vertices_over_bound > 0) {
        throw Error("surface: " + std::to_string(distance.vertices_over_bound) +
                    " vertices lie farther than half a voxel diagonal from the label boundary");
      }
      write_surface_warning_of_lost_labels(mesh, surface_output, logger);
      print_surface_summary(surface_output, report["checks"]);
      return 0;
    }
    if (*reconstruct) {
      config.set(*find_key("", "input"), reconstruct_input, true);
      reconstruct_flags.apply(config);
      finalize_case(config, "command line");
      SurfaceMesh mesh;
      const nlohmann::json report =
          naming_input(reconstruct_input, [&] { return run_reconstruct_stage(mesh, read_point_cloud(reconstruct_input), config, logger); });
      write_report_file(reconstruct_report, report);
      write_surface_warning_of_lost_labels(mesh, reconstruct_output, logger);
      const auto& reconstruction = report["reconstruction"];
      std::cout << reconstruct_output << ": " << reconstruction["method"].get<std::string>() << " from "
                << reconstruction["points_used"] << " of " << reconstruction["input_points"] << " points ("
                << reconstruction["outliers_removed"] << " outliers), " << reconstruction["hole_count"] << " hole(s), "
                << reconstruction["holes_filled"] << " filled\n";
      print_surface_summary(reconstruct_output, report["checks"]);
      return 0;
    }
    if (*smooth) {
      smooth_flags.apply(config);
      finalize_case(config, "command line");
      SurfaceMesh mesh = read_surface(smooth_input);
      const nlohmann::json report = naming_input(
          smooth_input, [&] { return writing_failure_report(smooth_report, [&] { return run_smooth_stage(mesh, config, logger); }); });
      write_surface_warning_of_lost_labels(mesh, smooth_output, logger);
      write_report_file(smooth_report, report);
      const auto& smoothing = report["smoothing"];
      std::cout << smooth_output << ": volume change " << smoothing["volume_change_percent"] << " %, max displacement "
                << smoothing["max_displacement_mm"] << " mm, roughness " << smoothing["roughness_before_deg"] << " -> "
                << smoothing["roughness_after_deg"] << " deg, " << smoothing["thickness_held_vertex_count"]
                << " vertices held by the thickness bound\n";
      if (report.contains("thickness")) {
        const auto& thickness = report["thickness"];
        std::cout << smooth_output << ": thin parts (" << thickness["thin_vertices"] << " vertices) moved inward by at most "
                  << fmt::format("{:.3f}", thickness["max_inward_ratio"].get<double>()) << " of their thickness (bound "
                  << fmt::format("{:.3f}", thickness["bound"].get<double>()) << "); thinnest "
                  << fmt::format("{:.3f} -> {:.3f}", thickness["thinnest_before_mm"].get<double>(), thickness["thinnest_after_mm"].get<double>())
                  << " mm\n";
      }
      return 0;
    }
    if (*simplify_command) {
      config.set(*find_key("", "input"), simplify_input, true);
      simplify_flags.apply(config);
      finalize_case(config, "command line");
      SurfaceMesh mesh = read_surface(simplify_input);
      const nlohmann::json report =
          naming_input(simplify_input, [&] {
            return writing_failure_report(simplify_report, [&] { return run_simplify_stage(mesh, simplify_options(config), logger); });
          });
      write_surface_warning_of_lost_labels(mesh, simplify_output, logger);
      write_report_file(simplify_report, report);
      const auto& result = report["simplification"];
      std::cout << "| np | ne | epsilon (mm) | npg | neg | measured Hausdorff (mm) | time (s) |\n|---|---|---|---|---|---|---|\n| "
                << result["input_vertices"] << " | " << result["input_triangles"] << " | " << result["hausdorff_mm"] << " | "
                << result["output_vertices"] << " | " << result["output_triangles"] << " | " << report["hausdorff"]["max_mm"]
                << " | " << result["seconds"] << " |\n";
      print_surface_summary(simplify_output, report["checks"]);
      return 0;
    }
    if (*metric_command) {
      config.set(*find_key("", "input"), metric_input, true);
      metric_flags.apply(config);
      finalize_case(config, "command line");
      const SurfaceMesh mesh = read_surface(metric_input);
      if (mesh.dropped_vertex_count() > 0 && !metric_mesh_output) {
        logger.warning(metric_input + " has " + std::to_string(mesh.dropped_vertex_count()) +
                       " unreferenced vertices, which the .sol leaves out: its vertex numbering matches the surface "
                       "written by --mesh-output, not " + metric_input);
      }
      nlohmann::json report;
      const MetricStageResult result = naming_input(metric_input, [&] { return run_metric_stage(mesh, config, report, logger); });
      write_medit_solution(to_solution(result.field), metric_output);
      if (metric_mesh_output) write_surface_warning_of_lost_labels(result.surface, *metric_mesh_output, logger);
      write_report_file(metric_report, report);
      const auto& figures = report["metric"];
      std::cout << metric_output << ": " << figures["vertices"] << " vertices, " << (result.field.anisotropic ? "tensors" : "sizes")
                << ", epsilon " << figures["hausdorff_mm"] << " mm, sizes " << figures["size_min_mm"] << "-" << figures["size_max_mm"]
                << " mm (mean " << figures["size_mean_mm"] << "), anisotropy up to " << figures["anisotropy_max"] << ", "
                << figures["seconds"] << " s\n";
      return 0;
    }
    if (*remesh_command) {
      config.set(*find_key("", "input"), remesh_input, true);
      remesh_flags.apply(config);
      if (remesh_metric) config.set(*find_key("remesh", "metric_file"), std::filesystem::absolute(*remesh_metric).string(), true);
      finalize_case(config, "command line");
      const std::string solution_output = std::filesystem::path(remesh_output).replace_extension(".sol").string();
      // OUT.sol beside OUT.mesh: the given metric of the same name would be lost without a word.
      if (remesh_metric && std::filesystem::absolute(*remesh_metric).lexically_normal() ==
                               std::filesystem::absolute(solution_output).lexically_normal()) {
        throw Error("remesh: the metric written beside " + remesh_output + " would be " + solution_output +
                    ", the --metric file itself; give the output another name");
      }
      SurfaceMesh mesh = read_surface(remesh_input);
      nlohmann::json report;
      const MetricField field = naming_input(
          remesh_input, [&] { return writing_failure_report(remesh_report, [&] { return run_remesh_stage(mesh, config, report, logger); }); });
      write_surface_warning_of_lost_labels(mesh, remesh_output, logger);
      write_medit_solution(to_solution(field), solution_output);
      write_report_file(remesh_report, report);
      const auto& r = report["remeshing"];
      const auto& out = r["output_in_metric"];
      std::cout << "| np | ne | np out | ne out | Q mean | Q min | l_M mean | edges in [1/sqrt2, sqrt2] | gradation (max, mean) | measured Hausdorff (mm) | "
                   "epsilon (mm) | time (s) |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n| "
                << r["input_vertices"] << " | " << r["input_triangles"] << " | " << r["output_vertices"] << " | " << r["output_triangles"]
                << " | " << out["mean_quality"] << " | " << out["min_quality"] << " | " << out["mean_edge_length"] << " | "
                << 100.0 * out["fraction_unit_edges"].get<double>() << "% | " << out["max_gradation"] << ", " << out["mean_gradation"] << " | "
                << report["hausdorff"]["max_mm"]
                << " | " << r["hausdorff_mm"] << " | " << r["seconds"] << " |\n";
      std::cout << "edge lengths in the metric:";
      for (const auto& bin : out["edge_length_histogram"]) {
        std::cout << " [" << bin["from"] << ", " << bin["to"] << "): " << bin["edges"] << ";";
      }
      std::cout << "\nqualities in the metric (tenths):";
      for (const auto& count : out["quality_histogram"]) std::cout << " " << count;
      std::cout << "\n";
      print_surface_summary(remesh_output, report["checks"]);
      std::cout << "metric: " << solution_output << "\n";
      return 0;
    }
    if (*volume) {
      volume_flags.apply(config);
      finalize_case(config, "command line");
      SurfaceMesh mesh = read_surface(volume_input);
      const VolumeWriteOptions names = volume_write_options(config);  // a malformed name fails before meshing
      nlohmann::json stage;
      TetMesh tets;
      try {
        tets = run_volume_stage(mesh, config, stage, logger);
      } catch (const SurfaceRejectedError& rejected) {
        // The files a refused surface leaves: the triangles the user has to repair, and the
        // report (asked for) saying why.
        const std::filesystem::path findings = volume_output + ".preflight.vtp";
        write_preflight_findings(mesh, rejected, findings);
        const std::string message = volume_input + ": " + rejected.what() + " (the offending triangles are in " + findings.string() + ")";
        stage["error"] = message;
        write_report_file(volume_report, stage);
        throw Error(message);
      } catch (const Error& error) {
        const std::string message = naming_input_in(volume_input, error.what());
        stage["error"] = message;
        write_report_file(volume_report, stage);
        throw Error(message);
      }
      warn_of_unused_names(tets, names, logger);
      write_volume(tets, volume_output, names);
      if (volume_openfoam) {
        try {
          stage["openfoam"] = to_json(write_openfoam(tets, *volume_openfoam, names));
        } catch (...) {
          std::error_code ignored;
          std::filesystem::remove(volume_output, ignored);  // all outputs or none
          throw;
        }
      }
      write_report_file(volume_report, stage);
      const auto& quality = stage["volume"]["quality"];
      std::cout << volume_output << ": " << quality["tetrahedra"] << " tetrahedra, " << quality["points"] << " points, dihedral "
                << quality["min_dihedral_deg"] << "-" << quality["max_dihedral_deg"] << " deg, max radius-edge "
                << quality["max_radius_edge_ratio"] << "\n";
      if (stage.contains("openfoam")) {
        std::cout << *volume_openfoam << ": OpenFOAM case, " << stage["openfoam"]["cells"] << " cells, patches";
        for (const auto& patch : stage["openfoam"]["patches"]) {
          std::cout << " " << patch["name"].get<std::string>() << " (" << patch["faces"] << ")";
        }
        std::cout << "\n";
      }
      return 0;
    }
  } catch (const std::exception& error) {
    std::cerr << "anatomesh: error: " << error.what() << "\n";
    return 1;
  }
  return 2;
}
