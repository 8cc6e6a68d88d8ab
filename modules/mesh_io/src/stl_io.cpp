// STL reading (ASCII and binary, detected by content) with vertex welding, and binary writing.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "formats.h"
#include "text_io.h"

namespace anatomesh::mesh_io_detail {
namespace {

constexpr std::size_t kBinaryHeaderBytes = 84;   // 80-byte comment + uint32 triangle count
constexpr std::size_t kBinaryTriangleBytes = 50;  // normal, 3 vertices (12 floats), uint16 attribute

// Welds STL's unshared corner positions into indexed vertices.  Exact mode hashes the
// coordinate bits (-0 and +0 made equal); tolerance mode hashes cells of a grid of that size
// and searches the 27 cells around a point, so two points closer than the tolerance merge
// even when they straddle a cell boundary (plain quantisation would keep them apart).
class VertexWelder {
 public:
  explicit VertexWelder(double tolerance) : tolerance_(tolerance) {}

  std::uint32_t add(const Vector3& p, std::vector<Vector3>& positions) {
    if (tolerance_ <= 0.0) {
      const Key key{bits(p.x), bits(p.y), bits(p.z)};
      const auto [it, inserted] = exact_.try_emplace(key, static_cast<std::uint32_t>(positions.size()));
      if (inserted) positions.push_back(p);
      return it->second;
    }
    const std::int64_t cx = cell(p.x), cy = cell(p.y), cz = cell(p.z);
    const double tolerance_squared = tolerance_ * tolerance_;
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto found = grid_.find(Key{static_cast<std::uint64_t>(cx + dx), static_cast<std::uint64_t>(cy + dy),
                                            static_cast<std::uint64_t>(cz + dz)});
          if (found == grid_.end()) continue;
          for (std::uint32_t candidate : found->second) {
            if (squared_norm(positions[candidate] - p) <= tolerance_squared) return candidate;
          }
        }
      }
    }
    const auto index = static_cast<std::uint32_t>(positions.size());
    positions.push_back(p);
    grid_[Key{static_cast<std::uint64_t>(cx), static_cast<std::uint64_t>(cy), static_cast<std::uint64_t>(cz)}]
        .push_back(index);
    return index;
  }

 private:
  struct Key {
    std::uint64_t x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      // splitmix-style mixing: coordinate bits are highly structured.
      std::uint64_t h = k.x * 0x9E3779B97F4A7C15ULL;
      h ^= (k.y + 0x632BE59BD9B4E019ULL + (h << 6) + (h >> 2)) * 0xBF58476D1CE4E5B9ULL;
      h ^= (k.z + 0x94D049BB133111EBULL + (h << 6) + (h >> 2)) * 0x94D049BB133111EBULL;
      return static_cast<std::size_t>(h ^ (h >> 31));
    }
  };
  static std::uint64_t bits(double value) {
    if (value == 0.0) value = 0.0;  // -0.0 == 0.0 but has other bits
    std::uint64_t result;
    std::memcpy(&result, &value, sizeof(result));
    return result;
  }
  std::int64_t cell(double value) const { return static_cast<std::int64_t>(std::floor(value / tolerance_)); }

  double tolerance_;
  std::unordered_map<Key, std::uint32_t, KeyHash> exact_;
  std::unordered_map<Key, std::vector<std::uint32_t>, KeyHash> grid_;
};

// Adds one STL facet; merging can collapse a thin facet onto an edge or point, and such a
// facet carries no area or topology, so it is dropped rather than failing the whole file.
void add_facet(const Vector3 (&corners)[3], std::int32_t label, VertexWelder& welder, TriangleSoup& soup) {
  TriangleVertices triangle;
  for (int i = 0; i < 3; ++i) triangle[i] = welder.add(corners[i], soup.positions);
  if (triangle[0] == triangle[1] || triangle[1] == triangle[2] || triangle[0] == triangle[2]) return;
  soup.triangles.push_back(triangle);
  soup.labels.push_back(label);
}

