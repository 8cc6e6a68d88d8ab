// The table of every configuration key, and the parsing and formatting that it drives.
#include "anatomesh/pipeline/config_schema.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include "anatomesh/core/error.h"

namespace anatomesh::pipeline {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
using Strings = std::vector<std::string>;
using Integers = std::vector<std::int64_t>;
using Reals = std::vector<double>;

// Defaults follow the paper (Taubin λ = 0.33, μ = −0.34) and TetGen's documented ranges; sizes
// are millimetres because every input is converted to physical coordinates on reading.
const std::vector<KeyDescriptor>& table() {
  static const std::vector<KeyDescriptor> keys = {
      // ----- case ----------------------------------------------------------------------
      {"", "name", ValueType::kString, "", std::string("case"), 0, 0, {},
       "Case name; the outputs go to <output_directory>/<name>/. In a batch each case needs its own name.", ""},
      {"", "input", ValueType::kPath, "", {}, 0, 0, {},
       "Input file: a label map or grey image (.nii, .nii.gz, .mha, .mhd, .nrrd, .nhdr, .vtk, or a DICOM folder) "
       "or a surface mesh (.stl, .obj, .ply, .off, .vtp, .vtk, .mesh). Relative to the config file. "
       "Give either input or phantom.shape.", ""},
      {"", "input_kind", ValueType::kEnum, "", std::string("auto"), 0, 0, {"auto", "image", "surface"},
       "How to read input: auto decides by extension (.vtk is tried as an image first).", ""},
      {"", "output_directory", ValueType::kPath, "", std::string("anatomesh_output"), 0, 0, {},
       "Folder for every case's outputs and report.json. Relative to the config file.", ""},
      {"", "stages", ValueType::kStringList, "", Strings{"surface", "smooth", "volume"}, 0, 0,
       {"surface", "smooth", "simplify", "volume"},
       "Stages to run, in this order. 'surface' extracts a surface from an image; for a surface-mesh input "
       "it is skipped when stages is not given. 'simplify' (the geometric mesh) is not in the default "
       "chain: its coarse, curvature-sized triangles are not yet a computational mesh for TetGen.", ""},
      // ----- phantom --------------------------------------------------------------------
      {"phantom", "shape", ValueType::kEnum, "", {}, 0, 0, {"sphere", "torus", "bifurcation_aneurysm", "nested_spheres"},
       "Generate a synthetic label map of this analytic shape instead of reading input.", ""},
      {"phantom", "size", ValueType::kReal, "mm", 40.0, 1.0, 10000.0, {}, "Edge of the cubic field of view.", ""},
      {"phantom", "spacing", ValueType::kRealList, "mm", Reals{0.5, 0.5, 0.5}, 1e-3, 100.0, {},
       "Voxel size along i, j, k (three values; anisotropic allowed).", ""},
      {"phantom", "rotation_deg", ValueType::kReal, "deg", 0.0, -360.0, 360.0, {},
       "Rotation of the image direction matrix about (1,1,1); the physical shape does not move.", ""},
      {"phantom", "flip_k", ValueType::kBool, "", false, 0, 0, {}, "Flip the third index axis (a left-handed direction matrix).", ""},
      {"phantom", "noise", ValueType::kReal, "", 0.0, 0.0, 1.0, {},
       "Probability that a voxel next to the boundary flips its label.", ""},
      {"phantom", "seed", ValueType::kInteger, "", std::int64_t{1}, 0, 4294967295.0, {}, "Random seed of the noise.", ""},
      // ----- surface (extraction) ----------------------------------------------------------
      {"surface", "labels", ValueType::kIntegerList, "", {}, -2147483648.0, 2147483647.0, {},
       "Labels inside the object (label-map mode). Not given and no threshold: every label other than 0.", "label"},
      {"surface", "threshold", ValueType::kReal, "image units", {}, -kInfinity, kInfinity, {},
       "Grey-image mode: the iso-value separating inside from outside.", ""},
      {"surface", "inside", ValueType::kEnum, "", std::string("above"), 0, 0, {"above", "below"},
       "Grey-image mode: whether the inside is above or below the threshold.", ""},
      {"surface", "largest_component", ValueType::kBool, "", false, 0, 0, {},
       "Keep only the connected surface component of largest area.", ""},
      // ----- smooth -------------------------------------------------------------------------
      {"smooth", "iterations", ValueType::kInteger, "", std::int64_t{50}, 0, 100000, {},
       "Taubin lambda|mu iterations (the paper uses 150 on raw staircases).", ""},
      {"smooth", "lambda", ValueType::kReal, "", 0.33, 1e-6, 0.999999, {}, "Positive Taubin step, 0 < lambda < 1.", ""},
      {"smooth", "mu", ValueType::kReal, "", -0.34, -0.999999, -1e-6, {},
       "Negative Taubin step; must satisfy mu < -lambda so the object does not shrink.", ""},
      {"smooth", "weighting", ValueType::kEnum, "", std::string("uniform"), 0, 0, {"uniform", "inverse_distance"},
       "Laplacian weights over the first ring: 1/valence, or proportional to 1/edge length.", ""},
      {"smooth", "keep_boundaries", ValueType::kBool, "", true, 0, 0, {}, "Keep open-boundary vertices fixed.", ""},
      {"smooth", "keep_label_interfaces", ValueType::kBool, "", true, 0, 0, {},
       "Keep vertices between triangles of different labels fixed.", ""},
      {"smooth", "preserve_ridges", ValueType::kBool, "", false, 0, 0, {},
       "Detect ridges first and let ridge vertices move only along them. Off by default: on raw voxel "
       "surfaces every staircase step looks like a ridge.", ""},
      {"smooth", "ridge_angle_deg", ValueType::kReal, "deg", 45.0, 1.0, 179.0, {},
       "With preserve_ridges: an edge whose two triangles' normals differ by more than this is a ridge.", ""},
      // ----- simplify -------------------------------------------------------------------------
      {"simplify", "hausdorff", ValueType::kReal, "mm", {}, 1e-9, 1e9, {},
       "Tolerance epsilon: every point of the result within this distance of the input and back "
       "(two-sided Hausdorff). Give this or hausdorff_relative.", ""},
      {"simplify", "hausdorff_relative", ValueType::kReal, "", 0.001, 1e-7, 0.5, {},
       "Tolerance as a fraction of the bounding-box diagonal (0.001 = 0.1%); used when hausdorff is not given.", ""},
      {"simplify", "normal_angle_deg", ValueType::kReal, "deg", 30.0, 1.0, 90.0, {},
       "Normal cone theta: every triangle within this angle of the input's normal at each of its vertices.", ""},
      {"simplify", "ridge_angle_deg", ValueType::kReal, "deg", 45.0, 1.0, 179.0, {},
       "Edges whose triangles' normals differ by more than this are ridges, kept with their corners.", ""},
      {"simplify", "min_quality", ValueType::kReal, "", 0.2, 0.01, 0.99, {},
       "Shape floor (4*sqrt(3)*area/sum of squared edges, 1 = equilateral) for new triangles, unless they "
       "are no worse than the ones they replace.", ""},
      {"simplify", "passes", ValueType::kInteger, "", std::int64_t{4}, 1, 100, {},
       "Rounds of collapses, flips and vertex relocation.", ""},
      // ----- volume ---------------------------------------------------------------------------
      {"volume", "quality", ValueType::kReal, "", 1.5, 1.0, 100.0, {},
       "Bound on the radius-edge ratio of every tetrahedron (TetGen -q).", ""},
      {"volume", "min_dihedral_deg", ValueType::kReal, "deg", 10.0, 0.0, 30.0, {},
       "Minimum dihedral angle TetGen's quality refinement aims for (TetGen -q's second value).", ""},
      {"volume", "max_volume", ValueType::kReal, "mm^3", 0.0, 0.0, kInfinity, {},
       "Upper bound on each tetrahedron's volume (TetGen -a); 0 means no bound.", ""},
      {"volume", "timeout_seconds", ValueType::kReal, "s", 600.0, 1.0, 86400.0, {},
       "TetGen runs in a child process that is stopped after this long.", ""},
      {"volume", "preflight", ValueType::kBool, "", true, 0, 0, {},
       "Check the surface (closed, manifold, no self-intersection, no degenerate triangle) before TetGen.", ""},
      // ----- output ---------------------------------------------------------------------------
      {"output", "surface_files", ValueType::kStringList, "", Strings{"surface.vtp"}, 0, 0, {},
       "Surface files written in the case folder; the format follows the extension "
       "(.stl, .obj, .ply, .off, .vtp, .vtk, .mesh).", ""},
      {"output", "volume_files", ValueType::kStringList, "", Strings{"volume.vtu", "volume.msh", "volume.mesh"}, 0, 0, {},
       "Volume files written in the case folder (.vtu, .msh = Gmsh 4.1, .mesh = Medit).", ""},
  };
  return keys;
}

const std::vector<SectionDescriptor>& sections() {
  static const std::vector<SectionDescriptor> list = {
      {"", "The case: what to read, what to run, where to write."},
      {"phantom", "A synthetic label map with analytic geometry, instead of an input file."},
      {"surface", "Extraction of a closed, outward surface from a label map or grey image (VTK flying edges)."},
      {"smooth", "Taubin lambda|mu smoothing, which removes voxel staircases without shrinking."},
      {"simplify", "The geometric mesh: the fewest triangles within a two-sided Hausdorff distance of the input."},
      {"volume", "Tetrahedra by TetGen, the surface kept exactly, one region per label."},
      {"output", "Files written for each case, besides report.json."},
  };
  return list;
}

bool is_number_type(ValueType type) {
  return type == ValueType::kInteger || type == ValueType::kReal || type == ValueType::kIntegerList || type == ValueType::kRealList;
}
bool is_list_type(ValueType type) {
  return type == ValueType::kIntegerList || type == ValueType::kRealList || type == ValueType::kStringList;
}

std::string format_number(double value) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::ostringstream text;
  text << value;
  return text.str();
}

