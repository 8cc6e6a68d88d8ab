// Compares the boundary triangles of a tetrahedral mesh with a surface, exactly and independently
// of how the volume was made.
#include "anatomesh/verification/volume_boundary.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include "mesh_arrays.h"

namespace anatomesh {
namespace {

using Face = std::array<std::uint32_t, 3>;

Face sorted_face(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  Face face{a, b, c};
  std::sort(face.begin(), face.end());
  return face;
}

bool position_less(const Vector3& a, const Vector3& b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); }

// A triangle as its three corner positions in lexicographic order, plus its label.
struct GeometricTriangle {
  std::array<Vector3, 3> corners;
  std::int32_t label;
  std::uint32_t index;  // triangle slot (surface) or boundary triangle index (volume)
};

GeometricTriangle make_geometric(Vector3 a, Vector3 b, Vector3 c, std::int32_t label, std::uint32_t index) {
  std::array<Vector3, 3> corners{a, b, c};
  std::sort(corners.begin(), corners.end(), position_less);
  return {corners, label, index};
}

bool same_corners(const GeometricTriangle& x, const GeometricTriangle& y) { return x.corners == y.corners; }

bool corners_less(const GeometricTriangle& x, const GeometricTriangle& y) {
  return std::lexicographical_compare(x.corners.begin(), x.corners.end(), y.corners.begin(), y.corners.end(),
                                      position_less);
}

bool geometric_less(const GeometricTriangle& x, const GeometricTriangle& y) {
  if (corners_less(x, y)) return true;
  if (corners_less(y, x)) return false;
  return x.label < y.label;
}

std::string describe(const GeometricTriangle& t) {
  char text[256];
  std::snprintf(text, sizeof(text), "(label %d, corners (%.9g, %.9g, %.9g) (%.9g, %.9g, %.9g) (%.9g, %.9g, %.9g))",
                t.label, t.corners[0].x, t.corners[0].y, t.corners[0].z, t.corners[1].x, t.corners[1].y,
                t.corners[1].z, t.corners[2].x, t.corners[2].y, t.corners[2].z);
  return text;
}

std::string face_text(const Face& face) {
  return "(" + std::to_string(face[0]) + ", " + std::to_string(face[1]) + ", " + std::to_string(face[2]) + ")";
}

// The first element of `items` (sorted by geometric_less) with the corners of `key`, or nullptr.
const GeometricTriangle* find_corners(const std::vector<GeometricTriangle>& items, const GeometricTriangle& key) {
  const auto found = std::lower_bound(items.begin(), items.end(), key, corners_less);
  return found != items.end() && same_corners(*found, key) ? &*found : nullptr;
}

}  // namespace

