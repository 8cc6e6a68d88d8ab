// Legacy VTK STRUCTURED_POINTS reading (first SCALARS array, any order of arrays) and writing, without ITK.
//
// ITK's VTKImageIO stops at the first point-data array of any kind, so a file whose
// VECTORS come before its SCALARS reads as a 3-component image; and it writes origin and
// spacing with stream-default precision. The format is simple enough to own: the file
// format document ("VTK File Formats", legacy section) is followed here.
#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "image_io_internal.h"

namespace anatomesh::image_io_detail {
namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// A cursor over the whole file: words for the keywords, raw bytes for binary blocks.
class Parser {
 public:
  Parser(std::string text, std::string file_name) : text_(std::move(text)), file_name_(std::move(file_name)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw Error(file_name_ + ": legacy VTK: " + what);
  }
  bool at_end() {
    skip_space();
    return position_ >= text_.size();
  }
  std::string line() {
    const std::size_t end = text_.find('\n', position_);
    std::string result = text_.substr(position_, end == std::string::npos ? std::string::npos : end - position_);
    position_ = end == std::string::npos ? text_.size() : end + 1;
    if (!result.empty() && result.back() == '\r') result.pop_back();
    return result;
  }
  std::string word() {
    skip_space();
    const std::size_t start = position_;
    while (position_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[position_]))) ++position_;
    if (start == position_) fail("unexpected end of file");
    return text_.substr(start, position_ - start);
  }
  double number() {
    const std::string token = word();
    double value = 0.0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (error != std::errc() || end != token.data() + token.size()) fail("expected a number, found '" + token + "'");
    return value;
  }
  std::size_t count() {
    const double value = number();
    if (!(value >= 0.0) || value != std::floor(value)) fail("expected a count, found " + std::to_string(value));
    return static_cast<std::size_t>(value);
  }
  // Binary data starts right after the newline that ends the keyword line.
  void skip_to_next_line() {
    while (position_ < text_.size() && text_[position_] != '\n') ++position_;
    if (position_ < text_.size()) ++position_;
  }
  const char* take_bytes(std::size_t byte_count) {
    if (text_.size() - position_ < byte_count) {
      fail("binary data ends early (" + std::to_string(byte_count) + " bytes needed, " +
           std::to_string(text_.size() - position_) + " left)");
    }
    const char* start = text_.data() + position_;
    position_ += byte_count;
    return start;
  }

 private:
  void skip_space() {
    while (position_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[position_]))) ++position_;
  }
  std::string text_;
  std::string file_name_;
  std::size_t position_ = 0;
};

struct ScalarType {
  int bytes = 0;
  bool is_float = false;
  bool is_signed = false;
};

ScalarType scalar_type(const std::string& name, const Parser& parser) {
  const std::string type = lower(name);
  if (type == "unsigned_char") return {1, false, false};
  if (type == "char" || type == "signed_char") return {1, false, true};
  if (type == "unsigned_short") return {2, false, false};
  if (type == "short") return {2, false, true};
  if (type == "unsigned_int") return {4, false, false};
  if (type == "int") return {4, false, true};
  // VTK writes long with sizeof(long) bytes: 8 on the LP64 systems it supports.
  if (type == "unsigned_long" || type == "vtktypeuint64") return {8, false, false};
  if (type == "long" || type == "vtktypeint64" || type == "vtkidtype") return {8, false, true};
  if (type == "float") return {4, true, true};
  if (type == "double") return {8, true, true};
  parser.fail("unsupported data type '" + name + "'");
}

// Decodes one big-endian binary value (legacy VTK binary is always big-endian).
double decode_big_endian(const char* bytes, const ScalarType& type) {
  std::array<unsigned char, 8> buffer{};
  std::memcpy(buffer.data(), bytes, static_cast<std::size_t>(type.bytes));
  if constexpr (std::endian::native == std::endian::little) std::reverse(buffer.begin(), buffer.begin() + type.bytes);
  const unsigned char* b = buffer.data();
  switch (type.bytes) {
    case 1: return type.is_signed ? static_cast<double>(static_cast<std::int8_t>(b[0])) : static_cast<double>(b[0]);
    case 2: {
      std::uint16_t u;
      std::memcpy(&u, b, 2);
      return type.is_signed ? static_cast<double>(static_cast<std::int16_t>(u)) : static_cast<double>(u);
    }
    case 4: {
      if (type.is_float) {
        float f;
        std::memcpy(&f, b, 4);
        return f;
      }
      std::uint32_t u;
      std::memcpy(&u, b, 4);
      return type.is_signed ? static_cast<double>(static_cast<std::int32_t>(u)) : static_cast<double>(u);
    }
    default: {
      if (type.is_float) {
        double d;
        std::memcpy(&d, b, 8);
        return d;
      }
      std::uint64_t u;
      std::memcpy(&u, b, 8);
      return type.is_signed ? static_cast<double>(static_cast<std::int64_t>(u)) : static_cast<double>(u);
    }
  }
}

