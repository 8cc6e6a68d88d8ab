// ASCII Medit files: .mesh (Vertices, Triangles, Quadrilaterals, Tetrahedra; every other
// section skipped) and .sol (SolAtVertices, scalar or symmetric tensor), as read by MMG.
#include <cctype>
#include <cstdint>

#include "anatomesh/mesh_io/atomic_file.h"
#include "anatomesh/mesh_io/solution_io.h"
#include "formats.h"
#include "text_io.h"

namespace anatomesh::mesh_io_detail {
namespace {

bool is_keyword(std::string_view token) {
  return !token.empty() && std::isalpha(static_cast<unsigned char>(token.front()));
}

// Sections this reader does not use (Edges, Corners, Ridges, RequiredVertices, Normals, ...)
// hold only numbers, so they end at the next word: no table of section sizes is needed.
std::string_view skip_section(TextScanner& scanner) {
  std::string_view token = scanner.next_token();
  while (!token.empty() && !is_keyword(token)) token = scanner.next_token();
  return token;
}

std::size_t read_count(TextScanner& scanner, std::string_view section) {
  const std::int64_t count = scanner.next_integer(std::string(section) + " count");
  if (count < 0) scanner.fail_at_line("negative " + std::string(section) + " count");
  // Every entry takes at least a number and a separator.
  require_count_fits(static_cast<std::uint64_t>(count), 2, scanner.text_size(), scanner.source(), std::string(section) + " entries");
  return static_cast<std::size_t>(count);
}

// A 1-based Medit index; the upper bound is checked once all vertices are known.
std::uint32_t read_index(TextScanner& scanner, const char* element, std::size_t number) {
  const std::int64_t value = scanner.next_integer("vertex index");
  if (value < 1 || value > static_cast<std::int64_t>(UINT32_MAX)) {
    scanner.fail_at_line(std::string(element) + " " + std::to_string(number) + " has vertex index " +
                         std::to_string(value) + " (Medit indices start at 1)");
  }
  return static_cast<std::uint32_t>(value - 1);
}

std::int32_t read_ref(TextScanner& scanner) {
  return static_cast<std::int32_t>(scanner.next_integer("reference"));
}

void check_dimension(TextScanner& scanner) {
  const std::int64_t dimension = scanner.next_integer("dimension");
  if (dimension != 3) scanner.fail_at_line("Dimension " + std::to_string(dimension) + ": only 3D files are supported");
}

template <std::size_t N>
void check_range(const std::vector<std::array<std::uint32_t, N>>& elements, std::size_t vertex_count,
                 const char* name, const std::filesystem::path& path) {
  for (std::size_t e = 0; e < elements.size(); ++e) {
    for (std::uint32_t v : elements[e]) {
      if (v >= vertex_count) {
        fail(path, std::string(name) + " " + std::to_string(e + 1) + " references vertex " + std::to_string(v + 1) +
                       ", but the file has " + std::to_string(vertex_count) + " vertices");
      }
    }
  }
}

void append_medit_header(std::string& out) { out += "MeshVersionFormatted 2\n\nDimension 3\n\n"; }

}  // namespace

MeditMesh read_medit(const std::filesystem::path& path) {
  if (lower_extension(path) == ".meshb") fail(path, "binary Medit (.meshb) is not supported; use ASCII .mesh");
  const std::string bytes = read_whole_file(path);
  TextScanner scanner(bytes, path, '#');
  MeditMesh mesh;
  bool seen_version = false;
  std::string_view token = scanner.next_token();
  while (!token.empty()) {
    if (!is_keyword(token)) scanner.fail_at_line("expected a section keyword, found '" + std::string(token.substr(0, 40)) + "'");
    if (token == "End") break;
    if (token == "MeshVersionFormatted") {
      seen_version = true;
      scanner.next_integer("MeshVersionFormatted");
    } else if (token == "Dimension") {
      check_dimension(scanner);
    } else if (token == "Vertices") {
      const std::size_t count = read_count(scanner, token);
      mesh.vertices.reserve(mesh.vertices.size() + count);
      for (std::size_t v = 0; v < count; ++v) {
        Vector3 p;
        p.x = scanner.next_double("vertex x");
        p.y = scanner.next_double("vertex y");
        p.z = scanner.next_double("vertex z");
        read_ref(scanner);
        mesh.vertices.push_back(p);
      }
    } else if (token == "Triangles") {
      const std::size_t count = read_count(scanner, token);
      for (std::size_t t = 0; t < count; ++t) {
        TriangleVertices triangle;
        for (std::uint32_t& v : triangle) v = read_index(scanner, "triangle", t + 1);
        mesh.triangles.push_back(triangle);
        mesh.triangle_refs.push_back(read_ref(scanner));
      }
    } else if (token == "Quadrilaterals") {
      const std::size_t count = read_count(scanner, token);
      for (std::size_t q = 0; q < count; ++q) {
        std::uint32_t corners[4];
        for (std::uint32_t& v : corners) v = read_index(scanner, "quadrilateral", q + 1);
        const std::int32_t ref = read_ref(scanner);
        mesh.triangles.push_back({corners[0], corners[1], corners[2]});
        mesh.triangles.push_back({corners[0], corners[2], corners[3]});
        mesh.triangle_refs.push_back(ref);
        mesh.triangle_refs.push_back(ref);
      }
    } else if (token == "Tetrahedra") {
      const std::size_t count = read_count(scanner, token);
      mesh.tetrahedra.reserve(count);
      for (std::size_t t = 0; t < count; ++t) {
        std::array<std::uint32_t, 4> tetrahedron;
        for (std::uint32_t& v : tetrahedron) v = read_index(scanner, "tetrahedron", t + 1);
        mesh.tetrahedra.push_back(tetrahedron);
        mesh.tetrahedron_refs.push_back(read_ref(scanner));
      }
    } else {
      token = skip_section(scanner);
      continue;
    }
    token = scanner.next_token();
  }
  if (!seen_version) fail(path, "not a Medit mesh: no MeshVersionFormatted keyword");
  check_range(mesh.triangles, mesh.vertices.size(), "triangle", path);
  check_range(mesh.tetrahedra, mesh.vertices.size(), "tetrahedron", path);
  return mesh;
}

void write_medit(const MeditMesh& mesh, const std::filesystem::path& path) {
  std::string out;
  out.reserve(64 + mesh.vertices.size() * 48 + mesh.triangles.size() * 24 + mesh.tetrahedra.size() * 32);
  append_medit_header(out);
  out += "Vertices\n";
  append_integer(out, static_cast<std::int64_t>(mesh.vertices.size()));
  out += '\n';
  for (const Vector3& p : mesh.vertices) {
    append_point(out, p);
    out += " 0\n";
  }
  const auto append_elements = [&out](const char* keyword, const auto& elements, const std::vector<std::int32_t>& refs) {
    if (elements.empty()) return;
    out += "\n";
    out += keyword;
    out += '\n';
    append_integer(out, static_cast<std::int64_t>(elements.size()));
    out += '\n';
    for (std::size_t e = 0; e < elements.size(); ++e) {
      for (std::uint32_t v : elements[e]) {
        append_integer(out, static_cast<std::int64_t>(v) + 1);
        out += ' ';
      }
      append_integer(out, refs.empty() ? 0 : refs[e]);
      out += '\n';
    }
  };
  append_elements("Triangles", mesh.triangles, mesh.triangle_refs);
  append_elements("Tetrahedra", mesh.tetrahedra, mesh.tetrahedron_refs);
  out += "\nEnd\n";
  write_whole_file(path, out);
}

TriangleSoup read_medit_surface(const std::filesystem::path& path) {
  MeditMesh mesh = read_medit(path);
  TriangleSoup soup;
  soup.positions = std::move(mesh.vertices);
  soup.triangles = std::move(mesh.triangles);
  soup.labels = std::move(mesh.triangle_refs);
  return soup;
}

}  // namespace anatomesh::mesh_io_detail