std::string compare_volume_boundary(const TetMesh& volume, const SurfaceMesh& surface) {
  const std::size_t point_count = volume.points.size();
  if (volume.boundary_labels.size() != volume.boundary_triangles.size()) {
    return "volume has " + std::to_string(volume.boundary_triangles.size()) + " boundary triangles but " +
           std::to_string(volume.boundary_labels.size()) + " boundary labels";
  }
  for (std::size_t t = 0; t < volume.tetrahedra.size(); ++t) {
    for (std::uint32_t v : volume.tetrahedra[t]) {
      if (v >= point_count) return "volume tetrahedron " + std::to_string(t) + " references point " + std::to_string(v) + " of " + std::to_string(point_count);
    }
  }
  for (std::size_t b = 0; b < volume.boundary_triangles.size(); ++b) {
    for (std::uint32_t v : volume.boundary_triangles[b]) {
      if (v >= point_count) return "volume boundary triangle " + std::to_string(b) + " references point " + std::to_string(v) + " of " + std::to_string(point_count);
    }
  }

  // Faces of the tetrahedra with their multiplicity: 1 on the hull, 2 inside, never more.
  std::vector<Face> faces;
  faces.reserve(4 * volume.tetrahedra.size());
  for (const auto& tet : volume.tetrahedra) {
    faces.push_back(sorted_face(tet[1], tet[2], tet[3]));
    faces.push_back(sorted_face(tet[0], tet[2], tet[3]));
    faces.push_back(sorted_face(tet[0], tet[1], tet[3]));
    faces.push_back(sorted_face(tet[0], tet[1], tet[2]));
  }
  std::sort(faces.begin(), faces.end());
  std::vector<Face> boundary_faces;
  boundary_faces.reserve(volume.boundary_triangles.size());
  for (const auto& t : volume.boundary_triangles) boundary_faces.push_back(sorted_face(t[0], t[1], t[2]));
  std::vector<Face> sorted_boundary(boundary_faces);
  std::sort(sorted_boundary.begin(), sorted_boundary.end());
  for (std::size_t begin = 0; begin < faces.size();) {
    std::size_t end = begin + 1;
    while (end < faces.size() && faces[end] == faces[begin]) ++end;
    if (end - begin > 2) {
      return "volume face " + face_text(faces[begin]) + " belongs to " + std::to_string(end - begin) + " tetrahedra";
    }
    if (end - begin == 1 && !std::binary_search(sorted_boundary.begin(), sorted_boundary.end(), faces[begin])) {
      return "volume face " + face_text(faces[begin]) + " is on the hull of the tetrahedra but is not a boundary triangle";
    }
    begin = end;
  }
  for (std::size_t b = 0; b < boundary_faces.size(); ++b) {
    if (!std::binary_search(faces.begin(), faces.end(), boundary_faces[b])) {
      return "volume boundary triangle " + std::to_string(b) + " " + face_text(boundary_faces[b]) +
             " is not a face of any tetrahedron";
    }
  }

  // The boundary against the surface, as multisets of labelled position triangles.
  std::vector<GeometricTriangle> from_volume, from_surface;
  from_volume.reserve(volume.boundary_triangles.size());
  for (std::size_t b = 0; b < volume.boundary_triangles.size(); ++b) {
    const auto& t = volume.boundary_triangles[b];
    from_volume.push_back(make_geometric(volume.points[t[0]], volume.points[t[1]], volume.points[t[2]],
                                         volume.boundary_labels[b], static_cast<std::uint32_t>(b)));
  }
  const auto live = verification_detail::live_triangles(surface);
  from_surface.reserve(live.ids.size());
  for (std::size_t f = 0; f < live.ids.size(); ++f) {
    const auto& t = live.vertices[f];
    from_surface.push_back(make_geometric(surface.position(VertexId(t[0])), surface.position(VertexId(t[1])),
                                          surface.position(VertexId(t[2])), surface.label(TriangleId(live.ids[f])),
                                          live.ids[f]));
  }
  std::sort(from_volume.begin(), from_volume.end(), geometric_less);
  std::sort(from_surface.begin(), from_surface.end(), geometric_less);
  std::size_t i = 0, j = 0;
  while (i < from_volume.size() || j < from_surface.size()) {
    const bool volume_left = i < from_volume.size();
    const bool surface_left = j < from_surface.size();
    if (volume_left && surface_left && !geometric_less(from_volume[i], from_surface[j]) &&
        !geometric_less(from_surface[j], from_volume[i])) {
      ++i;
      ++j;
      continue;
    }
    if (surface_left && (!volume_left || geometric_less(from_surface[j], from_volume[i]))) {
      const GeometricTriangle& missing = from_surface[j];
      if (const GeometricTriangle* other = find_corners(from_volume, missing)) {
        return "surface triangle " + std::to_string(missing.index) + " has label " + std::to_string(missing.label) +
               " but the volume boundary triangle " + std::to_string(other->index) + " at its place has label " +
               std::to_string(other->label);
      }
      return "surface triangle " + std::to_string(missing.index) + " " + describe(missing) +
             " is not a boundary triangle of the volume (" + std::to_string(from_volume.size()) +
             " boundary triangles for " + std::to_string(from_surface.size()) + " surface triangles)";
    }
    const GeometricTriangle& extra = from_volume[i];
    if (const GeometricTriangle* other = find_corners(from_surface, extra)) {
      return "volume boundary triangle " + std::to_string(extra.index) + " has label " + std::to_string(extra.label) +
             " but the surface triangle " + std::to_string(other->index) + " at its place has label " +
             std::to_string(other->label);
    }
    return "volume boundary triangle " + std::to_string(extra.index) + " " + describe(extra) +
           " is not a triangle of the surface (" + std::to_string(from_volume.size()) + " boundary triangles for " +
           std::to_string(from_surface.size()) + " surface triangles)";
  }
  return {};
}

}  // namespace anatomesh
