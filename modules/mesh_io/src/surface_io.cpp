// Surface format dispatch by extension, the soup <-> SurfaceMesh conversion and its checks.
#include "anatomesh/mesh_io/surface_io.h"

#include <algorithm>

#include "anatomesh/mesh_io/atomic_file.h"
#include "formats.h"
#include "text_io.h"

namespace anatomesh {
namespace mesh_io_detail {

TriangleSoup soup_from_mesh(const SurfaceMesh& mesh, const std::filesystem::path& path) {
  TriangleSoup soup;
  std::vector<std::uint32_t> new_index(mesh.vertex_slot_count(), SurfaceMesh::kNoVertex);
  soup.positions.reserve(mesh.vertex_count());
  for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) {
    if (!mesh.is_vertex_alive(VertexId(v))) continue;
    new_index[v] = static_cast<std::uint32_t>(soup.positions.size());
    soup.positions.push_back(mesh.position(VertexId(v)));
  }
  soup.triangles.reserve(mesh.triangle_count());
  soup.labels.reserve(mesh.triangle_count());
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    TriangleVertices triangle = mesh.triangle(TriangleId(t));
    for (std::uint32_t& v : triangle) {
      v = new_index[v];
      if (v == SurfaceMesh::kNoVertex) {
        fail(path, "cannot write: triangle " + std::to_string(t) + " uses a deleted vertex");
      }
    }
    soup.triangles.push_back(triangle);
    soup.labels.push_back(mesh.label(TriangleId(t)));
  }
  return soup;
}

void check_triangle_indices(const TriangleSoup& soup, const std::filesystem::path& path, const char* element_name) {
  const std::size_t vertex_count = soup.positions.size();
  for (std::size_t t = 0; t < soup.triangles.size(); ++t) {
    for (std::uint32_t v : soup.triangles[t]) {
      if (v >= vertex_count) {
        fail(path, std::string(element_name) + " " + std::to_string(t) + " references vertex " + std::to_string(v) +
                       ", but the file has " + std::to_string(vertex_count) + " vertices");
      }
    }
  }
}

}  // namespace mesh_io_detail

using namespace mesh_io_detail;

std::vector<std::string> supported_surface_extensions() {
  return {".stl", ".obj", ".ply", ".off", ".vtp", ".vtk", ".mesh"};
}

bool surface_format_keeps_labels(const std::filesystem::path& path) {
  const std::string extension = lower_extension(path);
  return extension != ".stl" && extension != ".off";
}

SurfaceTriangles read_surface_triangles(const std::filesystem::path& path, const SurfaceReadOptions& options) {
  return naming_the_file_when_memory_runs_out(path.string(), [&] {
    const std::string extension = lower_extension(path);
    TriangleSoup soup;
    if (extension == ".stl") {
      soup = read_stl(path, options.merge_tolerance);
    } else if (extension == ".obj") {
      soup = read_obj(path);
    } else if (extension == ".ply") {
      soup = read_ply(path);
    } else if (extension == ".off") {
      soup = read_off(path);
    } else if (extension == ".vtp" || extension == ".vtk") {
      soup = read_vtk_polydata(path, options.label_array);
    } else if (extension == ".mesh" || extension == ".meshb") {
      soup = read_medit_surface(path);
    } else {
      fail(path, "unknown surface file extension '" + extension + "'; supported: " + join(supported_surface_extensions()));
    }
    if (soup.triangles.empty()) fail(path, "the file holds no triangles");
    check_triangle_indices(soup, path);
    return soup;
  });
}

SurfaceMesh read_surface(const std::filesystem::path& path, const SurfaceReadOptions& options) {
  SurfaceTriangles soup = read_surface_triangles(path, options);
  return naming_the_file_when_memory_runs_out(path.string(), [&] {
    return SurfaceMesh::from_triangles(std::move(soup.positions), soup.triangles, std::move(soup.labels), path.string());
  });
}

void write_surface(const SurfaceMesh& mesh, const std::filesystem::path& path) {
  const std::string extension = lower_extension(path);
  const auto supported = supported_surface_extensions();
  if (std::find(supported.begin(), supported.end(), extension) == supported.end()) {
    fail(path, "unknown surface file extension '" + extension + "'; supported: " + join(supported));
  }
  if (mesh.triangle_count() == 0) fail(path, "refusing to write an empty surface (no triangles)");
  const TriangleSoup soup = soup_from_mesh(mesh, path);
  write_file_atomically(path, [&](const std::filesystem::path& temporary) {
    if (extension == ".stl") {
      write_stl(soup, temporary);
    } else if (extension == ".obj") {
      write_obj(soup, temporary);
    } else if (extension == ".ply") {
      write_ply(soup, temporary);
    } else if (extension == ".off") {
      write_off(soup, temporary);
    } else if (extension == ".vtp" || extension == ".vtk") {
      write_vtk_polydata(soup, temporary, extension == ".vtk");
    } else {
      MeditMesh medit;
      medit.vertices = soup.positions;
      medit.triangles = soup.triangles;
      medit.triangle_refs = soup.labels;
      write_medit(medit, temporary);
    }
  });
}

}  // namespace anatomesh
