// Stanford PLY reading (ascii, binary little- and big-endian, any property types, unknown
// elements and properties skipped) and binary little-endian writing with a per-face label.
#include <cctype>
#include <cmath>
#include <cstdint>
#include <optional>

#include "formats.h"
#include "text_io.h"

namespace anatomesh::mesh_io_detail {
namespace {

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

std::optional<PlyType> parse_type(std::string_view name) {
  if (name == "char" || name == "int8") return PlyType::kInt8;
  if (name == "uchar" || name == "uint8") return PlyType::kUint8;
  if (name == "short" || name == "int16") return PlyType::kInt16;
  if (name == "ushort" || name == "uint16") return PlyType::kUint16;
  if (name == "int" || name == "int32") return PlyType::kInt32;
  if (name == "uint" || name == "uint32") return PlyType::kUint32;
  if (name == "float" || name == "float32") return PlyType::kFloat32;
  if (name == "double" || name == "float64") return PlyType::kFloat64;
  return std::nullopt;
}

std::size_t type_size(PlyType type) {
  switch (type) {
    case PlyType::kInt8: case PlyType::kUint8: return 1;
    case PlyType::kInt16: case PlyType::kUint16: return 2;
    case PlyType::kInt32: case PlyType::kUint32: case PlyType::kFloat32: return 4;
    case PlyType::kFloat64: return 8;
  }
  return 0;
}

bool is_integer_type(PlyType type) { return type != PlyType::kFloat32 && type != PlyType::kFloat64; }

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;  // lists only
  PlyType value_type = PlyType::kFloat32;
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
  // Bytes per instance when no property is a list (binary formats), else nullopt.
  std::optional<std::size_t> fixed_size() const {
    std::size_t size = 0;
    for (const PlyProperty& property : properties) {
      if (property.is_list) return std::nullopt;
      size += type_size(property.value_type);
    }
    return size;
  }
};

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  std::size_t data_offset = 0;  // first byte after "end_header\n"
  std::size_t data_line = 1;    // line number of that byte (ascii error messages)
};

PlyHeader parse_header(const std::string& bytes, const std::filesystem::path& path) {
  PlyHeader header;
  std::size_t position = 0;
  std::size_t line_number = 0;
  bool format_seen = false;
  bool ended = false;
  const auto header_error = [&](const std::string& message) {
    fail(path, "PLY header line " + std::to_string(line_number) + ": " + message);
  };
  while (position < bytes.size()) {
    std::size_t end = bytes.find('\n', position);
    if (end == std::string::npos) end = bytes.size();
    std::string_view line(bytes.data() + position, end - position);
    position = end < bytes.size() ? end + 1 : end;
    ++line_number;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
    if (line_number == 1) {
      if (line != "ply") fail(path, "not a PLY file: the first line is not 'ply'");
      continue;
    }
    TextScanner tokens(line, path, '\0', line_number);
    const std::string_view keyword = tokens.next_token();
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      const std::string_view format = tokens.next_token();
      if (format == "ascii") header.format = PlyFormat::kAscii;
      else if (format == "binary_little_endian") header.format = PlyFormat::kBinaryLittleEndian;
      else if (format == "binary_big_endian") header.format = PlyFormat::kBinaryBigEndian;
      else header_error("unknown format '" + std::string(format) + "'");
      format_seen = true;
    } else if (keyword == "element") {
      PlyElement element;
      element.name = std::string(tokens.next_token());
      const std::string_view count = tokens.next_token();
      std::int64_t value = -1;
      const auto result = std::from_chars(count.data(), count.data() + count.size(), value);
      if (element.name.empty() || result.ec != std::errc() || result.ptr != count.data() + count.size() || value < 0) {
        header_error("malformed element line '" + std::string(line) + "'");
      }
      element.count = static_cast<std::size_t>(value);
      header.elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (header.elements.empty()) header_error("property before any element");
      PlyProperty property;
      std::string_view type = tokens.next_token();
      if (type == "list") {
        property.is_list = true;
        const std::string_view count_type = tokens.next_token();
        const auto parsed_count = parse_type(count_type);
        if (!parsed_count || !is_integer_type(*parsed_count)) {
          header_error("list count type '" + std::string(count_type) + "' is not an integer type");
        }
        property.count_type = *parsed_count;
        type = tokens.next_token();
      }
      const auto parsed = parse_type(type);
      if (!parsed) header_error("unknown property type '" + std::string(type) + "'");
      property.value_type = *parsed;
      property.name = std::string(tokens.next_token());
      if (property.name.empty()) header_error("property without a name");
      header.elements.back().properties.push_back(std::move(property));
    } else if (keyword == "end_header") {
      ended = true;
      break;
    } else {
      header_error("unknown keyword '" + std::string(keyword.substr(0, 40)) + "'");
    }
  }
  if (!ended) fail(path, "PLY header has no end_header line");
  if (!format_seen) fail(path, "PLY header has no format line");
  header.data_offset = position;
  header.data_line = line_number + 1;
  return header;
}

