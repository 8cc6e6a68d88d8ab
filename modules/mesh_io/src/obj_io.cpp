// Wavefront OBJ reading (v and f records; polygons fan-triangulated) and writing. Triangle labels
// travel as groups named label_N ("g label_3"), which VTK's reader gives as GroupIds and meshio as
// obj:group_ids; groups of other names are read as label 0.
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "formats.h"
#include "text_io.h"

namespace anatomesh::mesh_io_detail {
namespace {

// Resolves one "f" entry ("7", "7/2", "7//3", "7/2/3", "-1") to a 0-based vertex index.
std::uint32_t face_vertex(std::string_view token, std::size_t vertex_count, std::size_t face,
                          const TextScanner& line) {
  const std::size_t slash = token.find('/');
  if (slash == 0) line.fail_at_line("face " + std::to_string(face) + ": malformed vertex '" + std::string(token) + "'");
  const std::int64_t value = line.parse_integer(token.substr(0, slash), "face vertex index");
  std::int64_t index = 0;
  if (value > 0) {
    index = value - 1;
  } else if (value < 0) {
    index = static_cast<std::int64_t>(vertex_count) + value;  // -1 is the latest vertex
  } else {
    line.fail_at_line("face " + std::to_string(face) + " uses vertex index 0 (OBJ indices start at 1)");
  }
  if (index < 0 || index >= static_cast<std::int64_t>(vertex_count)) {
    line.fail_at_line("face " + std::to_string(face) + " references vertex " + std::to_string(value) +
                      ", but only " + std::to_string(vertex_count) + " vertices are defined before it");
  }
  return static_cast<std::uint32_t>(index);
}

}  // namespace

TriangleSoup read_obj(const std::filesystem::path& path) {
  const std::string bytes = read_whole_file(path);
  TextScanner scanner(bytes, path, '#');
  TriangleSoup soup;
  std::vector<std::uint32_t> polygon;
  std::size_t face = 0;
  std::int32_t label = 0;  // of the current group
  bool labelled = false;
  std::string_view text;
  while (scanner.next_line(text)) {
    TextScanner line(text, path, '\0', scanner.line());
    const std::string_view keyword = line.next_token();
    if (keyword == "v") {
      Vector3 p;
      p.x = line.next_double("vertex x");
      p.y = line.next_double("vertex y");
      p.z = line.next_double("vertex z");
      // A fourth value (w) or vertex colours may follow; they do not change the position.
      soup.positions.push_back(p);
    } else if (keyword == "f") {
      polygon.clear();
      for (std::string_view token = line.next_token(); !token.empty(); token = line.next_token()) {
        polygon.push_back(face_vertex(token, soup.positions.size(), face, line));
      }
      if (polygon.size() < 3) {
        line.fail_at_line("face " + std::to_string(face) + " has " + std::to_string(polygon.size()) +
                          " vertices, at least 3 are needed");
      }
      for (std::size_t i = 1; i + 1 < polygon.size(); ++i) {
        soup.triangles.push_back({polygon[0], polygon[i], polygon[i + 1]});
        soup.labels.push_back(label);
      }
      ++face;
    } else if (keyword == "g") {
      const std::string_view name = line.next_token();
      label = 0;
      if (name.starts_with("label_") && name.size() > 6) {
        label = static_cast<std::int32_t>(line.parse_integer(name.substr(6), "group label"));
        labelled = true;
      }
    }
    // vt, vn, vp, o, s, usemtl, mtllib, l, p ...: no bearing on the triangle surface.
  }
  if (!labelled) soup.labels.clear();
  return soup;
}

void write_obj(const TriangleSoup& soup, const std::filesystem::path& path) {
  std::string out;
  out.reserve(soup.positions.size() * 40 + soup.triangles.size() * 24);
  out += "# written by anatomesh\n";
  for (const Vector3& p : soup.positions) {
    out += "v ";
    append_point(out, p);
    out += '\n';
  }
  // Groups only when some triangle has a label other than 0: a plain surface stays plain OBJ. The
  // triangles of a label are written together, one group each: readers number groups by their
  // "g" lines (VTK's GroupIds), so a label split over several runs would read as several groups.
  const bool labelled = std::any_of(soup.labels.begin(), soup.labels.end(), [](std::int32_t label) { return label != 0; });
  std::vector<std::size_t> order(soup.triangles.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (labelled) std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return soup.labels[x] < soup.labels[y]; });
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t t = order[k];
    const TriangleVertices& triangle = soup.triangles[t];
    if (labelled && (k == 0 || soup.labels[t] != soup.labels[order[k - 1]])) {
      out += "g label_";
      append_integer(out, soup.labels[t]);
      out += '\n';
    }
    out += 'f';
    for (std::uint32_t v : triangle) {
      out += ' ';
      append_integer(out, static_cast<std::int64_t>(v) + 1);
    }
    out += '\n';
  }
  write_whole_file(path, out);
}

}  // namespace anatomesh::mesh_io_detail