TriangleSoup read_binary_stl(const std::string& bytes, const std::filesystem::path& path, double tolerance) {
  const auto count = load_scalar<std::uint32_t>(bytes.data() + 80, false);
  TriangleSoup soup;
  soup.triangles.reserve(count);
  soup.labels.reserve(count);
  soup.positions.reserve(count / 2 + 3);
  VertexWelder welder(tolerance);
  for (std::uint32_t t = 0; t < count; ++t) {
    const char* record = bytes.data() + kBinaryHeaderBytes + kBinaryTriangleBytes * t + 12;  // skip normal
    Vector3 corners[3];
    for (int i = 0; i < 3; ++i) {
      corners[i] = {load_scalar<float>(record + 12 * i, false), load_scalar<float>(record + 12 * i + 4, false),
                    load_scalar<float>(record + 12 * i + 8, false)};
    }
    add_facet(corners, 0, welder, soup);
  }
  return soup;
}

TriangleSoup read_ascii_stl(const std::string& bytes, const std::filesystem::path& path, double tolerance) {
  TextScanner scanner(bytes, path);
  TriangleSoup soup;
  VertexWelder welder(tolerance);
  std::int32_t solid = -1;
  Vector3 corners[3];
  int corner_count = 0;
  bool in_facet = false;
  for (std::string_view token = scanner.next_token(); !token.empty(); token = scanner.next_token()) {
    if (token == "solid") {
      if (in_facet) scanner.fail_at_line("'solid' inside a facet");
      ++solid;
      scanner.skip_rest_of_line();  // the solid's name is free text
      continue;
    }
    if (token == "facet") {
      if (in_facet) scanner.fail_at_line("'facet' inside a facet (missing 'endfacet')");
      in_facet = true;
      corner_count = 0;
      // "normal nx ny nz" follows.  The normal is never used (orientation comes from the
      // vertex order), so values some exporters write as "nan" or "1.#QNAN" are not parsed.
      if (scanner.next_token() != "normal") scanner.fail_at_line("expected 'normal' after 'facet'");
      for (int i = 0; i < 3; ++i) {
        if (scanner.next_token().empty()) scanner.fail_at_line("file ends inside a facet normal");
      }
    } else if (token == "vertex") {
      if (!in_facet) scanner.fail_at_line("'vertex' outside a facet");
      if (corner_count == 3) scanner.fail_at_line("facet with more than 3 vertices");
      Vector3& p = corners[corner_count++];
      p.x = scanner.next_double("vertex x");
      p.y = scanner.next_double("vertex y");
      p.z = scanner.next_double("vertex z");
    } else if (token == "endfacet") {
      if (!in_facet) scanner.fail_at_line("'endfacet' without 'facet'");
      if (corner_count != 3) {
        scanner.fail_at_line("facet " + std::to_string(soup.triangles.size()) + " has " +
                             std::to_string(corner_count) + " vertices, expected 3");
      }
      in_facet = false;
      add_facet(corners, solid < 0 ? 0 : solid, welder, soup);
    } else if (token == "outer" || token == "loop" || token == "endloop") {
      continue;
    } else if (token == "endsolid") {
      if (in_facet) scanner.fail_at_line("'endsolid' inside a facet");
      scanner.skip_rest_of_line();  // the name after endsolid is free text
    } else {
      scanner.fail_at_line("unexpected '" + std::string(token.substr(0, 40)) + "'");
    }
  }
  if (in_facet) scanner.fail_at_line("file ends inside a facet");
  return soup;
}

bool looks_like_ascii_stl(const std::string& bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\r' || bytes[i] == '\n')) ++i;
  if (bytes.compare(i, 5, "solid") != 0) return false;
  // Some binary writers start the 80-byte header with "solid" too; ASCII files have
  // "facet" (or "endsolid" when empty) early on, binary ones have no such text.
  const std::size_t probe = std::min<std::size_t>(bytes.size(), 1024);
  const std::string_view head(bytes.data(), probe);
  return head.find("facet") != std::string_view::npos || head.find("endsolid") != std::string_view::npos;
}

}  // namespace

