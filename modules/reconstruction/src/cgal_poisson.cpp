// Poisson surface reconstruction (Kazhdan, Bolitho & Hoppe 2006) through CGAL: an indicator
// function whose gradient matches the oriented normals is solved on a refined Delaunay
// triangulation (Eigen's sparse solver) and its level set is meshed by CGAL's surface mesher,
// which yields a closed, manifold surface.  Its own translation unit: the heaviest CGAL code here.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/poisson_surface_reconstruction.h>
#include <CGAL/property_map.h>

#include <utility>
#include <vector>

#include "anatomesh/core/error.h"
#include "cgal_stages.h"

namespace anatomesh::reconstruction_detail {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Direction = Kernel::Vector_3;
using PointWithNormal = std::pair<Point, Direction>;
using Mesh = CGAL::Surface_mesh<Point>;

}  // namespace

TriangleSoup poisson_reconstruction(const std::vector<Vector3>& points, const std::vector<Vector3>& normals, double spacing,
                                    double distance_spacing_factor) {
  std::vector<PointWithNormal> cgal_points(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    cgal_points[i] = {Point(points[i].x, points[i].y, points[i].z), Direction(normals[i].x, normals[i].y, normals[i].z)};
  }
  Mesh mesh;
  // Surface mesher criteria as CGAL recommends: triangles' angles of at least 20 degrees, radii
  // below 30 spacings, and a distance to the implicit surface below `factor` spacings.
  const bool success = CGAL::poisson_surface_reconstruction_delaunay(
      cgal_points.begin(), cgal_points.end(), CGAL::First_of_pair_property_map<PointWithNormal>(),
      CGAL::Second_of_pair_property_map<PointWithNormal>(), mesh, spacing, 20.0, 30.0, distance_spacing_factor);
  if (!success) throw Error("Poisson reconstruction failed: the linear solver did not converge (are the normals oriented?)");
  TriangleSoup soup;
  std::vector<std::uint32_t> index(mesh.number_of_vertices() + mesh.number_of_removed_vertices(), 0);
  for (const Mesh::Vertex_index v : mesh.vertices()) {
    index[v] = static_cast<std::uint32_t>(soup.points.size());
    const Point& p = mesh.point(v);
    soup.points.push_back({p.x(), p.y(), p.z()});
  }
  for (const Mesh::Face_index f : mesh.faces()) {
    std::array<std::uint32_t, 3> triangle{};
    int corner = 0;
    for (const Mesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (corner < 3) triangle[static_cast<std::size_t>(corner)] = index[v];
      ++corner;
    }
    if (corner == 3) soup.triangles.push_back(triangle);
  }
  return soup;
}

}  // namespace anatomesh::reconstruction_detail
