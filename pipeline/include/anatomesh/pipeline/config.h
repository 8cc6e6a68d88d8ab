// A run's configuration: one or more cases, each a full set of values for the keys of the table.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "anatomesh/pipeline/config_schema.h"

namespace anatomesh::pipeline {

// The values of one case, keyed by qualified name ("smooth.iterations"); every key of the
// table is present after load (defaults filled in), or monostate when unset without default.
class CaseConfig {
 public:
  const Value& value(std::string_view qualified_name) const;
  bool is_set(std::string_view qualified_name) const;  // given explicitly (not a default)
  // `origin`: where the value was given ("file:line"), for the messages of the rules that
  // compare keys; empty for defaults, flags and values set by the program.
  void set(const KeyDescriptor& key, Value value, bool explicitly, std::string origin = {});
  // Where a key was given, or `fallback` when it was not given in a file.
  std::string origin_or(std::string_view qualified_name, const std::string& fallback) const;

  bool get_bool(std::string_view name) const;
  std::int64_t get_integer(std::string_view name) const;
  double get_real(std::string_view name) const;
  const std::string& get_string(std::string_view name) const;
  std::vector<std::int64_t> get_integer_list(std::string_view name) const;
  std::vector<double> get_real_list(std::string_view name) const;
  std::vector<std::string> get_string_list(std::string_view name) const;
  bool has_value(std::string_view name) const;

  // The effective configuration: every key with its value, nested by section.
  nlohmann::json to_json() const;
  std::string to_yaml() const;

  std::filesystem::path config_directory;  // relative paths in the config are relative to this
  // Set when this case of a batch has invalid keys of its own: the message (file, line, key). Such
  // a case is reported failed and not run; the other cases run (a batch goes on past a failing
  // case). Errors in the top-level keys, which every case shares, still fail the whole config.
  std::string invalid;

 private:
  std::map<std::string, Value, std::less<>> values_;
  std::map<std::string, bool, std::less<>> explicit_;
  std::map<std::string, std::string, std::less<>> origins_;
};

struct Config {
  std::filesystem::path source;     // the YAML file, or empty for the built-in demo
  std::vector<CaseConfig> cases;
};

// Reads and validates a YAML config. Unknown keys, wrong types, out-of-range values, a missing
// input and conflicting keys are errors naming the file, line and key.
Config load_config(const std::filesystem::path& path);
Config parse_config_text(const std::string& text, const std::filesystem::path& source_name,
                         const std::filesystem::path& config_directory);
// The built-in demo: the bifurcation-with-aneurysm phantom, end to end.
Config demo_config(const std::filesystem::path& output_directory);
// Fills defaults and checks cross-key rules (input xor phantom, labels xor threshold, ...).
void finalize_case(CaseConfig& config, const std::string& where);
// The ID=NAME entries of `key` (volume.face_names, volume.region_names) as a map. A name is a word
// that every format we write keeps as it is: letters, digits and punctuation other than quotes,
// braces, parentheses, ';', '/' and '\\' (OpenFOAM's words; Gmsh's quoted names end at a quote or
// a line break), at most 128 characters; each id and each name once. Throws Error naming the
// key's file and line, or `where` when it came from the command line.
std::map<std::int32_t, std::string> parse_id_names(const CaseConfig& config, const std::string& key, const std::string& where = "");
// A case with every key at its default (for one-shot subcommands to fill from flags).
CaseConfig default_case();

// A file name's extension in lower case with its dot (".stl"; ".nii.gz" whole), "" when none: how
// the config and the runner tell formats apart.
std::string lowercase_extension(const std::filesystem::path& path);

}  // namespace anatomesh::pipeline
