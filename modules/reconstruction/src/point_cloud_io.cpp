// Readers for scanner point sets (PLY, XYZ, PTS, OFF) and writers for XYZ and PLY; plain C++.
#include "anatomesh/reconstruction/point_cloud.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string_view>

#include "anatomesh/core/error.h"
#include "anatomesh/mesh_io/atomic_file.h"

namespace anatomesh {
namespace {

std::string lowercase_extension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

std::string read_whole_file(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw Error(path.string() + ": cannot open the point cloud file");
  std::ostringstream content;
  content << stream.rdbuf();
  return content.str();
}

// Splits a text line into fields separated by blanks, tabs or commas (CSV-style XYZ files).
std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  auto is_separator = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; };
  while (i < line.size()) {
    while (i < line.size() && is_separator(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_separator(line[i])) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

bool parse_double(std::string_view text, double& value) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  return result.ec == std::errc() && result.ptr == text.data() + text.size();
}

// Iterates the lines of a text, numbering them from 1.
class LineReader {
 public:
  explicit LineReader(std::string_view text, std::size_t first_line = 1) : text_(text), line_number_(first_line - 1) {}
  bool next(std::string_view& line) {
    if (position_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', position_);
    line = text_.substr(position_, end == std::string_view::npos ? std::string_view::npos : end - position_);
    position_ = end == std::string_view::npos ? text_.size() : end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++line_number_;
    return true;
  }
  std::size_t line_number() const { return line_number_; }
  std::size_t offset() const { return position_; }

 private:
  std::string_view text_;
  std::size_t position_ = 0;
  std::size_t line_number_ = 0;
};

bool is_skippable(std::string_view line) {
  const auto fields = split_fields(line);
  return fields.empty() || fields.front().front() == '#';
}

std::string where(const std::filesystem::path& path, std::size_t line) { return path.string() + ":" + std::to_string(line); }

// Reads the numbers of one record; throws naming file:line on a field that is not a number.
std::vector<double> parse_numbers(const std::vector<std::string_view>& fields, const std::filesystem::path& path, std::size_t line) {
  std::vector<double> values(fields.size());
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (!parse_double(fields[i], values[i])) {
      throw Error(where(path, line) + ": field " + std::to_string(i + 1) + " '" + std::string(fields[i]) + "' is not a number");
    }
  }
  return values;
}

// ----- XYZ ---------------------------------------------------------------------------------
PointCloud read_xyz(const std::filesystem::path& path, const std::string& text) {
  PointCloud cloud;
  cloud.source = path.string();
  LineReader lines(text);
  std::string_view line;
  std::size_t columns = 0;
  std::size_t first_line = 0;
  while (lines.next(line)) {
    if (is_skippable(line)) continue;
    const auto fields = split_fields(line);
    if (fields.size() != 3 && fields.size() != 6) {
      throw Error(where(path, lines.line_number()) + ": expected 'x y z' or 'x y z nx ny nz', got " +
                  std::to_string(fields.size()) + " fields");
    }
    if (columns == 0) {
      columns = fields.size();
      first_line = lines.line_number();
    } else if (fields.size() != columns) {
      throw Error(where(path, lines.line_number()) + ": " + std::to_string(fields.size()) + " fields, but line " +
                  std::to_string(first_line) + " has " + std::to_string(columns));
    }
    const std::vector<double> values = parse_numbers(fields, path, lines.line_number());
    cloud.positions.push_back({values[0], values[1], values[2]});
    if (columns == 6) cloud.normals.push_back({values[3], values[4], values[5]});
  }
  return cloud;
}

// ----- PTS ---------------------------------------------------------------------------------
PointCloud read_pts(const std::filesystem::path& path, const std::string& text) {
  PointCloud cloud;
  cloud.source = path.string();
  LineReader lines(text);
  std::string_view line;
  bool first = true;
  long long declared = -1;
  while (lines.next(line)) {
    if (is_skippable(line)) continue;
    const auto fields = split_fields(line);
    if (first && fields.size() == 1) {
      // The Leica-style count line.
      const auto result = std::from_chars(fields[0].data(), fields[0].data() + fields[0].size(), declared);
      if (result.ec != std::errc() || result.ptr != fields[0].data() + fields[0].size() || declared < 0) {
        throw Error(where(path, lines.line_number()) + ": expected the point count, got '" + std::string(fields[0]) + "'");
      }
      first = false;
      continue;
    }
    first = false;
    if (fields.size() < 3) {
      throw Error(where(path, lines.line_number()) + ": expected 'x y z [extra values]', got " + std::to_string(fields.size()) + " fields");
    }
    const std::vector<double> values = parse_numbers({fields.begin(), fields.begin() + 3}, path, lines.line_number());
    cloud.positions.push_back({values[0], values[1], values[2]});
  }
  if (declared >= 0 && static_cast<std::size_t>(declared) != cloud.positions.size()) {
    throw Error(path.string() + ": the header declares " + std::to_string(declared) + " points, but the file holds " +
                std::to_string(cloud.positions.size()));
  }
  return cloud;
}

// ----- OFF ---------------------------------------------------------------------------------
// A whitespace token stream over the text that skips '#' comments and knows its line.
class TokenReader {
 public:
  TokenReader(std::string_view text, const std::filesystem::path& path) : text_(text), path_(path) {}
  bool next(std::string_view& token) {
    while (position_ < text_.size()) {
      const char c = text_[position_];
      if (c == '\n') {
        ++line_;
        ++position_;
      } else if (c == ' ' || c == '\t' || c == '\r') {
        ++position_;
      } else if (c == '#') {
        while (position_ < text_.size() && text_[position_] != '\n') ++position_;
      } else {
        const std::size_t start = position_;
        while (position_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[position_]))) ++position_;
        token = text_.substr(start, position_ - start);
        token_line_ = line_;
        return true;
      }
    }
    return false;
  }
  double number(const char* what) {
    std::string_view token;
    if (!next(token)) throw Error(where(path_, token_line_) + ": the file ends where " + what + " was expected");
    double value = 0.0;
    if (!parse_double(token, value)) throw Error(where(path_, line_) + ": " + what + " '" + std::string(token) + "' is not a number");
    return value;
  }
  long long count(const char* what) {
    std::string_view token;
    if (!next(token)) throw Error(where(path_, token_line_) + ": the file ends where " + what + " was expected");
    long long value = 0;
    const auto result = std::from_chars(token.data(), token.data() + token.size(), value);
    if (result.ec != std::errc() || result.ptr != token.data() + token.size() || value < 0) {
      throw Error(where(path_, line_) + ": " + what + " '" + std::string(token) + "' is not a count");
    }
    return value;
  }
  std::size_t line() const { return line_; }
  // Per-vertex extra values (colours) are allowed by OFF; they end at the line's end.
  void skip_rest_of_line() {
    while (position_ < text_.size() && text_[position_] != '\n') ++position_;
  }