// Reads `value_count` values (or skips them when `out` is null).
void read_values(Parser& parser, bool binary, const ScalarType& type, std::size_t value_count, std::vector<float>* out) {
  if (out) out->resize(value_count);
  if (binary) {
    parser.skip_to_next_line();
    const char* bytes = parser.take_bytes(value_count * static_cast<std::size_t>(type.bytes));
    if (!out) return;
    for (std::size_t n = 0; n < value_count; ++n) {
      (*out)[n] = static_cast<float>(decode_big_endian(bytes + n * static_cast<std::size_t>(type.bytes), type));
    }
    return;
  }
  for (std::size_t n = 0; n < value_count; ++n) {
    const double value = parser.number();
    if (out) (*out)[n] = static_cast<float>(value);
  }
}

void append_big_endian(std::string& out, const void* value, std::size_t bytes) {
  std::array<char, 8> buffer{};
  std::memcpy(buffer.data(), value, bytes);
  if constexpr (std::endian::native == std::endian::little) std::reverse(buffer.begin(), buffer.begin() + static_cast<long>(bytes));
  out.append(buffer.data(), bytes);
}

// Shortest text that reads back to the same double.
std::string exact(double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

template <class T>
void append_values(std::string& out, const Image& image, const std::filesystem::path& path) {
  const std::vector<T> values = convert_values<T>(image, path);
  out.reserve(out.size() + values.size() * sizeof(T));
  for (const T& value : values) append_big_endian(out, &value, sizeof(T));
}

}  // namespace

Image read_legacy_vtk(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw Error(path.string() + ": cannot open for reading");
  std::ostringstream contents;
  contents << stream.rdbuf();
  Parser parser(contents.str(), path.string());

  if (parser.line().rfind("# vtk DataFile", 0) != 0) parser.fail("missing '# vtk DataFile Version' first line");
  parser.line();  // title
  const std::string encoding = lower(parser.word());
  if (encoding != "ascii" && encoding != "binary") parser.fail("expected ASCII or BINARY, found '" + encoding + "'");
  const bool binary = encoding == "binary";
  if (lower(parser.word()) != "dataset") parser.fail("expected DATASET");
  const std::string dataset = lower(parser.word());
  if (dataset != "structured_points") {
    parser.fail("dataset is " + dataset + "; only STRUCTURED_POINTS is an image");
  }

  Image image;
  bool have_dimensions = false;
  std::size_t point_count = 0;
  bool in_point_data = false;
  std::size_t tuple_count = 0;  // tuples of the current POINT_DATA / CELL_DATA section
  while (true) {
    if (parser.at_end()) {
      parser.fail(have_dimensions ? "no SCALARS point-data array (anatomesh reads the first one)" : "no DIMENSIONS");
    }
    const std::string keyword = lower(parser.word());
    if (keyword == "dimensions") {
      for (int axis = 0; axis < 3; ++axis) image.size[static_cast<std::size_t>(axis)] = parser.count();
      have_dimensions = true;
    } else if (keyword == "spacing" || keyword == "aspect_ratio") {
      for (int axis = 0; axis < 3; ++axis) image.spacing[axis] = parser.number();
    } else if (keyword == "origin") {
      for (int axis = 0; axis < 3; ++axis) image.origin[axis] = parser.number();
    } else if (keyword == "point_data" || keyword == "cell_data") {
      tuple_count = parser.count();
      in_point_data = keyword == "point_data";
      if (in_point_data) point_count = tuple_count;
    } else if (keyword == "scalars") {
      parser.word();  // array name
      const ScalarType type = scalar_type(parser.word(), parser);
      // The optional component count shares the line with the type.
      std::size_t components = 1;
      std::string rest = parser.line();
      const std::size_t digits = rest.find_first_not_of(" \t\r");
      if (digits != std::string::npos) {
        const auto parsed = std::from_chars(rest.data() + digits, rest.data() + rest.size(), components);
        if (parsed.ec != std::errc() || components == 0) parser.fail("bad SCALARS component count '" + rest + "'");
      }
      // LOOKUP_TABLE is required by the format but some writers omit it.
      std::string next = parser.word();
      if (lower(next) != "lookup_table") parser.fail("expected LOOKUP_TABLE after SCALARS, found '" + next + "'");
      parser.word();  // table name
      if (in_point_data) {
        if (components != 1) {
          throw Error(path.string() + ": the first SCALARS point-data array has " + std::to_string(components) +
                      " components per voxel; only scalar images are supported");
        }
        read_values(parser, binary, type, point_count, &image.values);
        break;
      }
      read_values(parser, binary, type, tuple_count * components, nullptr);
    } else if (keyword == "vectors" || keyword == "normals") {
      parser.word();
      const ScalarType type = scalar_type(parser.word(), parser);
      read_values(parser, binary, type, 3 * tuple_count, nullptr);
    } else if (keyword == "tensors") {
      parser.word();
      const ScalarType type = scalar_type(parser.word(), parser);
      read_values(parser, binary, type, 9 * tuple_count, nullptr);
    } else if (keyword == "texture_coordinates") {
      parser.word();
      const std::size_t dimension = parser.count();
      const ScalarType type = scalar_type(parser.word(), parser);
      read_values(parser, binary, type, dimension * tuple_count, nullptr);
    } else if (keyword == "color_scalars") {
      parser.word();
      const std::size_t components = parser.count();
      read_values(parser, binary, binary ? ScalarType{1, false, false} : ScalarType{4, true, true},
                  components * tuple_count, nullptr);
    } else if (keyword == "lookup_table") {
      parser.word();
      const std::size_t entries = parser.count();
      read_values(parser, binary, binary ? ScalarType{1, false, false} : ScalarType{4, true, true}, 4 * entries, nullptr);
    } else if (keyword == "field") {
      parser.word();
      const std::size_t array_count = parser.count();
      for (std::size_t a = 0; a < array_count; ++a) {
        parser.word();
        const std::size_t components = parser.count();
        const std::size_t tuples = parser.count();
        const ScalarType type = scalar_type(parser.word(), parser);
        read_values(parser, binary, type, components * tuples, nullptr);
      }
    } else {
      parser.fail("unsupported keyword '" + keyword + "' before the first SCALARS array");
    }
  }

  if (!have_dimensions) parser.fail("no DIMENSIONS before the data");
  if (point_count != image.voxel_count()) {
    parser.fail("POINT_DATA " + std::to_string(point_count) + " does not match DIMENSIONS " +
                std::to_string(image.size[0]) + "x" + std::to_string(image.size[1]) + "x" + std::to_string(image.size[2]));
  }
  return image;
}