std::string choices_text(const KeyDescriptor& key) {
  std::string text;
  for (std::size_t i = 0; i < key.choices.size(); ++i) text += (i ? ", " : "") + std::string(key.choices[i]);
  return text;
}

double parse_number(const KeyDescriptor& key, const std::string& text, bool integer, const std::string& where) {
  const std::string label = where + ": " + key.qualified_name();
  double value = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (integer) {
    std::int64_t parsed = 0;
    const auto result = std::from_chars(begin, end, parsed);
    if (result.ec != std::errc() || result.ptr != end) throw Error(label + ": expected an integer, got '" + text + "'");
    value = static_cast<double>(parsed);
  } else {
    const auto result = std::from_chars(begin, end, value);
    if (result.ec != std::errc() || result.ptr != end || !std::isfinite(value)) {
      throw Error(label + ": expected a number, got '" + text + "'");
    }
  }
  if (value < key.minimum || value > key.maximum) {
    throw Error(label + ": " + text + " is out of range [" + format_number(key.minimum) + ", " + format_number(key.maximum) + "]" +
                (key.unit.empty() ? "" : " " + std::string(key.unit)));
  }
  return value;
}

}  // namespace

std::string KeyDescriptor::qualified_name() const {
  return section.empty() ? std::string(name) : std::string(section) + "." + std::string(name);
}

