// Legacy VTK POLYDATA reading (.vtk, ASCII and BINARY, the classic cell lists and the 5.1 offsets
// and connectivity), without VTK. VTK's vtkPolyDataReader trusts the counts a file states: a
// truncated ASCII polygon list crashed it, a claimed 300 million points made it allocate
// gigabytes and crash, and a binary cell array cut short was dropped without a word, so every
// label read as 0. Here every count is checked against the bytes that are left before anything
// is allocated, and each failure names the file, the section and what is missing. The format is
// that of the "VTK File Formats" document (legacy section).
#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "formats.h"
#include "text_io.h"

namespace anatomesh::mesh_io_detail {
namespace {

// The bytes of one value of a legacy data type in a BINARY file (0: a type this reader refuses).
std::size_t type_size(std::string_view type) {
  static const std::map<std::string, std::size_t, std::less<>> sizes{
      {"unsigned_char", 1}, {"char", 1},  {"unsigned_short", 2}, {"short", 2},         {"unsigned_int", 4},
      {"int", 4},           {"float", 4}, {"unsigned_long", 8},  {"long", 8},          {"double", 8},
      {"vtktypeint64", 8},  {"vtktypeuint64", 8}};
  std::string lower(type);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const auto found = sizes.find(lower);
  return found == sizes.end() ? 0 : found->second;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

// A cursor over the whole file: words and lines for the keywords, numbers as text (ASCII) or as
// big-endian values (BINARY).
class LegacyReader {
 public:
  LegacyReader(std::string bytes, const std::filesystem::path& path) : bytes_(std::move(bytes)), path_(path) {}

  [[noreturn]] void fail(const std::string& message) const { mesh_io_detail::fail(path_, "legacy VTK: " + message); }

  bool at_end() {
    skip_space();
    return position_ >= bytes_.size();
  }
  std::string_view word() {
    skip_space();
    const std::size_t start = position_;
    while (position_ < bytes_.size() && !is_space(bytes_[position_])) ++position_;
    return std::string_view(bytes_).substr(start, position_ - start);
  }
  std::string_view peek_word() {
    const std::size_t saved = position_;
    const std::string_view next = word();
    position_ = saved;
    return next;
  }
  // The rest of the current line, without its end.
  std::string_view rest_of_line() {
    const std::size_t start = position_;
    while (position_ < bytes_.size() && bytes_[position_] != '\n') ++position_;
    std::string_view line = std::string_view(bytes_).substr(start, position_ - start);
    if (position_ < bytes_.size()) ++position_;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return line;
  }
  std::uint64_t count(std::string_view what) {
    const std::string_view token = word();
    std::uint64_t value = 0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (token.empty() || error != std::errc() || end != token.data() + token.size()) {
      fail(std::string(what) + ": expected a count, found '" + std::string(token.substr(0, 40)) + "'");
    }
    // Every counted item takes at least a byte: a larger count is a broken or hostile header
    // (and products of counts stay far from overflow).
    if (value > bytes_.size()) {
      fail(std::string(what) + ": a count of " + std::to_string(value) + " in a file of " + std::to_string(bytes_.size()) + " bytes");
    }
    return value;
  }

  // `count` values of `type` (as doubles), after checking that the file holds them.
  std::vector<double> values(std::uint64_t count, std::string_view type, bool binary, std::string_view what) {
    const std::size_t size = type_size(type);
    if (size == 0) fail(std::string(what) + ": unsupported data type '" + std::string(type) + "'");
    std::vector<double> out;
    if (binary) {
      // One line end after the keyword line, then the block.
      if (position_ > 0 && position_ < bytes_.size() && bytes_[position_ - 1] != '\n') rest_of_line();
      const std::uint64_t available = bytes_.size() - position_;
      if (count > available / size) {
        fail(std::string(what) + ": " + std::to_string(count) + " values of " + std::string(type) + " need " +
             std::to_string(count * size) + " bytes, but only " + std::to_string(available) + " are left");
      }
      out.resize(count);
      const char* data = bytes_.data() + position_;
      const bool is_float = type == "float", is_double = type == "double";
      const bool is_unsigned = type.rfind("unsigned", 0) == 0 || type == "vtktypeuint64";
      for (std::uint64_t i = 0; i < count; ++i) out[i] = big_endian_value(data + i * size, size, is_float, is_double, is_unsigned);
      position_ += count * size;
      return out;
    }
    // ASCII: each value takes at least two bytes (a digit and a separator).
    const std::uint64_t available = bytes_.size() - position_;
    if (count > available / 2 + 1) {
      fail(std::string(what) + ": " + std::to_string(count) + " values claimed, but only " + std::to_string(available) +
           " bytes are left (each value takes at least two)");
    }
    out.resize(count);
    for (std::uint64_t i = 0; i < count; ++i) {
      const std::string_view token = word();
      if (token.empty()) fail(std::string(what) + ": the file ends after " + std::to_string(i) + " of " + std::to_string(count) + " values");
      double value = 0.0;
      const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
      if (error != std::errc() || end != token.data() + token.size()) {
        fail(std::string(what) + ": value " + std::to_string(i) + " of " + std::to_string(count) + " is '" +
             std::string(token.substr(0, 40)) + "', not a number");
      }
      out[i] = value;
    }
    return out;
  }

  // Skips an optional METADATA block (VTK 8.2 on): text lines up to a blank line.
  void skip_metadata() {
    if (peek_word() != "METADATA") return;
    word();
    skip_metadata_body();
  }
  // The block after its METADATA keyword.
  void skip_metadata_body() {
    rest_of_line();
    while (position_ < bytes_.size()) {
      const std::string_view line = rest_of_line();
      if (line.find_first_not_of(" \t") == std::string_view::npos) return;
    }
  }

 private:
  void skip_space() {
    while (position_ < bytes_.size() && is_space(bytes_[position_])) ++position_;
  }
  static double big_endian_value(const char* data, std::size_t size, bool is_float, bool is_double, bool is_unsigned) {
    std::uint64_t raw = 0;
    for (std::size_t k = 0; k < size; ++k) raw = (raw << 8) | static_cast<unsigned char>(data[k]);
    if (is_float) return static_cast<double>(std::bit_cast<float>(static_cast<std::uint32_t>(raw)));
    if (is_double) return std::bit_cast<double>(raw);
    if (is_unsigned) return static_cast<double>(raw);
    const unsigned shift = static_cast<unsigned>(64 - 8 * size);  // sign-extend
    return static_cast<double>(static_cast<std::int64_t>(raw << shift) >> shift);
  }

  std::string bytes_;
  const std::filesystem::path& path_;
  std::size_t position_ = 0;
};

// One cell list (VERTICES, LINES, POLYGONS, TRIANGLE_STRIPS) as offsets into a connectivity array.
struct CellList {
  std::vector<std::uint64_t> offsets{0};
  std::vector<double> connectivity;
  std::size_t cell_count() const { return offsets.size() - 1; }
};

CellList read_cells(LegacyReader& reader, bool binary, const std::string& section) {
  const std::uint64_t first = reader.count(section), second = reader.count(section);
  reader.rest_of_line();
  CellList cells;
  if (reader.peek_word() == "OFFSETS") {
    // 5.1: "SECTION offset_count connectivity_size", then OFFSETS and CONNECTIVITY arrays.
    reader.word();
    const std::string offsets_type(reader.word());
    reader.rest_of_line();
    const std::vector<double> offsets = reader.values(first, offsets_type, binary, section + " OFFSETS");
    if (reader.word() != "CONNECTIVITY") reader.fail(section + ": CONNECTIVITY expected after OFFSETS");
    const std::string connectivity_type(reader.word());
    reader.rest_of_line();
    cells.connectivity = reader.values(second, connectivity_type, binary, section + " CONNECTIVITY");
    if (offsets.empty()) return cells;
    cells.offsets.clear();
    for (std::size_t i = 0; i < offsets.size(); ++i) {
      const double offset = offsets[i];
      if (!(offset >= 0.0 && offset <= static_cast<double>(second)) || (i > 0 && offset < offsets[i - 1]) || (i == 0 && offset != 0.0)) {
        reader.fail(section + ": offset " + std::to_string(i) + " (" + std::to_string(offset) + ") is out of order or past the " +
                    std::to_string(second) + " connectivity entries");
      }
      cells.offsets.push_back(static_cast<std::uint64_t>(offset));
    }
    if (cells.offsets.back() != second) reader.fail(section + ": the last offset is not the connectivity size " + std::to_string(second));
    return cells;
  }
  // Classic: "SECTION cell_count size", then per cell its point count and its point ids.
  const std::vector<double> list = reader.values(second, "int", binary, section);
  std::size_t at = 0;
  for (std::uint64_t cell = 0; cell < first; ++cell) {
    if (at >= list.size()) reader.fail(section + ": the list ends at cell " + std::to_string(cell) + " of " + std::to_string(first));
    const double size = list[at++];
    if (!(size >= 0.0) || size > static_cast<double>(list.size() - at)) {
      reader.fail(section + ": cell " + std::to_string(cell) + " claims " + std::to_string(static_cast<long long>(size)) +
                  " points, more than the list holds");
    }
    cells.connectivity.insert(cells.connectivity.end(), list.begin() + static_cast<std::ptrdiff_t>(at),
                              list.begin() + static_cast<std::ptrdiff_t>(at + static_cast<std::size_t>(size)));
    at += static_cast<std::size_t>(size);
    cells.offsets.push_back(cells.connectivity.size());
  }
  if (at != list.size()) reader.fail(section + ": " + std::to_string(list.size() - at) + " values left after the last cell");
  return cells;
}

// A FIELD block after its keyword: its arrays, each read and checked; with `kept`, those of one
// component and `count` tuples are kept by name.
void read_field(LegacyReader& reader, bool binary, std::uint64_t count, const std::string& where,
                std::map<std::string, std::vector<double>>* kept) {
  reader.word();  // the field's name
  const std::uint64_t arrays = reader.count(where);
  reader.rest_of_line();
  for (std::uint64_t a = 0; a < arrays; ++a) {
    const std::string name(reader.word());
    const std::uint64_t components = reader.count(where + " " + name), tuples = reader.count(where + " " + name);
    const std::string type(reader.word());
    reader.rest_of_line();
    if (components == 0 || components > 9) reader.fail(where + " " + name + ": " + std::to_string(components) + " components");
    std::vector<double> values = reader.values(components * tuples, type, binary, where + " " + name);
    reader.skip_metadata();
    if (kept != nullptr && components == 1 && tuples == count) (*kept)[name] = std::move(values);
  }
}

// The attributes of POINT_DATA or CELL_DATA with `count` tuples: each array read (and checked)
// and kept by name when it has one component.
void read_attributes(LegacyReader& reader, bool binary, std::uint64_t count, const std::string& section,
                     std::map<std::string, std::vector<double>>* kept) {
  while (!reader.at_end()) {
    const std::string keyword(reader.peek_word());
    if (keyword == "POINT_DATA" || keyword == "CELL_DATA") return;
    reader.word();
    const std::string where = section + " " + keyword;
    if (keyword == "SCALARS") {
      const std::string name(reader.word()), type(reader.word());
      const std::string_view components_text = reader.rest_of_line();
      std::uint64_t components = 1;
      if (const auto digits = components_text.find_first_not_of(" \t"); digits != std::string_view::npos) {
        std::from_chars(components_text.data() + digits, components_text.data() + components_text.size(), components);
      }
      if (components < 1 || components > 4) reader.fail(where + " " + name + ": " + std::to_string(components) + " components");
      if (reader.peek_word() == "LOOKUP_TABLE") {
        reader.word();
        reader.rest_of_line();
      }
      std::vector<double> values = reader.values(count * components, type, binary, where + " " + name);
      if (kept != nullptr && components == 1) (*kept)[name] = std::move(values);
    } else if (keyword == "LOOKUP_TABLE") {
      const std::string name(reader.word());
      const std::uint64_t size = reader.count(where);
      reader.rest_of_line();
      reader.values(4 * size, binary ? "unsigned_char" : "float", binary, where + " " + name);
    } else if (keyword == "COLOR_SCALARS") {
      const std::string name(reader.word());
      const std::uint64_t components = reader.count(where);
      reader.rest_of_line();
      reader.values(count * components, binary ? "unsigned_char" : "float", binary, where + " " + name);
    } else if (keyword == "VECTORS" || keyword == "NORMALS" || keyword == "TENSORS") {
      const std::string name(reader.word()), type(reader.word());
      reader.rest_of_line();
      reader.values(count * (keyword == "TENSORS" ? 9 : 3), type, binary, where + " " + name);
    } else if (keyword == "TEXTURE_COORDINATES") {
      const std::string name(reader.word());
      const std::uint64_t dimension = reader.count(where);
      const std::string type(reader.word());
      reader.rest_of_line();
      reader.values(count * dimension, type, binary, where + " " + name);
    } else if (keyword == "FIELD") {
      read_field(reader, binary, count, where, kept);
      continue;
    } else {
      reader.fail(section + ": unknown attribute '" + keyword.substr(0, 40) + "'");
    }
    reader.skip_metadata();
  }
}

std::uint32_t point_index(LegacyReader& reader, double id, std::size_t point_count, const std::string& what) {
  if (!(id >= 0.0 && id < static_cast<double>(point_count)) || id != std::floor(id)) {
    reader.fail(what + " refers to point " + std::to_string(static_cast<long long>(id)) + ", but there are " +
                std::to_string(point_count) + " points");
  }
  return static_cast<std::uint32_t>(id);
}

}  // namespace

TriangleSoup read_legacy_vtk_polydata(const std::filesystem::path& path, const std::string& label_array) {
  LegacyReader reader(read_whole_file(path), path);
  const std::string_view version = reader.rest_of_line();
  if (version.rfind("# vtk DataFile", 0) != 0) reader.fail("no '# vtk DataFile' line");
  reader.rest_of_line();  // the title
  const std::string encoding(reader.word());
  if (encoding != "ASCII" && encoding != "BINARY") reader.fail("the third line must say ASCII or BINARY, not '" + encoding.substr(0, 40) + "'");
  const bool binary = encoding == "BINARY";
  if (reader.word() != "DATASET") reader.fail("DATASET expected after " + encoding);
  const std::string dataset(reader.word());
  if (dataset != "POLYDATA") reader.fail("the dataset is " + dataset.substr(0, 40) + ", not POLYDATA");
  reader.rest_of_line();

  TriangleSoup soup;
  std::map<std::string, CellList> cell_lists;
  std::map<std::string, std::vector<double>> cell_arrays;
  std::optional<std::uint64_t> cell_data_count;
  while (!reader.at_end()) {
    const std::string keyword(reader.word());
    if (keyword == "POINTS") {
      const std::uint64_t count = reader.count("POINTS");
      const std::string type(reader.word());
      reader.rest_of_line();
      const std::vector<double> values = reader.values(3 * count, type, binary, "POINTS");
      soup.positions.resize(count);
      for (std::uint64_t i = 0; i < count; ++i) {
        soup.positions[i] = {values[3 * i], values[3 * i + 1], values[3 * i + 2]};
        if (!std::isfinite(values[3 * i] + values[3 * i + 1] + values[3 * i + 2])) {
          reader.fail("point " + std::to_string(i) + " has a non-finite coordinate");
        }
      }
      reader.skip_metadata();
    } else if (keyword == "VERTICES" || keyword == "LINES" || keyword == "POLYGONS" || keyword == "TRIANGLE_STRIPS") {
      if (cell_lists.contains(keyword)) reader.fail(keyword + " appears twice");
      cell_lists[keyword] = read_cells(reader, binary, keyword);
    } else if (keyword == "POINT_DATA") {
      const std::uint64_t count = reader.count("POINT_DATA");
      reader.rest_of_line();
      read_attributes(reader, binary, count, "POINT_DATA", nullptr);
    } else if (keyword == "CELL_DATA") {
      cell_data_count = reader.count("CELL_DATA");
      reader.rest_of_line();
      read_attributes(reader, binary, *cell_data_count, "CELL_DATA", &cell_arrays);
    } else if (keyword == "METADATA") {
      reader.skip_metadata_body();
    } else if (keyword == "FIELD") {
      // Field data of the whole dataset (a time value, say): read past, nothing is kept.
      read_field(reader, binary, 0, "FIELD", nullptr);
    } else {
      reader.fail("unknown section '" + keyword.substr(0, 40) + "'");
    }
  }

  // Cell ids run over vertices, lines, polygons and strips, in that order.
  std::uint64_t cells_before_polygons = 0, total_cells = 0;
  for (const char* name : {"VERTICES", "LINES"}) {
    if (const auto found = cell_lists.find(name); found != cell_lists.end()) cells_before_polygons += found->second.cell_count();
  }
  total_cells = cells_before_polygons;
  for (const char* name : {"POLYGONS", "TRIANGLE_STRIPS"}) {
    if (const auto found = cell_lists.find(name); found != cell_lists.end()) total_cells += found->second.cell_count();
  }
  const std::vector<double>* labels = nullptr;
  std::string label_name;
  if (!label_array.empty()) {
    const auto found = cell_arrays.find(label_array);
    if (found == cell_arrays.end()) {
      std::string present;
      for (const auto& [name, values] : cell_arrays) present += (present.empty() ? "" : ", ") + name;
      reader.fail("no numeric cell array '" + label_array + "' (cell arrays: " + (present.empty() ? "none" : present) + ")");
    }
    labels = &found->second;
    label_name = label_array;
  } else {
    for (const char* name : {"ModelFaceID", "CellEntityIds", "label", "labels", "RegionId"}) {
      if (const auto found = cell_arrays.find(name); found != cell_arrays.end()) {
        labels = &found->second;
        label_name = name;
        break;
      }
    }
  }
  if (labels != nullptr && labels->size() != total_cells) {
    reader.fail("cell array '" + label_name + "' has " + std::to_string(labels->size()) + " values for " + std::to_string(total_cells) +
                " cells");
  }
  const auto label_of = [&](std::uint64_t cell) {
    return labels != nullptr ? static_cast<std::int32_t>(std::lround((*labels)[cell])) : std::int32_t{0};
  };
  std::uint64_t cell = cells_before_polygons;
  if (const auto found = cell_lists.find("POLYGONS"); found != cell_lists.end()) {
    const CellList& polygons = found->second;
    for (std::size_t p = 0; p < polygons.cell_count(); ++p, ++cell) {
      const std::uint64_t begin = polygons.offsets[p], end = polygons.offsets[p + 1];
      const std::string what = "polygon " + std::to_string(p);
      if (end - begin < 3) reader.fail(what + " has " + std::to_string(end - begin) + " points");
      const std::uint32_t first = point_index(reader, polygons.connectivity[begin], soup.positions.size(), what);
      for (std::uint64_t k = begin + 1; k + 1 < end; ++k) {
        soup.triangles.push_back({first, point_index(reader, polygons.connectivity[k], soup.positions.size(), what),
                                  point_index(reader, polygons.connectivity[k + 1], soup.positions.size(), what)});
        soup.labels.push_back(label_of(cell));
      }
    }
  }
  if (const auto found = cell_lists.find("TRIANGLE_STRIPS"); found != cell_lists.end()) {
    const CellList& strips = found->second;
    for (std::size_t s = 0; s < strips.cell_count(); ++s, ++cell) {
      const std::string what = "triangle strip " + std::to_string(s);
      for (std::uint64_t k = strips.offsets[s]; k + 2 < strips.offsets[s + 1]; ++k) {
        const std::uint32_t a = point_index(reader, strips.connectivity[k], soup.positions.size(), what);
        const std::uint32_t b = point_index(reader, strips.connectivity[k + 1], soup.positions.size(), what);
        const std::uint32_t c = point_index(reader, strips.connectivity[k + 2], soup.positions.size(), what);
        // Every other triangle of a strip is listed clockwise: swap to keep one orientation.
        soup.triangles.push_back((k - strips.offsets[s]) % 2 == 0 ? TriangleVertices{a, b, c} : TriangleVertices{b, a, c});
        soup.labels.push_back(label_of(cell));
      }
    }
  }
  if (soup.triangles.empty()) reader.fail("no POLYGONS or TRIANGLE_STRIPS with a triangle");
  return soup;
}

}  // namespace anatomesh::mesh_io_detail