// Reads the values of the body one at a time, in ascii or binary, so that the element loop
// below is written once.  Binary reads check the remaining size and report byte counts.
class PlyValueReader {
 public:
  PlyValueReader(const std::string& bytes, const PlyHeader& header, const std::filesystem::path& path)
      : bytes_(bytes),
        path_(path),
        format_(header.format),
        offset_(header.data_offset),
        ascii_(std::string_view(bytes).substr(header.data_offset), path, '\0', header.data_line) {}

  // Context for messages: the element instance being read.
  void set_context(const PlyElement* element, std::size_t index) {
    element_ = element;
    index_ = index;
  }

  // Binary, fixed-size elements: one up-front check gives the clearest byte counts.
  void require_bytes(std::size_t needed, const PlyElement& element) const {
    if (format_ == PlyFormat::kAscii) return;
    const std::size_t available = bytes_.size() - offset_;
    if (needed > available) {
      fail(path_, "truncated binary PLY: " + std::to_string(element.count) + " " + element.name + " records need " +
                      std::to_string(needed) + " bytes from byte " + std::to_string(offset_) + ", but only " +
                      std::to_string(available) + " bytes remain (file size " + std::to_string(bytes_.size()) + ")");
    }
  }

  double real(PlyType type) {
    if (format_ == PlyFormat::kAscii) return ascii_.next_double(what());
    const char* p = take(type_size(type));
    const bool big = format_ == PlyFormat::kBinaryBigEndian;
    switch (type) {
      case PlyType::kFloat32: return load_scalar<float>(p, big);
      case PlyType::kFloat64: return load_scalar<double>(p, big);
      default: return static_cast<double>(binary_integer(p, type, big));
    }
  }

  std::int64_t integer(PlyType type) {
    if (format_ == PlyFormat::kAscii) {
      const std::string_view token = ascii_.next_token();
      if (is_integer_type(type)) return ascii_.parse_integer(token, what());
      return checked_integer(ascii_.parse_double(token, what()));
    }
    const char* p = take(type_size(type));
    const bool big = format_ == PlyFormat::kBinaryBigEndian;
    switch (type) {
      case PlyType::kFloat32: return checked_integer(load_scalar<float>(p, big));
      case PlyType::kFloat64: return checked_integer(load_scalar<double>(p, big));
      default: return binary_integer(p, type, big);
    }
  }

  // Where data other than white space follows the elements the header announced, a short
  // description of where; nullopt when none does. A count smaller than the data read as a
  // smaller, silently wrong mesh.
  std::optional<std::string> data_after_elements() {
    if (format_ == PlyFormat::kAscii) {
      if (ascii_.at_end()) return std::nullopt;
      const std::string_view token = ascii_.next_token();
      return "'" + std::string(token.substr(0, 20)) + "' at line " + std::to_string(ascii_.line());
    }
    for (std::size_t i = offset_; i < bytes_.size(); ++i) {
      if (!std::isspace(static_cast<unsigned char>(bytes_[i]))) {
        return std::to_string(bytes_.size() - offset_) + " bytes from byte " + std::to_string(offset_);
      }
    }
    return std::nullopt;
  }

  // Skips one value without interpreting it.
  void skip(PlyType type) {
    if (format_ == PlyFormat::kAscii) {
      if (ascii_.next_token().empty()) ascii_.fail_at_line("unexpected end of file in " + what());
      return;
    }
    take(type_size(type));
  }