std::string KeyDescriptor::cli_flag() const {
  std::string text(flag.empty() ? name : flag);
  std::replace(text.begin(), text.end(), '_', '-');
  return "--" + text;
}

std::span<const KeyDescriptor> configuration_keys() { return table(); }
std::span<const SectionDescriptor> configuration_sections() { return sections(); }

std::vector<const KeyDescriptor*> section_keys(std::string_view section) {
  std::vector<const KeyDescriptor*> keys;
  for (const KeyDescriptor& key : table()) {
    if (key.section == section) keys.push_back(&key);
  }
  return keys;
}

const KeyDescriptor* find_key(std::string_view section, std::string_view name) {
  for (const KeyDescriptor& key : table()) {
    if (key.section == section && key.name == name) return &key;
  }
  return nullptr;
}

std::string_view type_name(ValueType type) {
  switch (type) {
    case ValueType::kBool: return "bool";
    case ValueType::kInteger: return "integer";
    case ValueType::kReal: return "number";
    case ValueType::kString: return "string";
    case ValueType::kPath: return "path";
    case ValueType::kEnum: return "choice";
    case ValueType::kIntegerList: return "list of integers";
    case ValueType::kRealList: return "list of numbers";
    case ValueType::kStringList: return "list of strings";
  }
  return "?";
}

