// Reading and writing tetrahedral meshes with region and boundary-face labels: VTK .vtu,
// Medit .mesh and Gmsh MSH 4.1 (.msh).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "anatomesh/core/tet_mesh.h"

namespace anatomesh {

struct VolumeWriteOptions {
  // Gmsh physical names of the regions; a region without an entry is "region_<id>".
  std::map<std::int32_t, std::string> region_names;
  // Gmsh physical names of the boundary face ids; a face id without an entry is "face_<id>".
  std::map<std::int32_t, std::string> face_names;
};

// Writes the mesh atomically (see write_file_atomically); the format follows the extension:
//   .vtu  one unstructured grid holding the tetrahedra and then the boundary triangles, with
//         cell arrays "region" (tet region, 0 on triangles), "face_id" (triangle face id, 0 on
//         tets) and "cell_kind" (3 = tetrahedron, 2 = triangle).
//   .mesh Medit ASCII: Vertices (ref 0), Triangles (ref = face id), Tetrahedra (ref = region).
//   .msh  Gmsh MSH 4.1 ASCII: one physical volume per region and one physical surface per face
//         id, each with one entity.  Gmsh tags must be positive: a label > 0 is its own
//         physical tag, a label <= 0 gets a fresh tag above the largest label (its name still
//         says "region_<label>" unless named in the options), so it reads back as that tag.
// Throws Error naming the file on an unknown extension, an empty mesh, column sizes that
// disagree, out-of-range indices or an I/O failure.
void write_volume(const TetMesh& mesh, const std::filesystem::path& path,
                  const VolumeWriteOptions& options = {});

// Reads a tetrahedral mesh:
//   .vtu  VTK_TETRA cells with "region" (else "CellEntityIds", else 0) and VTK_TRIANGLE cells
//         as boundary triangles with "face_id" (else "CellEntityIds", else 0); other cells ignored.
//   .mesh Medit ASCII Vertices, Triangles (boundary, ref = face id), Tetrahedra (ref = region).
//   .msh  Gmsh MSH 4.1, ASCII or binary (either byte order): type 4 tetrahedra and type 2
//         triangles; the label is the first physical tag of the element's entity, else the entity
//         tag; other elements ignored (in a binary file, a type unknown to the reader is refused).
// Orientation is not checked (TetMesh::validate does); index ranges are.
TetMesh read_volume(const std::filesystem::path& path);

std::vector<std::string> supported_volume_extensions();

// ----- OpenFOAM ------------------------------------------------------------------------------

struct OpenFoamPatch {
  std::string name;     // VolumeWriteOptions::face_names, else "face_<id>"
  std::string type;     // "wall" when the name contains "wall", else "patch"
  std::int32_t face_id = 0;
  std::size_t face_count = 0;
  std::size_t start_face = 0;
  double area_mm2 = 0.0;
};

struct OpenFoamReport {
  std::size_t point_count = 0;
  std::size_t cell_count = 0;
  std::size_t face_count = 0;
  std::size_t internal_face_count = 0;
  std::vector<OpenFoamPatch> patches;                              // in face-id order
  std::vector<std::pair<std::string, std::size_t>> cell_zones;     // name, cell count; in region order
  // name, face count; one per face id on internal faces (a surface inside the volume), in face-id order
  std::vector<std::pair<std::string, std::size_t>> face_zones;
};

// Writes an OpenFOAM case's mesh, <case_directory>/constant/polyMesh/{points, faces, owner,
// neighbour, boundary, cellZones, and faceZones when a surface lies inside}, ASCII with FoamFile headers, coordinates in millimetres
// like every anatomesh output (OpenFOAM's transformPoints -scale converts them to metres).
// Every tetrahedron is a cell; a triangle of two cells is an internal face (so a material
// interface is internal, its regions are told apart by the cell zones), a triangle of one
// cell is a boundary face in the patch of its boundary triangle's face id.  Faces are in
// OpenFOAM's upper-triangular order (internal faces by owner, then neighbour; then the
// boundary faces patch by patch) and point out of their owner, the lower-numbered cell.
// Patches are named from options.face_names (else "face_<id>"), of type wall when the name
// contains "wall"; one cellZone per region, named from options.region_names (else
// "region_<id>"); a boundary triangle inside the volume (an internal face: a shell within a
// region, an interface between two) is in the faceZone of its face id, named as its patch
// would be, so no face id is lost.  The polyMesh folder appears complete or not at all (written under a
// temporary name and renamed; a previous polyMesh is replaced only then).  Minimal
// <case_directory>/system/{controlDict, fvSchemes, fvSolution} are written where missing,
// because OpenFOAM's tools (checkMesh) do not open a case without them.
// Throws Error naming the folder on an invalid mesh (negative tetrahedron, a triangle of
// three cells, an outer face that is not a boundary triangle), a name that is not an
// OpenFOAM word, two face ids or regions with the same name, or an I/O failure.
OpenFoamReport write_openfoam(const TetMesh& mesh, const std::filesystem::path& case_directory,
                              const VolumeWriteOptions& options = {});

// ----- pre-flight findings -------------------------------------------------------------------

// Writes the given triangles of `positions` / `triangles` (e.g. those a volume pre-flight
// check refused) as a VTK .vtp polydata, with cell arrays "surface_triangle" (the index in
// `triangles`) and "problems" (the caller's bit set), so a user can open and inspect them.
// Written atomically; throws Error naming the file.
void write_flagged_triangles(const std::vector<Vector3>& positions, const std::vector<std::array<std::uint32_t, 3>>& triangles,
                             const std::vector<std::pair<std::uint32_t, std::uint32_t>>& flagged,
                             const std::filesystem::path& path);

}  // namespace anatomesh