void write_legacy_vtk(const Image& image, const std::filesystem::path& path, PixelType pixel_type) {
  for (int row = 0; row < 3; ++row) {
    for (int column = 0; column < 3; ++column) {
      const double expected = row == column ? 1.0 : 0.0;
      if (std::abs(image.direction[static_cast<std::size_t>(3 * row + column)] - expected) > 1e-12) {
        throw Error(path.string() +
                    ": legacy VTK structured points cannot store a direction matrix and this image's is not the "
                    "identity; write .nii, .nii.gz, .mha, .mhd or .nrrd to keep it");
      }
    }
  }
  std::string out = "# vtk DataFile Version 3.0\nanatomesh image\nBINARY\nDATASET STRUCTURED_POINTS\n";
  out += "DIMENSIONS " + std::to_string(image.size[0]) + " " + std::to_string(image.size[1]) + " " +
         std::to_string(image.size[2]) + "\n";
  out += "SPACING " + exact(image.spacing.x) + " " + exact(image.spacing.y) + " " + exact(image.spacing.z) + "\n";
  out += "ORIGIN " + exact(image.origin.x) + " " + exact(image.origin.y) + " " + exact(image.origin.z) + "\n";
  out += "POINT_DATA " + std::to_string(image.voxel_count()) + "\n";
  const char* type_name = pixel_type == PixelType::kUint8    ? "unsigned_char"
                          : pixel_type == PixelType::kInt16  ? "short"
                          : pixel_type == PixelType::kUint16 ? "unsigned_short"
                                                             : "float";
  out += std::string("SCALARS scalars ") + type_name + " 1\nLOOKUP_TABLE default\n";
  switch (pixel_type) {
    case PixelType::kUint8: append_values<std::uint8_t>(out, image, path); break;
    case PixelType::kInt16: append_values<std::int16_t>(out, image, path); break;
    case PixelType::kUint16: append_values<std::uint16_t>(out, image, path); break;
    case PixelType::kFloat: append_values<float>(out, image, path); break;
  }
  out += "\n";
  std::ofstream stream(path, std::ios::binary);
  if (!stream) throw Error(path.string() + ": cannot open for writing");
  stream.write(out.data(), static_cast<std::streamsize>(out.size()));
  if (!stream) throw Error(path.string() + ": write failed (disk full?)");
}

}  // namespace anatomesh::image_io_detail