std::string format_value(const Value& value) {
  struct Formatter {
    std::string operator()(std::monostate) const { return "(none)"; }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return format_number(d); }
    std::string operator()(const std::string& s) const { return s; }
    std::string operator()(const Integers& list) const {
      std::string text = "[";
      for (std::size_t i = 0; i < list.size(); ++i) text += (i ? ", " : "") + std::to_string(list[i]);
      return text + "]";
    }
    std::string operator()(const Reals& list) const {
      std::string text = "[";
      for (std::size_t i = 0; i < list.size(); ++i) text += (i ? ", " : "") + format_number(list[i]);
      return text + "]";
    }
    std::string operator()(const Strings& list) const {
      std::string text = "[";
      for (std::size_t i = 0; i < list.size(); ++i) text += (i ? ", " : "") + list[i];
      return text + "]";
    }
  };
  return std::visit(Formatter{}, value);
}

Value parse_scalar_text(const KeyDescriptor& key, const std::vector<std::string>& elements, const std::string& where) {
  const std::string label = where + ": " + key.qualified_name();
  if (!is_list_type(key.type) && elements.size() != 1) {
    throw Error(label + ": expected one " + std::string(type_name(key.type)) + ", got a list of " + std::to_string(elements.size()));
  }
  switch (key.type) {
    case ValueType::kBool: {
      const std::string& text = elements[0];
      if (text == "true" || text == "yes" || text == "on" || text == "1") return true;
      if (text == "false" || text == "no" || text == "off" || text == "0") return false;
      throw Error(label + ": expected true or false, got '" + text + "'");
    }
    case ValueType::kInteger:
      return static_cast<std::int64_t>(parse_number(key, elements[0], true, where));
    case ValueType::kReal:
      return parse_number(key, elements[0], false, where);
    case ValueType::kString:
    case ValueType::kPath:
      if (elements[0].empty()) throw Error(label + ": must not be empty");
      return elements[0];
    case ValueType::kEnum:
      if (std::find(key.choices.begin(), key.choices.end(), elements[0]) == key.choices.end()) {
        throw Error(label + ": '" + elements[0] + "' is not one of: " + choices_text(key));
      }
      return elements[0];
    case ValueType::kIntegerList: {
      Integers list;
      for (const std::string& text : elements) list.push_back(static_cast<std::int64_t>(parse_number(key, text, true, where)));
      if (list.empty()) throw Error(label + ": the list must not be empty");
      return list;
    }
    case ValueType::kRealList: {
      Reals list;
      for (const std::string& text : elements) list.push_back(parse_number(key, text, false, where));
      if (list.empty()) throw Error(label + ": the list must not be empty");
      return list;
    }
    case ValueType::kStringList: {
      for (const std::string& text : elements) {
        if (!key.choices.empty() && std::find(key.choices.begin(), key.choices.end(), text) == key.choices.end()) {
          throw Error(label + ": '" + text + "' is not one of: " + choices_text(key));
        }
      }
      return elements;
    }
  }
  throw Error(label + ": unsupported type");
}

std::string configuration_markdown() {
  std::ostringstream text;
  text << "# Configuration keys\n\n"
       << "Generated by `anatomesh config-docs` from the table in `pipeline/src/config_schema.cpp`;\n"
       << "a test fails when this page and the table disagree. Every key of a section is also a flag of\n"
       << "the matching one-shot subcommand (`--key-name`, `_` written `-`).\n\n"
       << "A config is a YAML map of these keys (sections are nested maps). A batch lists cases under\n"
       << "`cases:`; keys outside `cases` are defaults for every case. Unknown keys, wrong types and\n"
       << "out-of-range values are errors that name the file, line and key.\n";
  for (const SectionDescriptor& section : sections()) {
    text << "\n## " << (section.name.empty() ? "Top level" : "`" + std::string(section.name) + "`") << "\n\n"
         << section.help << "\n\n"
         << "| key | type | unit | default | range / choices | flag | meaning |\n"
         << "| --- | --- | --- | --- | --- | --- | --- |\n";
    for (const KeyDescriptor* key : section_keys(section.name)) {
      std::string range;
      if (!key->choices.empty()) {
        range = choices_text(*key);
      } else if (is_number_type(key->type)) {
        range = "[" + format_number(key->minimum) + ", " + format_number(key->maximum) + "]";
      }
      text << "| `" << key->qualified_name() << "` | " << type_name(key->type) << " | " << key->unit << " | "
           << (std::holds_alternative<std::monostate>(key->default_value) ? "" : "`" + format_value(key->default_value) + "`")
           << " | " << range << " | `" << key->cli_flag() << "` | " << key->help << " |\n";
    }
  }
  return text.str();
}

}  // namespace anatomesh::pipeline