 private:
  std::string_view text_;
  const std::filesystem::path& path_;
  std::size_t position_ = 0;
  std::size_t line_ = 1;
  std::size_t token_line_ = 1;  // line of the last token read: where a truncated file ends
};

struct OffHeader {
  bool normals = false;
  long long vertices = 0;
  long long faces = 0;
};

OffHeader read_off_header(TokenReader& tokens, const std::filesystem::path& path) {
  std::string_view keyword;
  if (!tokens.next(keyword) || keyword.find("OFF") == std::string_view::npos || keyword.substr(keyword.size() - 3) != "OFF") {
    throw Error(path.string() + ":1: not an OFF file (expected OFF, NOFF or COFF)");
  }
  OffHeader header;
  header.normals = keyword.find('N') != std::string_view::npos;
  // 4OFF and nOFF change the number of coordinates per vertex; ST (texture) and C (colour)
  // values come after the position and normal and are skipped with the rest of the line.
  if (keyword.find('4') != std::string_view::npos || keyword.find('n') != std::string_view::npos) {
    throw Error(path.string() + ":1: OFF variant '" + std::string(keyword) + "' is not supported (only 3D vertices are)");
  }
  header.vertices = tokens.count("the vertex count");
  header.faces = tokens.count("the face count");
  tokens.count("the edge count");
  return header;
}

PointCloud read_off(const std::filesystem::path& path, const std::string& text) {
  PointCloud cloud;
  cloud.source = path.string();
  TokenReader tokens(text, path);
  const OffHeader header = read_off_header(tokens, path);
  cloud.positions.reserve(static_cast<std::size_t>(header.vertices));
  for (long long i = 0; i < header.vertices; ++i) {
    Vector3 p;
    p.x = tokens.number("a vertex x");
    const std::size_t line = tokens.line();
    p.y = tokens.number("a vertex y");
    p.z = tokens.number("a vertex z");
    if (tokens.line() != line) throw Error(where(path, tokens.line()) + ": vertex " + std::to_string(i) + " is split over lines");
    cloud.positions.push_back(p);
    if (header.normals) {
      Vector3 n;
      n.x = tokens.number("a normal x");
      n.y = tokens.number("a normal y");
      n.z = tokens.number("a normal z");
      cloud.normals.push_back(n);
    }
    tokens.skip_rest_of_line();  // colours, texture coordinates
  }
  return cloud;
}