namespace anatomesh {

using namespace mesh_io_detail;

VertexSolution read_medit_solution(const std::filesystem::path& path) {
  return naming_the_file_when_memory_runs_out(path.string(), [&] {
    const std::string bytes = read_whole_file(path);
    TextScanner scanner(bytes, path, '#');
    VertexSolution solution;
    bool found = false;
    bool seen_version = false;
    std::string_view token = scanner.next_token();
    while (!token.empty()) {
      if (!is_keyword(token)) scanner.fail_at_line("expected a section keyword, found '" + std::string(token.substr(0, 40)) + "'");
      if (token == "End") break;
      if (token == "MeshVersionFormatted") {
        seen_version = true;
        scanner.next_integer("MeshVersionFormatted");
      } else if (token == "Dimension") {
        check_dimension(scanner);
      } else if (token == "SolAtVertices") {
        if (found) scanner.fail_at_line("a second SolAtVertices section");
        found = true;
        const std::size_t count = read_count(scanner, token);
        const std::int64_t fields = scanner.next_integer("number of solution fields");
        if (fields != 1) {
          scanner.fail_at_line("SolAtVertices with " + std::to_string(fields) + " fields; only one field is supported");
        }
        const std::int64_t type = scanner.next_integer("solution type");
        if (type == 1) {
          solution.kind = VertexSolution::Kind::kScalar;
          solution.scalars.reserve(count);
          for (std::size_t v = 0; v < count; ++v) solution.scalars.push_back(scanner.next_double("scalar value"));
        } else if (type == 3) {
          solution.kind = VertexSolution::Kind::kTensor;
          solution.tensors.reserve(count);
          for (std::size_t v = 0; v < count; ++v) {
            SymmetricMatrix3 m;
            // File order m11 m12 m22 m13 m23 m33 (see solution_io.h).
            m.xx = scanner.next_double("tensor m11");
            m.xy = scanner.next_double("tensor m12");
            m.yy = scanner.next_double("tensor m22");
            m.xz = scanner.next_double("tensor m13");
            m.yz = scanner.next_double("tensor m23");
            m.zz = scanner.next_double("tensor m33");
            solution.tensors.push_back(m);
          }
        } else {
          scanner.fail_at_line("solution type " + std::to_string(type) +
                               " is not supported (1 = scalar, 3 = symmetric tensor)");
        }
      } else {
        token = skip_section(scanner);
        continue;
      }
      token = scanner.next_token();
    }
    if (!seen_version) fail(path, "not a Medit solution: no MeshVersionFormatted keyword");
    if (!found) fail(path, "no SolAtVertices section");
    return solution;
  });
}

void write_medit_solution(const VertexSolution& solution, const std::filesystem::path& path) {
  const bool tensor = solution.kind == VertexSolution::Kind::kTensor;
  if (solution.size() == 0) fail(path, "refusing to write an empty solution");
  std::string out;
  out.reserve(96 + solution.size() * (tensor ? 140 : 24));
  append_medit_header(out);
  out += "SolAtVertices\n";
  append_integer(out, static_cast<std::int64_t>(solution.size()));
  out += tensor ? "\n1 3\n" : "\n1 1\n";
  if (tensor) {
    for (const SymmetricMatrix3& m : solution.tensors) {
      for (double value : {m.xx, m.xy, m.yy, m.xz, m.yz, m.zz}) {
        append_number(out, value);
        out += ' ';
      }
      out.back() = '\n';
    }
  } else {
    for (double value : solution.scalars) {
      append_number(out, value);
      out += '\n';
    }
  }
  out += "\nEnd\n";
  write_file_atomically(path, [&out](const std::filesystem::path& temporary) { write_whole_file(temporary, out); });
}

}  // namespace anatomesh