 private:
  std::string what() const {
    if (element_ == nullptr) return "PLY data";
    return element_->name + " " + std::to_string(index_);
  }

  const char* take(std::size_t size) {
    if (offset_ + size > bytes_.size()) {
      fail(path_, "truncated binary PLY: " + what() + " needs byte " + std::to_string(offset_ + size) +
                      ", but the file has " + std::to_string(bytes_.size()) + " bytes");
    }
    const char* p = bytes_.data() + offset_;
    offset_ += size;
    return p;
  }

  static std::int64_t binary_integer(const char* p, PlyType type, bool big) {
    switch (type) {
      case PlyType::kInt8: return load_scalar<std::int8_t>(p, big);
      case PlyType::kUint8: return load_scalar<std::uint8_t>(p, big);
      case PlyType::kInt16: return load_scalar<std::int16_t>(p, big);
      case PlyType::kUint16: return load_scalar<std::uint16_t>(p, big);
      case PlyType::kInt32: return load_scalar<std::int32_t>(p, big);
      case PlyType::kUint32: return load_scalar<std::uint32_t>(p, big);
      default: return 0;
    }
  }

  std::int64_t checked_integer(double value) const {
    if (!std::isfinite(value) || value != std::floor(value) || std::fabs(value) > 9.0e15) {
      fail(path_, what() + ": expected an integer, found " + std::to_string(value));
    }
    return static_cast<std::int64_t>(value);
  }

  const std::string& bytes_;
  const std::filesystem::path& path_;
  PlyFormat format_;
  std::size_t offset_;
  TextScanner ascii_;
  const PlyElement* element_ = nullptr;
  std::size_t index_ = 0;
};

bool is_label_name(const std::string& name) {
  return name == "label" || name == "face_id" || name == "ModelFaceID";
}

}  // namespace