// ----- PLY ---------------------------------------------------------------------------------
enum class PlyFormat { kAscii, kBinaryLittle, kBinaryBig };

struct PlyProperty {
  std::string name;
  std::string type;        // scalar type, or the item type of a list
  std::string count_type;  // non-empty for a list
};
struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
};
struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  std::size_t data_offset = 0;  // first byte after end_header's line
  std::size_t data_line = 0;    // its line number (ascii)
};

int ply_type_size(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "int32" || type == "uint32" || type == "float" || type == "float32") return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

PlyHeader read_ply_header(const std::filesystem::path& path, std::string_view text) {
  LineReader lines(text);
  std::string_view line;
  if (!lines.next(line) || line != "ply") throw Error(path.string() + ":1: not a PLY file (the first line is not 'ply')");
  PlyHeader header;
  bool have_format = false;
  while (true) {
    if (!lines.next(line)) throw Error(path.string() + ": the PLY header has no end_header line");
    const auto fields = split_fields(line);
    const std::string place = where(path, lines.line_number());
    if (fields.empty() || fields[0] == "comment" || fields[0] == "obj_info") continue;
    if (fields[0] == "end_header") break;
    if (fields[0] == "format") {
      if (fields.size() < 2) throw Error(place + ": format line without a format");
      if (fields[1] == "ascii") header.format = PlyFormat::kAscii;
      else if (fields[1] == "binary_little_endian") header.format = PlyFormat::kBinaryLittle;
      else if (fields[1] == "binary_big_endian") header.format = PlyFormat::kBinaryBig;
      else throw Error(place + ": unknown PLY format '" + std::string(fields[1]) + "'");
      have_format = true;
    } else if (fields[0] == "element") {
      if (fields.size() != 3) throw Error(place + ": expected 'element NAME COUNT'");
      PlyElement element;
      element.name = std::string(fields[1]);
      const auto result = std::from_chars(fields[2].data(), fields[2].data() + fields[2].size(), element.count);
      if (result.ec != std::errc() || element.count < 0) throw Error(place + ": element count '" + std::string(fields[2]) + "' is not a count");
      header.elements.push_back(element);
    } else if (fields[0] == "property") {
      if (header.elements.empty()) throw Error(place + ": property before any element");
      PlyProperty property;
      if (fields.size() == 5 && fields[1] == "list") {
        property.count_type = std::string(fields[2]);
        property.type = std::string(fields[3]);
        property.name = std::string(fields[4]);
        if (ply_type_size(property.count_type) == 0) throw Error(place + ": unknown PLY type '" + property.count_type + "'");
      } else if (fields.size() == 3) {
        property.type = std::string(fields[1]);
        property.name = std::string(fields[2]);
      } else {
        throw Error(place + ": expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
      }
      if (ply_type_size(property.type) == 0) throw Error(place + ": unknown PLY type '" + property.type + "'");
      header.elements.back().properties.push_back(property);
    } else {
      throw Error(place + ": unexpected PLY header line '" + std::string(line) + "'");
    }
  }
  if (!have_format) throw Error(path.string() + ": the PLY header has no format line");
  header.data_offset = lines.offset();
  header.data_line = lines.line_number() + 1;
  return header;
}

// Reads binary scalars of any PLY type from a byte buffer, in the file's byte order.
class BinaryReader {
 public:
  BinaryReader(std::string_view bytes, bool big_endian, const std::filesystem::path& path)
      : bytes_(bytes), swap_(big_endian != (std::endian::native == std::endian::big)), path_(path) {}
  double scalar(const std::string& type, const std::string& element, long long index) {
    const int size = ply_type_size(type);
    if (position_ + static_cast<std::size_t>(size) > bytes_.size()) {
      throw Error(path_.string() + ": the file ends inside " + element + " " + std::to_string(index) + " (truncated binary PLY)");
    }
    unsigned char raw[8];
    std::memcpy(raw, bytes_.data() + position_, static_cast<std::size_t>(size));
    position_ += static_cast<std::size_t>(size);
    if (swap_) std::reverse(raw, raw + size);
    auto as = [&raw]<class T>(T) {
      T value;
      std::memcpy(&value, raw, sizeof(T));
      return static_cast<double>(value);
    };
    if (type == "char" || type == "int8") return as(std::int8_t{});
    if (type == "uchar" || type == "uint8") return as(std::uint8_t{});
    if (type == "short" || type == "int16") return as(std::int16_t{});
    if (type == "ushort" || type == "uint16") return as(std::uint16_t{});
    if (type == "int" || type == "int32") return as(std::int32_t{});
    if (type == "uint" || type == "uint32") return as(std::uint32_t{});
    if (type == "float" || type == "float32") return as(float{});
    return as(double{});
  }

 private:
  std::string_view bytes_;
  std::size_t position_ = 0;
  bool swap_;
  const std::filesystem::path& path_;
};

PointCloud read_ply(const std::filesystem::path& path, const std::string& text) {
  const PlyHeader header = read_ply_header(path, text);
  PointCloud cloud;
  cloud.source = path.string();
  const auto vertex_element = std::find_if(header.elements.begin(), header.elements.end(),
                                           [](const PlyElement& e) { return e.name == "vertex"; });
  if (vertex_element == header.elements.end()) throw Error(path.string() + ": the PLY header declares no vertex element");
  int coordinate[3] = {-1, -1, -1};
  int normal[3] = {-1, -1, -1};
  for (std::size_t i = 0; i < vertex_element->properties.size(); ++i) {
    const PlyProperty& property = vertex_element->properties[i];
    static const char* kCoordinates[3] = {"x", "y", "z"};
    static const char* kNormals[3] = {"nx", "ny", "nz"};
    for (int axis = 0; axis < 3; ++axis) {
      if (property.name == kCoordinates[axis] || property.name == kNormals[axis]) {
        if (!property.count_type.empty()) throw Error(path.string() + ": vertex property '" + property.name + "' is a list");
        (property.name == kCoordinates[axis] ? coordinate : normal)[axis] = static_cast<int>(i);
      }
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (coordinate[axis] < 0) throw Error(path.string() + ": the vertex element has no property '" + std::string(1, "xyz"[axis]) + "'");
  }
  const bool with_normals = normal[0] >= 0 && normal[1] >= 0 && normal[2] >= 0;
  cloud.positions.reserve(static_cast<std::size_t>(vertex_element->count));
  if (with_normals) cloud.normals.reserve(static_cast<std::size_t>(vertex_element->count));
  std::vector<double> values;

  if (header.format == PlyFormat::kAscii) {
    LineReader lines(std::string_view(text).substr(header.data_offset), header.data_line);
    std::string_view line;
    for (const PlyElement& element : header.elements) {
      const bool is_vertex = &element == &*vertex_element;
      for (long long index = 0; index < element.count; ++index) {
        do {
          if (!lines.next(line)) {
            throw Error(path.string() + ": the file ends at " + element.name + " " + std::to_string(index) + " of " +
                        std::to_string(element.count));
          }
        } while (split_fields(line).empty());
        if (!is_vertex) continue;  // every element record is one line in ASCII PLY
        const auto fields = split_fields(line);
        if (fields.size() < element.properties.size()) {
          throw Error(where(path, lines.line_number()) + ": vertex " + std::to_string(index) + " has " + std::to_string(fields.size()) +
                      " values, the header declares " + std::to_string(element.properties.size()));
        }
        values = parse_numbers(fields, path, lines.line_number());
        cloud.positions.push_back({values[coordinate[0]], values[coordinate[1]], values[coordinate[2]]});
        if (with_normals) cloud.normals.push_back({values[normal[0]], values[normal[1]], values[normal[2]]});
      }
      if (is_vertex) break;  // nothing after the vertices is needed
    }
    return cloud;
  }

  BinaryReader reader(std::string_view(text).substr(header.data_offset), header.format == PlyFormat::kBinaryBig, path);
  for (const PlyElement& element : header.elements) {
    const bool is_vertex = &element == &*vertex_element;
    values.assign(element.properties.size(), 0.0);
    for (long long index = 0; index < element.count; ++index) {
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& property = element.properties[p];
        if (property.count_type.empty()) {
          values[p] = reader.scalar(property.type, element.name, index);
        } else {
          const double count = reader.scalar(property.count_type, element.name, index);
          if (count < 0) throw Error(path.string() + ": " + element.name + " " + std::to_string(index) + " has a negative list length");
          for (long long item = 0; item < static_cast<long long>(count); ++item) reader.scalar(property.type, element.name, index);
        }
      }
      if (!is_vertex) continue;
      cloud.positions.push_back({values[coordinate[0]], values[coordinate[1]], values[coordinate[2]]});
      if (with_normals) cloud.normals.push_back({values[normal[0]], values[normal[1]], values[normal[2]]});
    }
    if (is_vertex) break;
  }
  return cloud;
}

void write_xyz(const PointCloud& cloud, const std::filesystem::path& temporary) {
  std::ofstream stream(temporary);
  stream << std::setprecision(17);
  for (std::size_t i = 0; i < cloud.positions.size(); ++i) {
    const Vector3& p = cloud.positions[i];
    stream << p.x << ' ' << p.y << ' ' << p.z;
    if (cloud.has_normals()) stream << ' ' << cloud.normals[i].x << ' ' << cloud.normals[i].y << ' ' << cloud.normals[i].z;
    stream << '\n';
  }
  if (!stream) throw Error(temporary.string() + ": could not write");
}

void write_ply(const PointCloud& cloud, const std::filesystem::path& temporary) {
  std::ofstream stream(temporary, std::ios::binary);
  stream << "ply\nformat binary_little_endian 1.0\ncomment written by anatomesh\nelement vertex " << cloud.positions.size()
         << "\nproperty double x\nproperty double y\nproperty double z\n";
  if (cloud.has_normals()) stream << "property double nx\nproperty double ny\nproperty double nz\n";
  stream << "element face 0\nproperty list uchar int vertex_indices\nend_header\n";
  auto put = [&stream](double value) {
    if constexpr (std::endian::native == std::endian::big) {
      unsigned char raw[8];
      std::memcpy(raw, &value, 8);
      std::reverse(raw, raw + 8);
      stream.write(reinterpret_cast<const char*>(raw), 8);
    } else {
      stream.write(reinterpret_cast<const char*>(&value), 8);
    }
  };
  for (std::size_t i = 0; i < cloud.positions.size(); ++i) {
    for (int axis = 0; axis < 3; ++axis) put(cloud.positions[i][axis]);
    if (cloud.has_normals()) {
      for (int axis = 0; axis < 3; ++axis) put(cloud.normals[i][axis]);
    }
  }
  if (!stream) throw Error(temporary.string() + ": could not write");
}

}  // namespace

