// Internal interface between the format dispatchers (surface_io.cpp, volume_io.cpp) and the
// per-format readers and writers: plain indexed arrays, no SurfaceMesh topology.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/core/tet_mesh.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/mesh_io/volume_io.h"

namespace anatomesh::mesh_io_detail {

// A triangle soup as it is in a file: 0-based indices, labels empty or one per triangle.
using TriangleSoup = SurfaceTriangles;

// The live vertices and triangles of `mesh`, renumbered densely; `path` names the file in errors.
TriangleSoup soup_from_mesh(const SurfaceMesh& mesh, const std::filesystem::path& path);

// Readers fill a soup and check index ranges, naming the face; the dispatcher builds the mesh.
TriangleSoup read_stl(const std::filesystem::path& path, double merge_tolerance);
TriangleSoup read_obj(const std::filesystem::path& path);
TriangleSoup read_ply(const std::filesystem::path& path);
TriangleSoup read_off(const std::filesystem::path& path);
TriangleSoup read_medit_surface(const std::filesystem::path& path);
TriangleSoup read_vtk_polydata(const std::filesystem::path& path, const std::string& label_array);
// Legacy .vtk POLYDATA, read without VTK (legacy_vtk_io.cpp): every count is checked against the file.
TriangleSoup read_legacy_vtk_polydata(const std::filesystem::path& path, const std::string& label_array);

// Writers receive the final (temporary) path from write_file_atomically.
void write_stl(const TriangleSoup& soup, const std::filesystem::path& path);
void write_obj(const TriangleSoup& soup, const std::filesystem::path& path);
void write_ply(const TriangleSoup& soup, const std::filesystem::path& path);
void write_off(const TriangleSoup& soup, const std::filesystem::path& path);
// `legacy` selects the legacy .vtk writer instead of XML .vtp.
void write_vtk_polydata(const TriangleSoup& soup, const std::filesystem::path& path, bool legacy);

// Medit .mesh, surface or volume: triangles and tetrahedra with their refs (either may be empty).
struct MeditMesh {
  std::vector<Vector3> vertices;
  std::vector<TriangleVertices> triangles;
  std::vector<std::int32_t> triangle_refs;
  std::vector<std::array<std::uint32_t, 4>> tetrahedra;
  std::vector<std::int32_t> tetrahedron_refs;
};
MeditMesh read_medit(const std::filesystem::path& path);
void write_medit(const MeditMesh& mesh, const std::filesystem::path& path);

TetMesh read_vtu(const std::filesystem::path& path);
void write_vtu(const TetMesh& mesh, const std::filesystem::path& path);
TetMesh read_gmsh(const std::filesystem::path& path);
void write_gmsh(const TetMesh& mesh, const std::filesystem::path& path, const VolumeWriteOptions& options);

// Throws Error naming `path` and the triangle when an index is >= vertex_count.
void check_triangle_indices(const TriangleSoup& soup, const std::filesystem::path& path,
                            const char* element_name = "triangle");

}  // namespace anatomesh::mesh_io_detail
