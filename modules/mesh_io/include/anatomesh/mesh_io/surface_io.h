// Reading and writing triangle surfaces: STL, OBJ, PLY, OFF, VTK polydata (.vtp, .vtk) and
// ASCII Medit (.mesh), chosen by file extension.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "anatomesh/core/surface_mesh.h"

namespace anatomesh {

struct SurfaceReadOptions {
  // Name of the VTP/VTK cell-data array used as the triangle label.  Empty: the first present
  // of "ModelFaceID", "CellEntityIds", "label", "labels", "RegionId"; none present: all 0.
  // A named array that is absent is an error.
  std::string label_array;
  // STL only: vertices closer than this (mm, >= 0) are merged; 0 = exact coincidence only.
  double merge_tolerance = 0.0;
};

// Reads a surface; the format is chosen by the extension (case-insensitive):
//   .stl   ASCII or binary (detected by content); coincident vertices are merged, triangles
//          that merging collapses are dropped; in a multi-solid ASCII file the label is the
//          solid's index (0, 1, ...), otherwise labels are 0.
//   .obj   v / f records; polygons fan-triangulated; "f 1/2/3", "f 1//3" and negative
//          (relative) indices; labels 0.
//   .ply   ascii, binary_little_endian, binary_big_endian; vertex x, y, z of any numeric type;
//          face list "vertex_indices" (or "vertex_index") with any integer count/index types;
//          optional per-face "label" / "face_id" / "ModelFaceID"; other properties ignored.
//   .off   OFF (also COFF/NOFF headers); extra per-vertex or per-face values ignored; labels 0.
//   .vtp, .vtk  VTK XML / legacy polydata; polygons and strips triangulated; the label array
//          is chosen as in SurfaceReadOptions::label_array.
//   .mesh  ASCII Medit: Vertices and Triangles (ref = label), Quadrilaterals split in two;
//          every other section (Edges, Corners, Ridges, Tetrahedra, ...) is ignored.
// Unreferenced vertices are dropped.  Throws Error naming the file (and the line or element)
// on a missing file, an unknown extension, truncated or malformed data, out-of-range indices,
// a file without triangles, or topology SurfaceMesh::from_triangles refuses.
SurfaceMesh read_surface(const std::filesystem::path& path, const SurfaceReadOptions& options = {});

// A surface file's triangles as read_surface reads them (indices checked), before
// SurfaceMesh::from_triangles builds their adjacency: what `info` checks in a file whose topology
// no SurfaceMesh can hold (crossed orientation, an edge of three triangles).
struct SurfaceTriangles {
  std::vector<Vector3> positions;
  std::vector<TriangleVertices> triangles;
  std::vector<std::int32_t> labels;
};
SurfaceTriangles read_surface_triangles(const std::filesystem::path& path, const SurfaceReadOptions& options = {});

// Writes the live elements of `mesh`, renumbered, atomically (see write_file_atomically):
//   .stl binary (no labels); .obj with the labels as groups label_N (a label's triangles written
//   together, one group each); .ply binary little-endian with double x, y, z
//   and an int "label" per face; .off (no labels); .vtp and .vtk (legacy binary) with the
//   labels as cell arrays "label" and "ModelFaceID" (so SimVascular-style tools find them);
//   .mesh Medit ASCII, MeshVersionFormatted 2, vertices with ref 0, triangles with ref = label.
// Throws Error naming the file on an unknown extension, an empty mesh or an I/O failure.
void write_surface(const SurfaceMesh& mesh, const std::filesystem::path& path);

// Extensions read_surface / write_surface accept, lower case with the dot: ".stl", ...
std::vector<std::string> supported_surface_extensions();
// Whether the format `path` names keeps triangle labels (all but STL and OFF).
bool surface_format_keeps_labels(const std::filesystem::path& path);

}  // namespace anatomesh
