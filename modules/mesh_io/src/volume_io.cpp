// Volume format dispatch by extension, with the column and index checks every format shares.
#include "anatomesh/mesh_io/volume_io.h"

#include <algorithm>
#include <cmath>

#include "anatomesh/mesh_io/atomic_file.h"
#include "formats.h"
#include "text_io.h"

namespace anatomesh {
namespace {

using namespace mesh_io_detail;

template <std::size_t N>
void check_elements(const std::vector<std::array<std::uint32_t, N>>& elements, std::size_t point_count,
                    const char* name, const std::filesystem::path& path) {
  for (std::size_t e = 0; e < elements.size(); ++e) {
    for (std::uint32_t v : elements[e]) {
      if (v >= point_count) {
        fail(path, std::string(name) + " " + std::to_string(e) + " references point " + std::to_string(v) +
                       ", but the mesh has " + std::to_string(point_count) + " points");
      }
    }
  }
}

// What every reader and writer needs of a TetMesh: labels one per element, indices in range,
// and at least one tetrahedron.
void check_volume(const TetMesh& mesh, const std::filesystem::path& path) {
  if (mesh.tetrahedra.empty()) fail(path, "no tetrahedra");
  if (mesh.region_labels.size() != mesh.tetrahedra.size()) {
    fail(path, std::to_string(mesh.region_labels.size()) + " region labels for " +
                   std::to_string(mesh.tetrahedra.size()) + " tetrahedra");
  }
  if (mesh.boundary_labels.size() != mesh.boundary_triangles.size()) {
    fail(path, std::to_string(mesh.boundary_labels.size()) + " boundary labels for " +
                   std::to_string(mesh.boundary_triangles.size()) + " boundary triangles");
  }
  check_elements(mesh.tetrahedra, mesh.points.size(), "tetrahedron", path);
  check_elements(mesh.boundary_triangles, mesh.points.size(), "boundary triangle", path);
  // The surface readers refuse a point that is not a number; a volume's was read and reported
  // only as `valid: false` with null volumes.
  for (std::size_t p = 0; p < mesh.points.size(); ++p) {
    const Vector3& point = mesh.points[p];
    if (!std::isfinite(point.x) || !std::isfinite(point.y) || !std::isfinite(point.z)) {
      fail(path, "point " + std::to_string(p) + " has a coordinate that is not a finite number");
    }
  }
}

}  // namespace

std::vector<std::string> supported_volume_extensions() { return {".vtu", ".mesh", ".msh"}; }

void write_volume(const TetMesh& mesh, const std::filesystem::path& path, const VolumeWriteOptions& options) {
  const std::string extension = lower_extension(path);
  const auto supported = supported_volume_extensions();
  if (std::find(supported.begin(), supported.end(), extension) == supported.end()) {
    fail(path, "unknown volume file extension '" + extension + "'; supported: " + join(supported));
  }
  check_volume(mesh, path);
  write_file_atomically(path, [&](const std::filesystem::path& temporary) {
    if (extension == ".vtu") {
      write_vtu(mesh, temporary);
    } else if (extension == ".msh") {
      write_gmsh(mesh, temporary, options);
    } else {
      MeditMesh medit;
      medit.vertices = mesh.points;
      medit.triangles = mesh.boundary_triangles;
      medit.triangle_refs = mesh.boundary_labels;
      medit.tetrahedra = mesh.tetrahedra;
      medit.tetrahedron_refs = mesh.region_labels;
      write_medit(medit, temporary);
    }
  });
}

TetMesh read_volume(const std::filesystem::path& path) {
  return naming_the_file_when_memory_runs_out(path.string(), [&] {
    const std::string extension = lower_extension(path);
    TetMesh mesh;
    if (extension == ".vtu") {
      mesh = read_vtu(path);
    } else if (extension == ".msh") {
      mesh = read_gmsh(path);
    } else if (extension == ".mesh" || extension == ".meshb") {
      MeditMesh medit = read_medit(path);
      mesh.points = std::move(medit.vertices);
      mesh.boundary_triangles = std::move(medit.triangles);
      mesh.boundary_labels = std::move(medit.triangle_refs);
      mesh.tetrahedra = std::move(medit.tetrahedra);
      mesh.region_labels = std::move(medit.tetrahedron_refs);
    } else {
      fail(path, "unknown volume file extension '" + extension + "'; supported: " + join(supported_volume_extensions()));
    }
    check_volume(mesh, path);
    return mesh;
  });
}

}  // namespace anatomesh