TriangleSoup read_ply(const std::filesystem::path& path) {
  const std::string bytes = read_whole_file(path);
  const PlyHeader header = parse_header(bytes, path);
  PlyValueReader reader(bytes, header, path);
  TriangleSoup soup;
  bool have_vertices = false;
  std::vector<std::uint32_t> polygon;
  for (const PlyElement& element : header.elements) {
    // An ASCII value takes a digit and a separator; a binary record with a list at least a byte.
    require_count_fits(element.count, header.format == PlyFormat::kAscii ? 2 : 1, bytes.size() - header.data_offset, path,
                       element.name + " records");
    if (const auto size = element.fixed_size()) reader.require_bytes(*size * element.count, element);
    if (element.name == "vertex") {
      int axis_of[3] = {-1, -1, -1};  // property index of x, y, z
      for (std::size_t i = 0; i < element.properties.size(); ++i) {
        const PlyProperty& property = element.properties[i];
        const int axis = property.name == "x" ? 0 : property.name == "y" ? 1 : property.name == "z" ? 2 : -1;
        if (axis >= 0 && !property.is_list) axis_of[axis] = static_cast<int>(i);
      }
      if (axis_of[0] < 0 || axis_of[1] < 0 || axis_of[2] < 0) {
        fail(path, "PLY header: the vertex element lacks an x, y or z property");
      }
      have_vertices = true;
      soup.positions.resize(element.count);
      for (std::size_t v = 0; v < element.count; ++v) {
        reader.set_context(&element, v);
        Vector3& p = soup.positions[v];
        for (std::size_t i = 0; i < element.properties.size(); ++i) {
          const PlyProperty& property = element.properties[i];
          if (property.is_list) {
            const std::int64_t count = reader.integer(property.count_type);
            for (std::int64_t k = 0; k < count; ++k) reader.skip(property.value_type);
          } else if (static_cast<int>(i) == axis_of[0]) {
            p.x = reader.real(property.value_type);
          } else if (static_cast<int>(i) == axis_of[1]) {
            p.y = reader.real(property.value_type);
          } else if (static_cast<int>(i) == axis_of[2]) {
            p.z = reader.real(property.value_type);
          } else {
            reader.skip(property.value_type);
          }
        }
      }
    } else if (element.name == "face") {
      int indices_property = -1;
      int label_property = -1;
      for (std::size_t i = 0; i < element.properties.size(); ++i) {
        const PlyProperty& property = element.properties[i];
        if (property.is_list && (property.name == "vertex_indices" || property.name == "vertex_index")) {
          indices_property = static_cast<int>(i);
        } else if (!property.is_list && label_property < 0 && is_label_name(property.name)) {
          label_property = static_cast<int>(i);
        }
      }
      if (indices_property < 0) fail(path, "PLY header: the face element has no vertex_indices list");
      if (!have_vertices) fail(path, "PLY header: the face element comes before the vertex element");
      const std::size_t vertex_count = soup.positions.size();
      soup.triangles.reserve(element.count);
      soup.labels.reserve(element.count);
      for (std::size_t f = 0; f < element.count; ++f) {
        reader.set_context(&element, f);
        std::int32_t label = 0;
        polygon.clear();
        for (std::size_t i = 0; i < element.properties.size(); ++i) {
          const PlyProperty& property = element.properties[i];
          if (property.is_list) {
            const std::int64_t count = reader.integer(property.count_type);
            if (count < 0) fail(path, "face " + std::to_string(f) + " has a negative vertex count");
            for (std::int64_t k = 0; k < count; ++k) {
              if (static_cast<int>(i) != indices_property) {
                reader.skip(property.value_type);
                continue;
              }
              const std::int64_t index = reader.integer(property.value_type);
              if (index < 0 || static_cast<std::size_t>(index) >= vertex_count) {
                fail(path, "face " + std::to_string(f) + " references vertex " + std::to_string(index) +
                               ", but the file has " + std::to_string(vertex_count) + " vertices");
              }
              polygon.push_back(static_cast<std::uint32_t>(index));
            }
          } else if (static_cast<int>(i) == label_property) {
            label = static_cast<std::int32_t>(reader.integer(property.value_type));
          } else {
            reader.skip(property.value_type);
          }
        }
        if (polygon.size() < 3) {
          fail(path, "face " + std::to_string(f) + " has " + std::to_string(polygon.size()) +
                         " vertices, at least 3 are needed");
        }
        for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
          soup.triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
          soup.labels.push_back(label);
        }
      }
    } else {
      // Edges, materials, cameras...: read past them.
      for (std::size_t n = 0; n < element.count; ++n) {
        reader.set_context(&element, n);
        for (const PlyProperty& property : element.properties) {
          if (property.is_list) {
            const std::int64_t count = reader.integer(property.count_type);
            for (std::int64_t k = 0; k < count; ++k) reader.skip(property.value_type);
          } else {
            reader.skip(property.value_type);
          }
        }
      }
    }
  }
  if (!have_vertices) fail(path, "PLY file has no vertex element");
  if (const auto extra = reader.data_after_elements()) {
    fail(path, "data follows the elements the header announces (" + *extra +
                   "): an element count in the header is smaller than the data");
  }
  return soup;
}

void write_ply(const TriangleSoup& soup, const std::filesystem::path& path) {
  std::string out;
  out.reserve(256 + soup.positions.size() * 24 + soup.triangles.size() * 17);
  out += "ply\nformat binary_little_endian 1.0\ncomment written by anatomesh\nelement vertex ";
  append_integer(out, static_cast<std::int64_t>(soup.positions.size()));
  out += "\nproperty double x\nproperty double y\nproperty double z\nelement face ";
  append_integer(out, static_cast<std::int64_t>(soup.triangles.size()));
  out += "\nproperty list uchar int vertex_indices\nproperty int label\nend_header\n";
  for (const Vector3& p : soup.positions) {
    append_little_endian<double>(out, p.x);
    append_little_endian<double>(out, p.y);
    append_little_endian<double>(out, p.z);
  }
  for (std::size_t t = 0; t < soup.triangles.size(); ++t) {
    append_little_endian<std::uint8_t>(out, 3);
    for (std::uint32_t v : soup.triangles[t]) append_little_endian<std::int32_t>(out, static_cast<std::int32_t>(v));
    append_little_endian<std::int32_t>(out, soup.labels.empty() ? 0 : soup.labels[t]);
  }
  write_whole_file(path, out);
}

}  // namespace anatomesh::mesh_io_detail
