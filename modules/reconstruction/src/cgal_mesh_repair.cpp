// From the triangle soup a reconstruction returns to a manifold, consistently oriented mesh,
// with its holes measured and, when asked, filled (Liepa 2003: triangulate, refine, fair), all
// through CGAL's Polygon_mesh_processing.  Reconstructions may emit pinch vertices, edges of
// three triangles and inconsistently oriented fans; SurfaceMesh::from_triangles rightly refuses
// those, so they are repaired here and counted in the report.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <iterator>
#include <map>
#include <vector>

#include "cgal_stages.h"

namespace anatomesh::reconstruction_detail {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Halfedge = Mesh::Halfedge_index;
using Face = Mesh::Face_index;
namespace PMP = CGAL::Polygon_mesh_processing;

// Components smaller than this fraction of the largest are slivers of noise, not objects.
constexpr double kSmallComponentFraction = 0.01;

}  // namespace

TriangleSoup repair_triangle_soup(TriangleSoup soup, const RepairOptions& options, ReconstructionReport& report) {
  std::vector<Point> points;
  points.reserve(soup.points.size());
  for (const Vector3& p : soup.points) points.emplace_back(p.x, p.y, p.z);
  std::vector<std::vector<std::size_t>> polygons;
  polygons.reserve(soup.triangles.size());
  std::size_t degenerate = 0;
  for (const auto& t : soup.triangles) {
    // Exactly collinear corners (or a repeated one) have no normal and no orientation.
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0] || CGAL::collinear(points[t[0]], points[t[1]], points[t[2]])) {
      ++degenerate;
      continue;
    }
    polygons.push_back({t[0], t[1], t[2]});
  }
  const std::size_t before_soup_repair = polygons.size();
  // Merges duplicate points, drops duplicate triangles and points no triangle uses.
  PMP::repair_polygon_soup(points, polygons);
  degenerate += before_soup_repair - polygons.size();
  report.degenerate_triangles_removed = degenerate;
  // Orients every triangle consistently with its neighbours; where that is impossible (an edge
  // of three triangles, a Moebius-like fan) it duplicates the points so that the pieces separate.
  const std::size_t points_before_orientation = points.size();
  PMP::orient_polygon_soup(points, polygons);
  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  // Pinch vertices (two fans meeting at one point) become one vertex per fan.
  const std::size_t pinches = PMP::duplicate_non_manifold_vertices(mesh);
  report.non_manifold_vertices_split = (points.size() - points_before_orientation) + pinches;

  // Components: keep the largest, or every one that is not a sliver of it.
  auto component = mesh.add_property_map<Face, std::size_t>("f:component", 0).first;
  const std::size_t component_count = PMP::connected_components(mesh, component);
  report.components_found = component_count;
  std::vector<std::size_t> component_size(component_count, 0);
  for (const Face f : mesh.faces()) ++component_size[component[f]];
  const std::size_t largest = component_count == 0
                                  ? 0
                                  : static_cast<std::size_t>(std::max_element(component_size.begin(), component_size.end()) -
                                                             component_size.begin());
  std::vector<std::size_t> keep;
  for (std::size_t c = 0; c < component_count; ++c) {
    const bool kept = options.largest_component
                          ? c == largest
                          : static_cast<double>(component_size[c]) >= kSmallComponentFraction * static_cast<double>(component_size[largest]);
    if (kept) {
      keep.push_back(c);
    } else {
      report.triangles_removed += component_size[c];
    }
  }
  report.components_removed = component_count - keep.size();
  if (keep.size() < component_count) PMP::keep_connected_components(mesh, keep, component);
  mesh.remove_property_map(component);
  mesh.collect_garbage();
  report.triangles_removed += degenerate;

  // Boundary loops, measured before any filling.
  std::vector<Halfedge> loops;
  PMP::extract_boundary_cycles(mesh, std::back_inserter(loops));
  report.holes.clear();
  for (const Halfedge start : loops) {
    HoleReport hole;
    for (const Halfedge h : CGAL::halfedges_around_face(start, mesh)) {
      ++hole.edge_count;
      hole.perimeter_mm += std::sqrt(CGAL::squared_distance(mesh.point(mesh.source(h)), mesh.point(mesh.target(h))));
    }
    report.holes.push_back(hole);
  }
  if (options.fill_holes) {
    for (std::size_t i = 0; i < loops.size(); ++i) {
      std::vector<Face> added_faces;
      std::vector<Mesh::Vertex_index> added_vertices;
      // Refinement matches the density of the surroundings; fairing minimises curvature
      // variation so that the patch continues the surface instead of spanning it flat.
      const auto result = PMP::triangulate_refine_and_fair_hole(mesh, loops[i], std::back_inserter(added_faces),
                                                                std::back_inserter(added_vertices));
      (void)result;  // a failed fairing still leaves the refined triangulation, which closes the hole
      if (!added_faces.empty()) {
        report.holes[i].filled = true;
        ++report.holes_filled;
        report.hole_triangles_added += added_faces.size();
      }
    }
    mesh.collect_garbage();
  }

  TriangleSoup result;
  std::vector<std::uint32_t> index(mesh.number_of_vertices(), 0);
  result.points.reserve(mesh.number_of_vertices());
  for (const Mesh::Vertex_index v : mesh.vertices()) {
    index[v] = static_cast<std::uint32_t>(result.points.size());
    const Point& p = mesh.point(v);
    result.points.push_back({p.x(), p.y(), p.z()});
  }
  result.triangles.reserve(mesh.number_of_faces());
  for (const Face f : mesh.faces()) {
    std::array<std::uint32_t, 3> triangle{};
    int corner = 0;
    for (const Mesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (corner < 3) triangle[static_cast<std::size_t>(corner)] = index[v];
      ++corner;
    }
    if (corner == 3) result.triangles.push_back(triangle);
  }
  return result;
}

}  // namespace anatomesh::reconstruction_detail
