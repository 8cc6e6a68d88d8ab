// Reading and writing tetrahedral meshes with region and boundary-face labels: VTK .vtu,
// Medit .mesh and Gmsh MSH 4.1 (.msh).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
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
//   .msh  Gmsh MSH 4.1 ASCII: type 4 tetrahedra and type 2 triangles; the label is the first
//         physical tag of the element's entity, else the entity tag; other elements ignored.
// Orientation is not checked (TetMesh::validate does); index ranges are.
TetMesh read_volume(const std::filesystem::path& path);

std::vector<std::string> supported_volume_extensions();

}  // namespace anatomesh
