// Topology and orientation checks of a triangle surface: counts, closedness, manifoldness,
// Euler characteristic and genus, orientation, enclosed volume, degenerate and duplicate triangles.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <utility>
#include <vector>

#include "anatomesh/core/surface_mesh.h"

namespace anatomesh {

// Everything is computed from the live triangles' vertex lists and the vertex positions
// alone; the mesh's own adjacency (opposite corners, tags) is not trusted, so the check
// also works on a mesh assembled with the low-level editing calls.
struct SurfaceCheckReport {
  std::size_t vertex_count = 0;               // vertices referenced by live triangles
  std::size_t triangle_count = 0;             // live triangles
  std::size_t edge_count = 0;                 // distinct undirected edges
  std::size_t boundary_edge_count = 0;        // edges of exactly one triangle
  std::size_t non_manifold_edge_count = 0;    // edges of three or more triangles
  // Vertices whose triangles form more than one fan (pinch points) or that lie on a
  // non-manifold edge.
  std::size_t non_manifold_vertex_count = 0;
  std::size_t component_count = 0;            // connected through shared edges
  long euler_characteristic = 0;              // V - E + F over the whole mesh
  // Sum over components of g = (2 - chi - b) / 2 (b = boundary loops of the component);
  // -1 when the surface is not manifold or not consistently oriented, where the formula
  // does not apply.  For a closed surface this is the usual genus.
  int genus = 0;
  bool closed = false;                 // at least one triangle and no boundary edge
  bool manifold = false;               // no non-manifold edge and no non-manifold vertex
  bool consistently_oriented = false;  // every two-triangle edge is crossed in opposite directions
  // Consistently oriented, at least one closed component, positive total volume, and every
  // closed component faces out of the object: positive signed volume (normals (p1-p0)x(p2-p0)
  // point out of the space it encloses), or negative volume as the wall of a cavity, checked
  // by the winding number of the whole surface just behind its largest triangle being 1.
  bool outward = false;
  std::size_t cavity_count = 0;        // closed components of negative volume (walls of cavities)
  // Sum of the signed volumes of the closed components, i.e. the integral of the winding
  // number: nested outward shells count their overlap twice.
  double enclosed_volume_mm3 = 0.0;
  double area_mm2 = 0.0;
  // Zero area (exactly collinear corners, decided with an exact predicate) or a
  // repeated vertex.
  std::size_t degenerate_triangle_count = 0;
  // Triangles with the same three vertices (in any order) as an earlier triangle.
  std::size_t duplicate_triangle_count = 0;

  // The first few offending elements (up to kExampleCount each, in id order), so that
  // error messages can name them.  Edges are (smaller, larger) vertex slot indices;
  // triangles are slot indices; a duplicate is listed by its later copy.
  static constexpr std::size_t kExampleCount = 10;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> boundary_edge_examples;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> non_manifold_edge_examples;
  std::vector<std::uint32_t> non_manifold_vertex_examples;
  std::vector<std::uint32_t> degenerate_triangle_examples;
  std::vector<std::uint32_t> duplicate_triangle_examples;
};

SurfaceCheckReport check_surface(const SurfaceMesh& mesh);
// The same checks over a triangle list (indices into positions; the examples name triangles by
// their place in it), for a file no SurfaceMesh can hold: crossed orientation, an edge of three
// triangles. Throws Error on an index out of range.
SurfaceCheckReport check_surface(std::span<const Vector3> positions, std::span<const TriangleVertices> triangles);

// Area of the live triangles of each label (mm²), for the promise that a stage keeps every label's
// (face id's) area.
std::map<std::int32_t, double> area_per_label(const SurfaceMesh& mesh);

}  // namespace anatomesh