PointCloud read_point_cloud(const std::filesystem::path& path) {
  return naming_the_file_when_memory_runs_out(path.string(), [&] {
    const std::string extension = lowercase_extension(path);
    if (extension != ".ply" && extension != ".xyz" && extension != ".pts" && extension != ".off") {
      throw Error(path.string() + ": unknown point cloud extension '" + extension + "' (use .ply, .xyz, .pts or .off)");
    }
    if (!std::filesystem::is_regular_file(path)) throw Error(path.string() + ": point cloud file not found");
    const std::string text = read_whole_file(path);
    if (extension == ".xyz") return read_xyz(path, text);
    if (extension == ".pts") return read_pts(path, text);
    if (extension == ".off") return read_off(path, text);
    return read_ply(path, text);
  });
}

bool is_point_cloud_file(const std::filesystem::path& path) {
  const std::string extension = lowercase_extension(path);
  if (extension == ".xyz" || extension == ".pts") return true;
  if (extension != ".ply" && extension != ".off") return false;
  try {
    // Only the header is needed; 64 kB holds any sane one.
    std::ifstream stream(path, std::ios::binary);
    if (!stream) return false;
    std::string head(65536, '\0');
    stream.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(stream.gcount()));
    if (extension == ".off") {
      TokenReader tokens(head, path);
      return read_off_header(tokens, path).faces == 0;
    }
    const PlyHeader header = read_ply_header(path, head);
    bool has_vertices = false;
    for (const PlyElement& element : header.elements) {
      if (element.name == "vertex" && element.count > 0) has_vertices = true;
      if (element.name == "face" && element.count > 0) return false;
    }
    return has_vertices;
  } catch (const Error&) {
    return false;
  }
}

void write_point_cloud(const PointCloud& cloud, const std::filesystem::path& path) {
  const std::string extension = lowercase_extension(path);
  if (extension != ".xyz" && extension != ".ply") {
    throw Error(path.string() + ": point clouds are written as .xyz or .ply, not '" + extension + "'");
  }
  write_file_atomically(path, [&](const std::filesystem::path& temporary) {
    if (extension == ".xyz") write_xyz(cloud, temporary);
    else write_ply(cloud, temporary);
  });
}

}  // namespace anatomesh
