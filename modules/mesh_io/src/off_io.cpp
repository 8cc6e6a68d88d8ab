// Object File Format (OFF, also COFF/NOFF headers) reading and writing.
#include <cstdint>

#include "formats.h"
#include "text_io.h"

namespace anatomesh::mesh_io_detail {

TriangleSoup read_off(const std::filesystem::path& path) {
  const std::string bytes = read_whole_file(path);
  TextScanner scanner(bytes, path, '#');
  std::string_view text;
  if (!scanner.next_line(text)) fail(path, "empty file");
  TextScanner header(text, path, '\0', scanner.line());
  const std::string_view keyword = header.next_token();
  // Prefixes ST (texture), C (colour), N (normal) add values per vertex, which are ignored;
  // 4 and n change the dimension, which a 3D surface reader cannot take.
  if (keyword.size() < 3 || keyword.substr(keyword.size() - 3) != "OFF") {
    header.fail_at_line("expected an OFF header, found '" + std::string(keyword.substr(0, 40)) + "'");
  }
  if (keyword.find('4') != std::string_view::npos || keyword.find('n') != std::string_view::npos) {
    header.fail_at_line("'" + std::string(keyword) + "' is not a 3D OFF file");
  }
  // The counts may follow the keyword on the same line.
  std::int64_t vertex_count = 0;
  std::int64_t face_count = 0;
  const auto read_counts = [&](TextScanner& counts) {
    vertex_count = counts.next_integer("vertex count");
    face_count = counts.next_integer("face count");
    if (vertex_count < 0 || face_count < 0) counts.fail_at_line("negative vertex or face count");
  };
  if (header.at_end()) {
    if (!scanner.next_line(text)) fail(path, "missing the vertex and face counts");
    TextScanner counts(text, path, '\0', scanner.line());
    read_counts(counts);
  } else {
    read_counts(header);
  }

  // Each vertex and face takes a line of at least a few characters.
  require_count_fits(static_cast<std::uint64_t>(vertex_count) + static_cast<std::uint64_t>(face_count), 2, bytes.size(), path,
                     "vertices and faces");
  TriangleSoup soup;
  soup.positions.reserve(static_cast<std::size_t>(vertex_count));
  for (std::int64_t v = 0; v < vertex_count; ++v) {
    if (!scanner.next_line(text)) {
      fail(path, "file ends after " + std::to_string(v) + " of " + std::to_string(vertex_count) + " vertices");
    }
    TextScanner line(text, path, '\0', scanner.line());
    Vector3 p;
    p.x = line.next_double("vertex x");
    p.y = line.next_double("vertex y");
    p.z = line.next_double("vertex z");
    soup.positions.push_back(p);
  }
  soup.triangles.reserve(static_cast<std::size_t>(face_count));
  std::vector<std::uint32_t> polygon;
  for (std::int64_t f = 0; f < face_count; ++f) {
    if (!scanner.next_line(text)) {
      fail(path, "file ends after " + std::to_string(f) + " of " + std::to_string(face_count) + " faces");
    }
    TextScanner line(text, path, '\0', scanner.line());
    const std::int64_t size = line.next_integer("face vertex count");
    if (size < 3) line.fail_at_line("face " + std::to_string(f) + " has " + std::to_string(size) + " vertices");
    polygon.clear();
    for (std::int64_t i = 0; i < size; ++i) {
      const std::int64_t index = line.next_integer("face vertex index");
      if (index < 0 || index >= vertex_count) {
        line.fail_at_line("face " + std::to_string(f) + " references vertex " + std::to_string(index) +
                          ", but the file has " + std::to_string(vertex_count) + " vertices");
      }
      polygon.push_back(static_cast<std::uint32_t>(index));
    }
    // Colour values may follow the indices; they are ignored.
    for (std::size_t i = 1; i + 1 < polygon.size(); ++i) {
      soup.triangles.push_back({polygon[0], polygon[i], polygon[i + 1]});
    }
  }
  // A face count smaller than the faces written read as a smaller, silently wrong mesh.
  if (scanner.next_line(text)) {
    fail(path, "line " + std::to_string(scanner.line()) + " follows the " + std::to_string(face_count) +
                   " faces the header announces: the face count in the header is smaller than the data");
  }
  return soup;
}

void write_off(const TriangleSoup& soup, const std::filesystem::path& path) {
  std::string out;
  out.reserve(soup.positions.size() * 40 + soup.triangles.size() * 24);
  out += "OFF\n";
  append_integer(out, static_cast<std::int64_t>(soup.positions.size()));
  out += ' ';
  append_integer(out, static_cast<std::int64_t>(soup.triangles.size()));
  out += " 0\n";
  for (const Vector3& p : soup.positions) {
    append_point(out, p);
    out += '\n';
  }
  for (const TriangleVertices& triangle : soup.triangles) {
    out += '3';
    for (std::uint32_t v : triangle) {
      out += ' ';
      append_integer(out, v);
    }
    out += '\n';
  }
  write_whole_file(path, out);
}

}  // namespace anatomesh::mesh_io_detail
