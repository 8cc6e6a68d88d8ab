// The triangles a check flagged, as a small VTK XML PolyData file (ASCII, written by hand:
// a few hundred cells do not need VTK), so a user can open them over the surface in ParaView.
#include <algorithm>
#include <map>

#include "anatomesh/mesh_io/atomic_file.h"
#include "anatomesh/mesh_io/volume_io.h"
#include "text_io.h"

namespace anatomesh {

using namespace mesh_io_detail;

void write_flagged_triangles(const std::vector<Vector3>& positions, const std::vector<std::array<std::uint32_t, 3>>& triangles,
                             const std::vector<std::pair<std::uint32_t, std::uint32_t>>& flagged,
                             const std::filesystem::path& path) {
  if (lower_extension(path) != ".vtp") fail(path, "flagged triangles are written as .vtp");
  // Only the points the flagged triangles use, renumbered in first-use order.
  std::map<std::uint32_t, std::uint32_t> renumbered;
  std::vector<std::uint32_t> used;
  for (const auto& [triangle, problems] : flagged) {
    if (triangle >= triangles.size()) fail(path, "flagged triangle " + std::to_string(triangle) + " does not exist");
    for (std::uint32_t v : triangles[triangle]) {
      if (v >= positions.size()) fail(path, "triangle " + std::to_string(triangle) + " references point " + std::to_string(v));
      if (renumbered.emplace(v, static_cast<std::uint32_t>(used.size())).second) used.push_back(v);
    }
  }
  std::string out = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n";
  out += "<Piece NumberOfPoints=\"" + std::to_string(used.size()) + "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" +
         std::to_string(flagged.size()) + "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::uint32_t v : used) {
    append_point(out, positions[v]);
    out += '\n';
  }
  out += "</DataArray>\n</Points>\n<Polys>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& [triangle, problems] : flagged) {
    for (std::uint32_t v : triangles[triangle]) {
      append_integer(out, renumbered.at(v));
      out += ' ';
    }
    out += '\n';
  }
  out += "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 1; i <= flagged.size(); ++i) {
    append_integer(out, static_cast<std::int64_t>(3 * i));
    out += '\n';
  }
  out += "</DataArray>\n</Polys>\n<CellData>\n<DataArray type=\"UInt32\" Name=\"surface_triangle\" format=\"ascii\">\n";
  for (const auto& entry : flagged) {
    append_integer(out, entry.first);
    out += '\n';
  }
  out += "</DataArray>\n<DataArray type=\"UInt32\" Name=\"problems\" format=\"ascii\">\n";
  for (const auto& entry : flagged) {
    append_integer(out, entry.second);
    out += '\n';
  }
  out += "</DataArray>\n</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  write_file_atomically(path, [&](const std::filesystem::path& temporary) { write_whole_file(temporary, out); });
}

}  // namespace anatomesh