TriangleSoup read_stl(const std::filesystem::path& path, double merge_tolerance) {
  if (!(merge_tolerance >= 0.0) || !std::isfinite(merge_tolerance)) {
    fail(path, "merge tolerance must be finite and >= 0, got " + std::to_string(merge_tolerance));
  }
  const std::string bytes = read_whole_file(path);
  // A binary file whose size matches its triangle count is binary even if it starts with
  // "solid"; otherwise text starting with "solid" is ASCII.
  if (bytes.size() >= kBinaryHeaderBytes) {
    const auto count = load_scalar<std::uint32_t>(bytes.data() + 80, false);
    if (bytes.size() == kBinaryHeaderBytes + kBinaryTriangleBytes * static_cast<std::size_t>(count)) {
      return read_binary_stl(bytes, path, merge_tolerance);
    }
  }
  if (looks_like_ascii_stl(bytes)) return read_ascii_stl(bytes, path, merge_tolerance);
  if (bytes.size() < kBinaryHeaderBytes) {
    fail(path, "truncated binary STL: " + std::to_string(bytes.size()) + " bytes, the header alone needs " +
                   std::to_string(kBinaryHeaderBytes));
  }
  const auto count = load_scalar<std::uint32_t>(bytes.data() + 80, false);
  const std::size_t expected = kBinaryHeaderBytes + kBinaryTriangleBytes * static_cast<std::size_t>(count);
  if (bytes.size() < expected) {
    fail(path, "truncated binary STL: the header announces " + std::to_string(count) + " triangles (" +
                   std::to_string(expected) + " bytes) but the file has " + std::to_string(bytes.size()) +
                   " bytes");
  }
  // Trailing bytes after the last triangle: some exporters pad, with zeros; the announced
  // triangles are complete. Anything else there is more triangles than the count says, which
  // read as a smaller, silently wrong mesh.
  if (std::any_of(bytes.begin() + static_cast<std::ptrdiff_t>(expected), bytes.end(), [](char c) { return c != '\0'; })) {
    fail(path, "binary STL: the header announces " + std::to_string(count) + " triangles (" + std::to_string(expected) +
                   " bytes) but the file has " + std::to_string(bytes.size()) + " bytes, room for " +
                   std::to_string((bytes.size() - kBinaryHeaderBytes) / kBinaryTriangleBytes) +
                   " triangles: the count is smaller than the data");
  }
  return read_binary_stl(bytes, path, merge_tolerance);
}

void write_stl(const TriangleSoup& soup, const std::filesystem::path& path) {
  std::string out;
  out.reserve(kBinaryHeaderBytes + kBinaryTriangleBytes * soup.triangles.size());
  // Must not start with "solid", which would make readers guess ASCII.
  std::string header = "binary STL written by anatomesh";
  header.resize(80, ' ');
  out += header;
  append_little_endian<std::uint32_t>(out, static_cast<std::uint32_t>(soup.triangles.size()));
  for (const TriangleVertices& triangle : soup.triangles) {
    const Vector3& p0 = soup.positions[triangle[0]];
    const Vector3& p1 = soup.positions[triangle[1]];
    const Vector3& p2 = soup.positions[triangle[2]];
    const Vector3 normal = normalized(cross(p1 - p0, p2 - p0));
    for (int axis = 0; axis < 3; ++axis) append_little_endian<float>(out, static_cast<float>(normal[axis]));
    for (const Vector3* p : {&p0, &p1, &p2}) {
      for (int axis = 0; axis < 3; ++axis) append_little_endian<float>(out, static_cast<float>((*p)[axis]));
    }
    append_little_endian<std::uint16_t>(out, 0);
  }
  write_whole_file(path, out);
}

}  // namespace anatomesh::mesh_io_detail
