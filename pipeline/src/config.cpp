// Reading a YAML config into validated cases, with errors that name the file, line and key.
#include "anatomesh/pipeline/config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <fstream>
#include <set>
#include <sstream>

#include "anatomesh/core/error.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/mesh_io/volume_io.h"

namespace anatomesh::pipeline {
namespace {

std::string location(const std::filesystem::path& source, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  std::string text = source.string();
  if (mark.line >= 0) text += ":" + std::to_string(mark.line + 1);
  return text;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

bool is_section(std::string_view name) {
  for (const SectionDescriptor& section : configuration_sections()) {
    if (!section.name.empty() && section.name == name) return true;
  }
  return false;
}

std::string unknown_key_message(std::string_view section, const std::string& name) {
  std::string best;
  std::size_t best_distance = 3;  // suggest only near misses
  std::vector<std::string> candidates;
  for (const KeyDescriptor* key : section_keys(section)) candidates.emplace_back(key->name);
  if (section.empty()) {
    for (const SectionDescriptor& s : configuration_sections()) {
      if (!s.name.empty()) candidates.emplace_back(s.name);
    }
    candidates.emplace_back("cases");
  }
  for (const std::string& candidate : candidates) {
    const std::size_t d = edit_distance(name, candidate);
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  std::string message = "unknown key '" + (section.empty() ? name : std::string(section) + "." + name) + "'";
  if (!best.empty()) message += "; did you mean '" + best + "'?";
  return message;
}

std::vector<std::string> scalar_elements(const YAML::Node& node, const std::string& where, const std::string& key_name) {
  std::vector<std::string> elements;
  if (node.IsScalar()) {
    elements.push_back(node.Scalar());
  } else if (node.IsSequence()) {
    for (const YAML::Node& element : node) {
      if (!element.IsScalar()) throw Error(where + ": " + key_name + ": list elements must be plain values");
      elements.push_back(element.Scalar());
    }
  } else if (node.IsNull()) {
    throw Error(where + ": " + key_name + ": has no value");
  } else {
    throw Error(where + ": " + key_name + ": expected a value or a list, got a map");
  }
  return elements;
}

void apply_map(CaseConfig& config, const YAML::Node& map, std::string_view section, const std::filesystem::path& source) {
  for (const auto& entry : map) {
    const YAML::Node& key_node = entry.first;
    const YAML::Node& value_node = entry.second;
    const std::string where = location(source, key_node);
    if (!key_node.IsScalar()) throw Error(where + ": keys must be plain names");
    const std::string name = key_node.Scalar();
    if (section.empty() && name == "cases") continue;
    if (section.empty() && is_section(name)) {
      if (!value_node.IsMap()) throw Error(where + ": '" + name + "' must be a map of keys");
      apply_map(config, value_node, name, source);
      continue;
    }
    const KeyDescriptor* key = find_key(section, name);
    if (!key) throw Error(where + ": " + unknown_key_message(section, name));
    // A quoted scalar is a string in YAML: '5' for a number, or 'false' for a bool, is a type
    // error, as the docs say, not a value read through the quotes.
    const bool wants_text = key->type == ValueType::kString || key->type == ValueType::kPath || key->type == ValueType::kEnum ||
                            key->type == ValueType::kStringList;
    if (!wants_text) {
      const auto quoted = [](const YAML::Node& scalar) { return scalar.IsScalar() && scalar.Tag() == "!"; };
      bool any_quoted = quoted(value_node);
      if (value_node.IsSequence()) {
        for (const YAML::Node& element : value_node) any_quoted = any_quoted || quoted(element);
      }
      if (any_quoted) {
        throw Error(where + ": " + key->qualified_name() + ": expected " + std::string(type_name(key->type)) +
                    ", got a quoted string (write the value without quotes)");
      }
    }
    config.set(*key, parse_scalar_text(*key, scalar_elements(value_node, where, key->qualified_name()), where), true, where);
  }
}

}  // namespace

const Value& CaseConfig::value(std::string_view qualified_name) const {
  const auto found = values_.find(qualified_name);
  if (found == values_.end()) throw Error("internal: no configuration key " + std::string(qualified_name));
  return found->second;
}

bool CaseConfig::is_set(std::string_view qualified_name) const {
  const auto found = explicit_.find(qualified_name);
  return found != explicit_.end() && found->second;
}

void CaseConfig::set(const KeyDescriptor& key, Value value, bool explicitly, std::string origin) {
  const std::string name = key.qualified_name();
  values_[name] = std::move(value);
  explicit_[name] = explicitly;
  if (origin.empty()) {
    origins_.erase(name);
  } else {
    origins_[name] = std::move(origin);
  }
}

std::string CaseConfig::origin_or(std::string_view qualified_name, const std::string& fallback) const {
  const auto found = origins_.find(qualified_name);
  return found == origins_.end() ? fallback : found->second;
}

bool CaseConfig::has_value(std::string_view name) const { return !std::holds_alternative<std::monostate>(value(name)); }
bool CaseConfig::get_bool(std::string_view name) const { return std::get<bool>(value(name)); }
std::int64_t CaseConfig::get_integer(std::string_view name) const { return std::get<std::int64_t>(value(name)); }
double CaseConfig::get_real(std::string_view name) const { return std::get<double>(value(name)); }
const std::string& CaseConfig::get_string(std::string_view name) const { return std::get<std::string>(value(name)); }
std::vector<std::int64_t> CaseConfig::get_integer_list(std::string_view name) const {
  return has_value(name) ? std::get<std::vector<std::int64_t>>(value(name)) : std::vector<std::int64_t>{};
}
std::vector<double> CaseConfig::get_real_list(std::string_view name) const {
  return has_value(name) ? std::get<std::vector<double>>(value(name)) : std::vector<double>{};
}
std::vector<std::string> CaseConfig::get_string_list(std::string_view name) const {
  return has_value(name) ? std::get<std::vector<std::string>>(value(name)) : std::vector<std::string>{};
}

nlohmann::json CaseConfig::to_json() const {
  nlohmann::json json = nlohmann::json::object();
  for (const KeyDescriptor& key : configuration_keys()) {
    const Value& v = value(key.qualified_name());
    nlohmann::json item;
    std::visit(
        [&](const auto& x) {
          if constexpr (std::is_same_v<std::decay_t<decltype(x)>, std::monostate>) {
            item = nullptr;
          } else {
            item = x;
          }
        },
        v);
    if (key.section.empty()) {
      json[std::string(key.name)] = item;
    } else {
      json[std::string(key.section)][std::string(key.name)] = item;
    }
  }
  return json;
}

std::string CaseConfig::to_yaml() const {
  // Text that reads back as this configuration: strings double-quoted with JSON's escapes (which
  // YAML's double-quoted scalars share), so that a name like "a: b" or "#1" stays a string.
  const auto quoted = [](const std::string& text) { return nlohmann::json(text).dump(); };
  const auto yaml_value = [&](const Value& v) {
    if (const auto* text = std::get_if<std::string>(&v)) return quoted(*text);
    if (const auto* list = std::get_if<std::vector<std::string>>(&v)) {
      std::string joined = "[";
      for (std::size_t i = 0; i < list->size(); ++i) joined += (i ? ", " : "") + quoted((*list)[i]);
      return joined + "]";
    }
    return format_value(v);
  };
  std::ostringstream text;
  for (const SectionDescriptor& section : configuration_sections()) {
    const bool nested = !section.name.empty();
    if (nested) text << section.name << ":\n";
    for (const KeyDescriptor* key : section_keys(section.name)) {
      const Value& v = value(key->qualified_name());
      if (std::holds_alternative<std::monostate>(v)) continue;
      // surface.inside applies only with a threshold, and is refused without one (finalize_case).
      if (key->qualified_name() == "surface.inside" && !has_value("surface.threshold")) continue;
      text << (nested ? "  " : "") << key->name << ": " << yaml_value(v) << "\n";
    }
  }
  return text.str();
}

std::string lowercase_extension(const std::filesystem::path& path) {
  std::string name = path.filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (name.size() > 7 && name.ends_with(".nii.gz")) return ".nii.gz";
  const auto dot = name.rfind('.');
  return dot == std::string::npos ? std::string() : name.substr(dot);
}

CaseConfig default_case() {
  CaseConfig config;
  for (const KeyDescriptor& key : configuration_keys()) config.set(key, key.default_value, false);
  return config;
}

// simplify.min_quality where a remesh stage follows in the same case (measured in
// docs/benchmarks.md, Table II's seventeenth-session notes): needles of the geometric mesh are
// where the remesher's support twists and its splits fold.
constexpr double kRemeshedGeometricMinQuality = 0.5;

// Gmsh 4.8 refuses a physical name longer than 252 characters (measured); a patch or zone name
// is a word, not a sentence.
constexpr std::size_t kLongestIdName = 128;

// A file or folder name with no path in it: what a case's name and its outputs must be, so that
// everything a case writes stays in its own folder. Nor control characters (a newline made a
// folder no shell lists plainly), spaces at either end (a name " " made a folder that looks
// like none), or more than 255 bytes (the file systems' limit, met only after the meshing).
bool is_plain_name(const std::string& text) {
  const bool control = std::any_of(text.begin(), text.end(), [](unsigned char c) { return c < ' ' || c == 127; });
  return !text.empty() && text.size() <= 255 && !control && text.front() != ' ' && text.back() != ' ' &&
         text.find('/') == std::string::npos && text.find('\\') == std::string::npos && text != "." && text != "..";
}
constexpr const char* kPlainNameRule = "no '/' or '\\', not '.' or '..', no control characters, no space at either end, at most 255 bytes";

std::map<std::int32_t, std::string> parse_id_names(const CaseConfig& config, const std::string& key, const std::string& where) {
  std::map<std::int32_t, std::string> names;
  if (!config.has_value(key)) return names;
  const std::string at = config.origin_or(key, where);
  const std::string prefix = (at.empty() ? "" : at + ": ") + key;
  std::set<std::string> seen;
  for (const std::string& entry : config.get_string_list(key)) {
    const auto equals = entry.find('=');
    std::int32_t id = 0;
    const char* begin = entry.data();
    const auto parsed = std::from_chars(begin, begin + (equals == std::string::npos ? 0 : equals), id);
    if (equals == std::string::npos || equals == 0 || parsed.ec != std::errc() || parsed.ptr != begin + equals ||
        equals + 1 == entry.size()) {
      throw Error(prefix + ": '" + entry + "' is not ID=NAME (an integer id, '=', a name), e.g. 2=inlet");
    }
    const std::string name = entry.substr(equals + 1);
    const bool word = std::none_of(name.begin(), name.end(), [](unsigned char c) {
      return c <= ' ' || c >= 127 || c == '"' || c == '\'' || c == '{' || c == '}' || c == '(' || c == ')' || c == ';' || c == '/' ||
             c == '\\';
    });
    if (!word) {
      throw Error(prefix + ": the name of id " + std::to_string(id) +
                  " is not a word (letters, digits, '_', '-', '.'; no spaces, quotes, brackets, ';' or slashes): Gmsh and "
                  "OpenFOAM would not read it back");
    }
    if (name.size() > kLongestIdName) {
      throw Error(prefix + ": the name of id " + std::to_string(id) + " has " + std::to_string(name.size()) + " characters; at most " +
                  std::to_string(kLongestIdName));
    }
    if (!names.emplace(id, name).second) throw Error(prefix + ": id " + std::to_string(id) + " is named twice");
    if (!seen.insert(name).second) throw Error(prefix + ": the name '" + name + "' is given to two ids");
  }
  return names;
}

void finalize_case(CaseConfig& config, const std::string& where) {
  const bool has_input = config.has_value("input");
  const bool has_phantom = config.has_value("phantom.shape");
  if (has_input == has_phantom) {
    throw Error(where + ": give exactly one of 'input' (a file) and 'phantom.shape' (a synthetic label map)");
  }
  if (config.has_value("surface.labels") && config.has_value("surface.threshold")) {
    throw Error(config.origin_or("surface.threshold", where) + ": give either surface.labels (label map) or surface.threshold (grey image), not both");
  }
  if (config.is_set("surface.inside") && !config.has_value("surface.threshold")) {
    throw Error(config.origin_or("surface.inside", where) + ": surface.inside applies only with surface.threshold");
  }
  if (!(config.get_real("smooth.mu") < -config.get_real("smooth.lambda"))) {
    throw Error(config.origin_or("smooth.mu", where) + ": smooth.mu (" + format_value(config.value("smooth.mu")) + ") must be below -smooth.lambda (" +
                format_value(config.value("smooth.lambda")) + "), or the surface shrinks");
  }
  if (config.get_real_list("phantom.spacing").size() != 3) {
    throw Error(config.origin_or("phantom.spacing", where) + ": phantom.spacing needs three values (i, j, k), got " + format_value(config.value("phantom.spacing")));
  }
  const auto stages = config.get_string_list("stages");
  if (stages.empty()) throw Error(config.origin_or("stages", where) + ": stages must list at least one stage");
  // 'surface' extracts from an image: given for a file that can only be a surface mesh, the run
  // failed after reading it; `validate` passed it. (.ply and .off may be point clouds, whose
  // surface stage reconstructs; .vtk may be an image: the run decides those from the content.)
  if (has_input && config.is_set("stages") && std::find(stages.begin(), stages.end(), "surface") != stages.end() &&
      (config.get_string("input_kind") == "auto" || config.get_string("input_kind") == "surface")) {
    const std::string extension = lowercase_extension(config.get_string("input"));
    if (extension == ".stl" || extension == ".obj" || extension == ".vtp" || extension == ".mesh" || config.get_string("input_kind") == "surface") {
      throw Error(config.origin_or("stages", where) + ": stages: 'surface' extracts a surface from an image, but input '" +
                  config.get_string("input") + "' is a surface mesh; leave 'surface' out of stages");
    }
  }
  // Sections with a tolerance: never both keys; with size bounds: h_min at most h_max.
  for (const std::string section : {"simplify", "metric", "remesh"}) {
    if (config.is_set(section + ".hausdorff") && config.is_set(section + ".hausdorff_relative")) {
      throw Error(config.origin_or(section + ".hausdorff_relative", where) + ": give either " + section + ".hausdorff (mm) or " + section +
                  ".hausdorff_relative (fraction of the bounding-box diagonal), not both");
    }
  }
  // 0 switches the graded run off; a growth factor below 1 would shrink the size inward.
  if (const double gradation = config.get_real("volume.volume_gradation"); gradation != 0.0 && gradation < 1.0) {
    throw Error(config.origin_or("volume.volume_gradation", where) + ": volume.volume_gradation (" + format_value(config.value("volume.volume_gradation")) +
                ") must be 0 (off) or a growth factor from 1 to 10");
  }
  for (const std::string section : {"metric", "remesh"}) {
    const std::string h_min = section + ".h_min", h_max = section + ".h_max";
    if (config.has_value(h_min) && config.has_value(h_max) && config.get_real(h_min) > config.get_real(h_max)) {
      throw Error(config.origin_or(h_min, where) + ": " + h_min + " (" + format_value(config.value(h_min)) + " mm) exceeds " + h_max + " (" +
                  format_value(config.value(h_max)) + " mm)");
    }
  }
  // The order is the schema's list of stage names.
  const std::vector<std::string_view>& order = find_key("", "stages")->choices;
  std::string order_text;
  for (const std::string_view stage : order) order_text += (order_text.empty() ? "" : ", ") + std::string(stage);
  std::size_t last = 0;
  for (std::size_t i = 0; i < stages.size(); ++i) {
    const std::size_t position = static_cast<std::size_t>(std::find(order.begin(), order.end(), stages[i]) - order.begin());
    if (i > 0 && position <= last) {
      throw Error(config.origin_or("stages", where) + ": stages must be in the order " + order_text + ", each at most once; got " +
                  format_value(config.value("stages")));
    }
    last = position;
  }
  // Names of face ids and regions: checked here so that a name no format keeps fails before the
  // meshing, not at the end of it.
  parse_id_names(config, "volume.face_names", where);
  parse_id_names(config, "volume.region_names", where);
  // A geometric mesh that this case remeshes gets the simplifier's higher shape floor unless the
  // config gives one (simplify.min_quality's description has the measurements).
  if (std::find(stages.begin(), stages.end(), "simplify") != stages.end() &&
      std::find(stages.begin(), stages.end(), "remesh") != stages.end() && !config.is_set("simplify.min_quality")) {
    config.set(*find_key("simplify", "min_quality"), kRemeshedGeometricMinQuality, false);
  }
  const std::string& name = config.get_string("name");
  if (!is_plain_name(name)) {
    throw Error(config.origin_or("name", where) + ": name '" + name + "' must be a plain folder name (" + kPlainNameRule + ")");
  }
  // Outputs stay in the case folder: a path out of it let two cases of a batch overwrite each
  // other's files, or a config write anywhere.
  // The format follows the extension: one no writer knows failed only after every stage had run.
  for (const char* key : {"surface_files", "volume_files"}) {
    const std::string qualified = std::string("output.") + key;
    const std::vector<std::string> supported =
        std::string_view(key) == "surface_files" ? supported_surface_extensions() : supported_volume_extensions();
    for (const std::string& file : config.get_string_list(qualified)) {
      if (!is_plain_name(file)) {
        throw Error(config.origin_or(qualified, where) + ": " + qualified + ": '" + file + "' must be a plain file name, written in the case folder (" +
                    kPlainNameRule + ")");
      }
      const std::string extension = lowercase_extension(file);
      if (std::find(supported.begin(), supported.end(), extension) == supported.end()) {
        std::string list;
        for (const std::string& known : supported) list += (list.empty() ? "" : ", ") + known;
        throw Error(config.origin_or(qualified, where) + ": " + qualified + ": '" + file + "' has no extension of a " +
                    (std::string_view(key) == "surface_files" ? "surface" : "volume") + " format anatomesh writes (" + list + ")");
      }
    }
  }
  if (config.has_value("output.openfoam_directory") && !is_plain_name(config.get_string("output.openfoam_directory"))) {
    throw Error(config.origin_or("output.openfoam_directory", where) + ": output.openfoam_directory: '" +
                config.get_string("output.openfoam_directory") + "' must be a plain folder name, written in the case folder (" +
                kPlainNameRule + ")");
  }
}

namespace {

// yaml-cpp keeps one of two equal keys of a map without a word: a config that gives `input` twice
// meshed the second file. Every map, at any depth, is checked; at the top, the cases are left to
// their own check (a key twice in one case fails that case, as any other error in its keys).
void reject_repeated_keys(const YAML::Node& node, const std::filesystem::path& source, bool top = false) {
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& entry : node) {
      if (entry.first.IsScalar() && !seen.insert(entry.first.Scalar()).second) {
        throw Error(location(source, entry.first) + ": key '" + entry.first.Scalar() + "' appears twice in the same map");
      }
      if (top && entry.first.IsScalar() && entry.first.Scalar() == "cases") continue;
      reject_repeated_keys(entry.second, source);
    }
  } else if (node.IsSequence()) {
    for (const auto& element : node) reject_repeated_keys(element, source);
  }
}

}  // namespace

Config parse_config_text(const std::string& text, const std::filesystem::path& source_name,
                         const std::filesystem::path& config_directory) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw Error(source_name.string() + ":" + std::to_string(error.mark.line + 1) + ": invalid YAML: " + error.msg);
  }
  if (root.IsNull()) throw Error(source_name.string() + ": the config is empty");
  if (!root.IsMap()) throw Error(location(source_name, root) + ": the config must be a map of keys");
  reject_repeated_keys(root, source_name, true);

  Config config;
  config.source = source_name;
  CaseConfig defaults = default_case();
  defaults.config_directory = config_directory;
  try {
    apply_map(defaults, root, "", source_name);
  } catch (const YAML::Exception& error) {
    throw Error(source_name.string() + ":" + std::to_string(error.mark.line + 1) + ": " + error.msg);
  }
  const YAML::Node cases = root["cases"];
  if (!cases) {
    finalize_case(defaults, source_name.string());
    config.cases.push_back(std::move(defaults));
    return config;
  }
  if (!cases.IsSequence() || cases.size() == 0) {
    throw Error(location(source_name, cases) + ": 'cases' must be a non-empty list of maps");
  }
  std::set<std::string> names;
  for (std::size_t index = 0; index < cases.size(); ++index) {
    const YAML::Node node = cases[index];
    const std::string where = location(source_name, node) + " (case " + std::to_string(index + 1) + ")";
    if (!node.IsMap()) throw Error(where + ": each case must be a map of keys");
    CaseConfig one = defaults;
    const std::string default_name = std::string("case_") + std::to_string(index + 1);
    if (!node["name"]) one.set(*find_key("", "name"), default_name, false);
    try {
      reject_repeated_keys(node, source_name);
      apply_map(one, node, "", source_name);
      finalize_case(one, where);
    } catch (const std::exception& error) {
      // Reported as this case's failure; the others run. Its name, when it has a usable one.
      const std::string message = dynamic_cast<const YAML::Exception*>(&error) != nullptr
                                      ? where + ": " + static_cast<const YAML::Exception&>(error).msg
                                      : std::string(error.what());
      one = defaults;
      std::string name = default_name;
      if (node["name"] && node["name"].IsScalar() && is_plain_name(node["name"].Scalar())) name = node["name"].Scalar();
      one.set(*find_key("", "name"), name, true);
      one.invalid = message;
    }
    if (!names.insert(one.get_string("name")).second) {
      throw Error(where + ": case name '" + one.get_string("name") + "' is used twice; outputs would collide");
    }
    config.cases.push_back(std::move(one));
  }
  return config;
}

