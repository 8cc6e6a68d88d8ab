// Poisson surface reconstruction (Kazhdan, Bolitho & Hoppe 2006) through CGAL: an indicator
// function whose gradient matches the oriented normals is solved on a refined Delaunay
// triangulation (Eigen's sparse solver) and its level set is meshed by CGAL's surface mesher,
// which yields a closed, manifold surface.  Its own translation unit: the heaviest CGAL code here.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/facets_in_complex_2_to_triangle_mesh.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/Poisson_reconstruction_function.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_default_triangulation_3.h>
#include <CGAL/make_surface_mesh.h>
#include <CGAL/property_map.h>

#include <cmath>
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
using ImplicitFunction = CGAL::Poisson_reconstruction_function<Kernel>;
using SurfaceTriangulation = CGAL::Surface_mesher::Surface_mesh_default_triangulation_3_generator<Kernel>::Type;
using ComplexInTriangulation = CGAL::Surface_mesh_complex_2_in_triangulation_3<SurfaceTriangulation>;
using ImplicitSurface = CGAL::Implicit_surface_3<Kernel, ImplicitFunction>;

}  // namespace

TriangleSoup poisson_reconstruction(const std::vector<Vector3>& points, const std::vector<Vector3>& normals, double spacing,
                                    double distance_spacing_factor) {
  std::vector<PointWithNormal> cgal_points(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    cgal_points[i] = {Point(points[i].x, points[i].y, points[i].z), Direction(normals[i].x, normals[i].y, normals[i].z)};
  }
  // The steps of CGAL's poisson_surface_reconstruction_delaunay, taken one by one so that each
  // failure is an error here: that function converts an empty complex without looking, and a
  // sparse cloud (a sphere of 100 points) crashed it there.
  ImplicitFunction function(cgal_points.begin(), cgal_points.end(), CGAL::First_of_pair_property_map<PointWithNormal>(),
                            CGAL::Second_of_pair_property_map<PointWithNormal>());
  if (!function.compute_implicit_function()) {
    throw Error("Poisson reconstruction failed: the linear solver did not converge (are the normals oriented?)");
  }
  const Point inner_point = function.get_inner_point();
  if (!(function(inner_point) < 0.0)) {
    throw Error("Poisson reconstruction failed: the implicit function has no inside (too few points, or normals not oriented "
                "consistently)");
  }
  const Kernel::Sphere_3 bounding_sphere = function.bounding_sphere();
  const double radius = std::sqrt(CGAL::to_double(bounding_sphere.squared_radius()));
  // As CGAL's function: the mesher works in a sphere of 5 radii around the inner point, and
  // bisects the level set to a thousandth of the distance bound.
  const double mesher_radius = 5.0 * radius;
  const double bisection_error = distance_spacing_factor * spacing / 1000.0;
  const ImplicitSurface surface(function, Kernel::Sphere_3(inner_point, mesher_radius * mesher_radius), bisection_error / mesher_radius);
  // Surface mesher criteria as CGAL recommends: triangles' angles of at least 20 degrees, radii
  // below 30 spacings, and a distance to the implicit surface below `factor` spacings.
  const CGAL::Surface_mesh_default_criteria_3<SurfaceTriangulation> criteria(20.0, 30.0 * spacing, distance_spacing_factor * spacing);
  SurfaceTriangulation triangulation;
  ComplexInTriangulation complex(triangulation);
  CGAL::make_surface_mesh(complex, surface, criteria, CGAL::Manifold_with_boundary_tag());
  if (complex.number_of_facets() == 0) {
    throw Error("Poisson reconstruction found no surface: its level set has no triangle (too few points for the spacing, "
                "or normals not oriented consistently)");
  }
  Mesh mesh;
  CGAL::facets_in_complex_2_to_triangle_mesh(complex, mesh);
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
