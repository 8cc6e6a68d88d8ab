// Point sets from 3D scanners, and reading them: PLY, XYZ, PTS and OFF point files.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "anatomesh/core/vector3.h"

namespace anatomesh {

// Scanned points, optionally with one normal per point (unit length not required; the
// reconstruction normalises them).  `source` names where the points came from, for messages.
struct PointCloud {
  std::vector<Vector3> positions;
  std::vector<Vector3> normals;  // empty, or one per position
  std::string source = "point cloud";

  bool has_normals() const { return !normals.empty() && normals.size() == positions.size(); }
};

// Reads a point set; the format follows the extension (case-insensitive):
//   .ply  ascii, binary_little_endian, binary_big_endian; element vertex with x, y, z (and
//         nx, ny, nz when all three are present) of any scalar type; other vertex properties
//         and every other element (faces, edges, a `face 0` element) are ignored.
//   .xyz  one point per line: "x y z" or "x y z nx ny nz" (the same column count on every line);
//         blank lines and lines starting with '#' are skipped.
//   .pts  an optional first line holding the point count, then "x y z" per line followed by any
//         extra columns (intensity, r g b), which are ignored.
//   .off  OFF / NOFF / COFF header, then the vertex records (NOFF: with normals); faces are ignored.
// Throws Error naming the file, and the line (text formats) or the element, on a missing file,
// an unknown extension, a malformed or truncated record, or a count that disagrees with the data.
// NaN coordinates are read as they are; reconstruct_surface rejects them naming the point.
PointCloud read_point_cloud(const std::filesystem::path& path);

// True for .xyz and .pts files, and for .ply / .off files whose header declares no faces (a
// PLY without a face element or with `element face 0`); false for anything else, also when the
// file cannot be read (the reader then reports why).
bool is_point_cloud_file(const std::filesystem::path& path);

// Writes .xyz (with normals when present; 17 significant digits) or binary little-endian .ply
// (double x y z [nx ny nz], `element face 0`), atomically.  Throws Error naming the file on an
// unknown extension or an I/O failure.
void write_point_cloud(const PointCloud& cloud, const std::filesystem::path& path);

}  // namespace anatomesh
