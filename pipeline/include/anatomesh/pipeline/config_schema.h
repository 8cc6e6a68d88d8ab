// The one table of configuration keys: it drives YAML parsing, validation, the CLI flags,
// --help, the dump of the effective config and docs/config.md (vmtk's member tables, in C++).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace anatomesh::pipeline {

enum class ValueType { kBool, kInteger, kReal, kString, kPath, kEnum, kIntegerList, kRealList, kStringList };

// A parsed value; std::monostate means "not set and no default".
using Value = std::variant<std::monostate, bool, std::int64_t, double, std::string, std::vector<std::int64_t>,
                           std::vector<double>, std::vector<std::string>>;

struct KeyDescriptor {
  std::string_view section;    // "" for top-level keys, else the YAML map holding the key
  std::string_view name;       // snake_case; the CLI flag is --name with '-' for '_'
  ValueType type;
  std::string_view unit;       // "mm", "mm^3", "deg", "" ...
  Value default_value;         // monostate: no default
  double minimum;              // range of numbers (and of every list element)
  double maximum;
  std::vector<std::string_view> choices;  // enums, and the allowed elements of string lists
  std::string_view help;
  std::string_view flag;       // CLI flag when it differs from the key (e.g. "label" for labels)

  std::string qualified_name() const;  // "smooth.iterations"
  std::string cli_flag() const;        // "--iterations"
};

// Every key, in documentation order.
std::span<const KeyDescriptor> configuration_keys();
// The keys of one section ("" = top level).
std::vector<const KeyDescriptor*> section_keys(std::string_view section);
const KeyDescriptor* find_key(std::string_view section, std::string_view name);
// The sections, in order, with one line of help each.
struct SectionDescriptor {
  std::string_view name;
  std::string_view help;
};
std::span<const SectionDescriptor> configuration_sections();

std::string_view type_name(ValueType type);
std::string format_value(const Value& value);  // YAML-style text: 1.5, [1, 2], true, "text"
// Parses one scalar written as text (a YAML scalar or a CLI argument) for `key`; throws
// anatomesh::Error "<where>: <key>: expected ..., got '...'" including range and choice checks.
Value parse_scalar_text(const KeyDescriptor& key, const std::vector<std::string>& elements, const std::string& where);
// docs/config.md, generated from the table.
std::string configuration_markdown();

}  // namespace anatomesh::pipeline