Config load_config(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) throw Error(path.string() + ": config file not found");
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream text;
  text << stream.rdbuf();
  if (!stream && !stream.eof()) throw Error(path.string() + ": could not read the config file");
  return parse_config_text(text.str(), path, std::filesystem::absolute(path).parent_path());
}

Config demo_config(const std::filesystem::path& output_directory) {
  Config config;
  CaseConfig demo = default_case();
  demo.config_directory = std::filesystem::current_path();
  demo.set(*find_key("", "name"), std::string("bifurcation_aneurysm_demo"), true);
  demo.set(*find_key("phantom", "shape"), std::string("bifurcation_aneurysm"), true);
  demo.set(*find_key("", "output_directory"), output_directory.string(), true);
  // The whole chain of the method: surface, smoothing, geometric mesh, computational mesh, tetrahedra.
  demo.set(*find_key("", "stages"), std::vector<std::string>{"surface", "smooth", "simplify", "remesh", "volume"}, true);
  // The geometric mesh is the remesher's support here: a tighter normal cone keeps it closer to
  // the smoothed surface (the computational mesh's worst triangle 0.367 -> 0.415 on this phantom).
  demo.set(*find_key("simplify", "normal_angle_deg"), 20.0, true);
  demo.set(*find_key("output", "surface_files"), std::vector<std::string>{"surface.vtp", "surface.stl"}, true);
  finalize_case(demo, "built-in demo");
  config.cases.push_back(std::move(demo));
  return config;
}

}  // namespace anatomesh::pipeline
