// Tests of the G1 geometric support: interpolation of vertices and normals, tangent-plane
// continuity across every smooth edge, C0 ridges, convergence to analytic surfaces under
// refinement, the shared edge curves, closest-point projection (with walking) and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "anatomesh/core/topology.h"
#include "anatomesh/features/detect_features.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/support/geometric_support.h"
#include "test_support.h"

namespace anatomesh {
namespace {

using testing::expect_error;
using testing::make_cube;
using testing::make_grid;
using testing::make_icosphere;
using testing::make_torus;

const double kPi = std::acos(-1.0);

double angle_between(const Vector3& a, const Vector3& b) { return std::atan2(norm(cross(a, b)), dot(a, b)); }

// A closed cylinder of radius r along z from -half_height to half_height: `around` segments,
// `along` rows of quads on the side, each flat cap a fan of rings (so its triangles stay well shaped).
SurfaceMesh make_capped_cylinder(int around, int along, double radius, double half_height) {
  std::vector<Vector3> points;
  std::vector<TriangleVertices> triangles;
  auto ring_point = [&](int i, double ring_radius, double z) {
    const double angle = 2.0 * kPi * i / around;
    return Vector3{ring_radius * std::cos(angle), ring_radius * std::sin(angle), z};
  };
  for (int j = 0; j <= along; ++j)
    for (int i = 0; i < around; ++i) points.push_back(ring_point(i, radius, -half_height + 2.0 * half_height * j / along));
  auto side = [&](int i, int j) { return static_cast<std::uint32_t>(j * around + (i + around) % around); };
  for (int j = 0; j < along; ++j)
    for (int i = 0; i < around; ++i) {
      triangles.push_back({side(i, j), side(i + 1, j), side(i + 1, j + 1)});
      triangles.push_back({side(i, j), side(i + 1, j + 1), side(i, j + 1)});
    }
  // Caps: rings at radius r·k/rings, the outermost being the side's end row; the centre a vertex.
  const int rings = std::max(1, around / 8);
  for (int cap = 0; cap < 2; ++cap) {
    const double z = cap == 0 ? -half_height : half_height;
    std::vector<std::uint32_t> previous;  // the ring outside the current one
    for (int i = 0; i < around; ++i) previous.push_back(side(i, cap == 0 ? 0 : along));
    for (int k = rings - 1; k >= 1; --k) {
      std::vector<std::uint32_t> ring;
      for (int i = 0; i < around; ++i) {
        points.push_back(ring_point(i, radius * k / rings, z));
        ring.push_back(static_cast<std::uint32_t>(points.size() - 1));
      }
      for (int i = 0; i < around; ++i) {
        const int n = (i + 1) % around;
        if (cap == 1) {
          triangles.push_back({ring[i], previous[i], previous[n]});
          triangles.push_back({ring[i], previous[n], ring[n]});
        } else {
          triangles.push_back({ring[i], previous[n], previous[i]});
          triangles.push_back({ring[i], ring[n], previous[n]});
        }
      }
      previous = ring;
    }
    points.push_back({0.0, 0.0, z});
    const auto centre = static_cast<std::uint32_t>(points.size() - 1);
    for (int i = 0; i < around; ++i) {
      const int n = (i + 1) % around;
      if (cap == 1)
        triangles.push_back({centre, previous[i], previous[n]});
      else
        triangles.push_back({centre, previous[n], previous[i]});
    }
  }
  return SurfaceMesh::from_triangles(points, triangles, {}, "capped cylinder");
}

// Distance from p to the surface of the closed cylinder above.
double capped_cylinder_distance(const Vector3& p, double radius, double half_height) {
  const double rho = std::hypot(p.x, p.y), height = std::abs(p.z);
  if (rho <= radius && height <= half_height) return std::min(radius - rho, half_height - height);
  const double out_radial = std::max(rho - radius, 0.0), out_axial = std::max(height - half_height, 0.0);
  return std::hypot(out_radial, out_axial);
}

double torus_distance(const Vector3& p, double major, double minor) {
  return std::abs(std::hypot(std::hypot(p.x, p.y) - major, p.z) - minor);
}

// Barycentric points i/k, j/k of a triangle (the vertices and edges included).
std::vector<std::array<double, 3>> barycentric_grid(int k) {
  std::vector<std::array<double, 3>> points;
  for (int i = 0; i <= k; ++i)
    for (int j = 0; i + j <= k; ++j) points.push_back({static_cast<double>(k - i - j) / k, static_cast<double>(i) / k, static_cast<double>(j) / k});
  return points;
}

// The barycentric coordinates of the point at parameter t on the edge opposite corner c.
std::array<double, 3> on_edge(Corner c, double t) {
  std::array<double, 3> lambda{};
  const int slot = static_cast<int>(c.index() % 3);
  lambda[(slot + 1) % 3] = 1.0 - t;
  lambda[(slot + 2) % 3] = t;
  return lambda;
}

double longest_edge(const SurfaceMesh& mesh) {
  double longest = 0.0;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    const TriangleVertices v = mesh.triangle(TriangleId(t));
    for (int i = 0; i < 3; ++i)
      longest = std::max(longest, distance(mesh.position(VertexId(v[i])), mesh.position(VertexId(v[(i + 1) % 3]))));
  }
  return longest;
}

// Vertex normals computed here independently of the library: angle weights, or Max's
// sin(angle)/(|e1||e2|).
std::vector<Vector3> weighted_normals(const SurfaceMesh& mesh, VertexNormalWeights weights) {
  std::vector<Vector3> normals(mesh.vertex_slot_count());
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    const TriangleVertices v = mesh.triangle(TriangleId(t));
    const Vector3 n = normalized(mesh.triangle_normal_unnormalized(TriangleId(t)));
    for (int i = 0; i < 3; ++i) {
      const Vector3 p = mesh.position(VertexId(v[i]));
      const Vector3 e1 = mesh.position(VertexId(v[(i + 1) % 3])) - p, e2 = mesh.position(VertexId(v[(i + 2) % 3])) - p;
      const double angle = std::atan2(norm(cross(e1, e2)), dot(e1, e2));
      const double weight = weights == VertexNormalWeights::kAngle ? angle : std::sin(angle) / (norm(e1) * norm(e2));
      normals[v[i]] += weight * n;
    }
  }
  for (Vector3& n : normals) n = normalized(n);
  return normals;
}

// An icosphere with every vertex moved by up to `amount` of the radius, then put back on the
// sphere: irregular triangles, so that no symmetry hides a G1 defect.
SurfaceMesh make_jittered_sphere(int subdivisions, double amount, unsigned seed) {
  SurfaceMesh mesh = make_icosphere(subdivisions);
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(-amount, amount);
  for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) {
    const Vector3 p = mesh.position(VertexId(v)) + Vector3{uniform(random), uniform(random), uniform(random)};
    mesh.set_position(VertexId(v), normalized(p));
  }
  return mesh;
}

// An open, curved sheet z = 0.3(x² − y²) over [-1, 1]²: a saddle with boundary edges.
SurfaceMesh make_saddle(int cells) {
  SurfaceMesh mesh = make_grid(cells, cells, 2.0 / cells);
  for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) {
    Vector3 p = mesh.position(VertexId(v)) - Vector3{1.0, 1.0, 0.0};
    p.z = 0.3 * (p.x * p.x - p.y * p.y);
    mesh.set_position(VertexId(v), p);
  }
  return mesh;
}

struct EdgeContinuity {
  double max_smooth_angle = 0.0;   // largest normal jump across a smooth interior edge (rad)
  double min_crease_angle = 1e9;   // smallest normal jump across a crease (rad), sampled inside
  double max_gap = 0.0;            // largest position difference between the two sides (mm)
  std::size_t smooth_edges = 0, crease_edges = 0;
};

// Samples every interior edge at 9 parameters from both incident patches.
EdgeContinuity measure_edges(const GeometricSupport& support) {
  const SurfaceMesh& mesh = support.mesh();
  EdgeContinuity result;
  for (std::uint32_t c = 0; c < 3 * mesh.triangle_slot_count(); ++c) {
    const Corner corner(c), across = mesh.opposite(corner);
    if (!across.valid() || across.index() < c) continue;
    const bool crease = (mesh.edge_tags(corner) & kEdgeRidge) != 0;
    (crease ? result.crease_edges : result.smooth_edges)++;
    for (int i = 1; i <= 9; ++i) {
      const double t = 0.1 * i;
      const SupportPoint here = support.evaluate(SurfaceMesh::triangle_of(corner), on_edge(corner, t));
      const SupportPoint there = support.evaluate(SurfaceMesh::triangle_of(across), on_edge(across, 1.0 - t));
      result.max_gap = std::max(result.max_gap, distance(here.position, there.position));
      const double angle = angle_between(here.normal, there.normal);
      if (crease)
        result.min_crease_angle = std::min(result.min_crease_angle, angle);
      else
        result.max_smooth_angle = std::max(result.max_smooth_angle, angle);
    }
  }
  return result;
}

// ----- interpolation ------------------------------------------------------------------------------

TEST(GeometricSupport, InterpolatesVerticesAndTheirNormals) {
  for (const SurfaceMesh& mesh : {make_icosphere(2), make_torus(16, 8, 2.0, 0.6), make_saddle(6)})
  for (const VertexNormalWeights weights : {VertexNormalWeights::kSineOverEdgeLengths, VertexNormalWeights::kAngle}) {
    const GeometricSupport support = GeometricSupport::build(mesh, {.normal_weights = weights, .fit_quadric_normals = false});
    const std::vector<Vector3> expected = weighted_normals(mesh, weights);
    double worst_normal = 0.0, worst_limit = 0.0;
    for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
      const TriangleVertices v = mesh.triangle(TriangleId(t));
      for (int slot = 0; slot < 3; ++slot) {
        std::array<double, 3> at{};
        at[slot] = 1.0;
        const SupportPoint corner = support.evaluate(TriangleId(t), at);
        EXPECT_EQ(corner.position, mesh.position(VertexId(v[slot])));
        worst_normal = std::max(worst_normal, angle_between(corner.normal, expected[v[slot]]));
        // The patch itself tends to the vertex normal (not only the special case at the vertex).
        std::array<double, 3> near{1e-7, 1e-7, 1e-7};
        near[slot] = 1.0 - 2e-7;
        const SupportPoint close = support.evaluate(TriangleId(t), near);
        worst_limit = std::max(worst_limit, angle_between(close.normal, expected[v[slot]]));
        EXPECT_LT(distance(close.position, corner.position), 1e-5);
      }
    }
    EXPECT_LT(worst_normal, 1e-12);
    EXPECT_LT(worst_limit, 1e-5);
  }
}

TEST(GeometricSupport, PatchesTendToTheFittedNormals) {
  for (const SurfaceMesh& mesh : {make_jittered_sphere(2, 0.08, 5), make_torus(16, 8, 2.0, 0.6), make_saddle(6)}) {
    const GeometricSupport support = GeometricSupport::build(mesh, {.fit_quadric_normals = true});
    double worst_limit = 0.0;
    for (std::uint32_t c = 0; c < 3 * mesh.triangle_slot_count(); ++c) {
      std::array<double, 3> near{1e-7, 1e-7, 1e-7};
      near[c % 3] = 1.0 - 2e-7;
      const SupportPoint close = support.evaluate(SurfaceMesh::triangle_of(Corner(c)), near);
      worst_limit = std::max(worst_limit, angle_between(close.normal, support.corner_normal(Corner(c))));
    }
    EXPECT_LT(worst_limit, 1e-5);
  }
  // On a sphere the fitted normals are within a small fraction of a degree of the exact ones.
  const SurfaceMesh sphere = make_jittered_sphere(3, 0.02, 9);
  const GeometricSupport support = GeometricSupport::build(sphere, {.fit_quadric_normals = true});
  double worst = 0.0;
  for (std::uint32_t c = 0; c < 3 * sphere.triangle_slot_count(); ++c)
    worst = std::max(worst, angle_between(support.corner_normal(Corner(c)), sphere.position(sphere.vertex(Corner(c)))));
  EXPECT_LT(worst, 2e-3);
}

TEST(GeometricSupport, UsesGivenNormals) {
  const SurfaceMesh mesh = make_icosphere(2);
  std::vector<Vector3> exact(mesh.vertex_slot_count());
  for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) exact[v] = 3.0 * mesh.position(VertexId(v));  // not unit
  const GeometricSupport support = GeometricSupport::build(mesh, {.vertex_normals = exact});
  EXPECT_EQ(support.report().given_normal_count, mesh.vertex_count());
  for (std::uint32_t c = 0; c < 3 * mesh.triangle_slot_count(); ++c) {
    const Vector3 expected = normalized(exact[mesh.vertex(Corner(c)).index()]);
    EXPECT_LT(angle_between(support.corner_normal(Corner(c)), expected), 1e-14);
  }
}

// ----- G1 and ridges --------------------------------------------------------------------------------

TEST(GeometricSupport, TangentPlaneContinuousAcrossEverySmoothEdge) {
  for (const SurfaceMesh& mesh : {make_icosphere(3), make_jittered_sphere(2, 0.08, 7), make_torus(24, 12, 2.0, 0.6),
                                  make_saddle(8)}) {
    const GeometricSupport support = GeometricSupport::build(mesh);
    const EdgeContinuity continuity = measure_edges(support);
    EXPECT_GT(continuity.smooth_edges, 0u);
    EXPECT_EQ(continuity.crease_edges, 0u);
    EXPECT_LT(continuity.max_smooth_angle, 1e-6);
    EXPECT_LT(continuity.max_gap, 1e-12 * mesh.bounding_box_diagonal());
  }
}

TEST(GeometricSupport, RidgesAreWatertightButCreased) {
  SurfaceMesh cylinder = make_capped_cylinder(24, 6, 1.0, 1.0);
  const FeatureReport features = detect_features(cylinder, {});
  ASSERT_EQ(features.ridge_edge_count, 48u);  // the two rims
  const GeometricSupport support = GeometricSupport::build(cylinder);
  EXPECT_EQ(support.report().crease_edge_count, 48u);
  EXPECT_EQ(support.report().split_vertex_count, 48u);
  const EdgeContinuity continuity = measure_edges(support);
  EXPECT_EQ(continuity.crease_edges, 48u);
  EXPECT_LT(continuity.max_smooth_angle, 1e-6);
  EXPECT_LT(continuity.max_gap, 1e-12);        // C0 everywhere, the rims included
  EXPECT_GT(continuity.min_crease_angle, 0.49 * kPi);  // side against cap: a right angle
  // Each side of a rim vertex keeps its own normal: radial on the side, axial on the cap.
  for (std::uint32_t c = 0; c < 3 * cylinder.triangle_slot_count(); ++c) {
    const VertexId v = cylinder.vertex(Corner(c));
    if (!(cylinder.vertex_tags(v) & kVertexRidge)) continue;
    const Vector3 p = cylinder.position(v);
    const Vector3 n = support.corner_normal(Corner(c));
    const bool on_cap = std::abs(std::abs(normalized(cylinder.triangle_normal_unnormalized(SurfaceMesh::triangle_of(Corner(c)))).z) - 1.0) < 1e-9;
    const Vector3 expected = on_cap ? Vector3{0.0, 0.0, p.z > 0 ? 1.0 : -1.0} : normalized(Vector3{p.x, p.y, 0.0});
    EXPECT_LT(angle_between(n, expected), 1e-12);
  }
}

// A knife edge: the two sides' normals are nearly opposite along the rim of a flat pillow.
TEST(GeometricSupport, KnifeEdgeKeepsItsNeighboursG1) {
  const int cells = 8;
  std::vector<Vector3> points;
  std::vector<TriangleVertices> triangles;
  auto height = [](double x, double y) { return 0.002 * (1.0 - x * x) * (1.0 - y * y); };
  std::vector<std::uint32_t> top((cells + 1) * (cells + 1)), bottom((cells + 1) * (cells + 1));
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i) {
      const double x = -1.0 + 2.0 * i / cells, y = -1.0 + 2.0 * j / cells;
      const bool rim = i == 0 || j == 0 || i == cells || j == cells;
      points.push_back({x, y, height(x, y)});
      top[j * (cells + 1) + i] = static_cast<std::uint32_t>(points.size() - 1);
      if (!rim) points.push_back({x, y, -height(x, y)});
      bottom[j * (cells + 1) + i] = static_cast<std::uint32_t>(points.size() - 1);
    }
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      const int a = j * (cells + 1) + i, b = a + 1, c = a + cells + 2, d = a + cells + 1;
      // The other diagonal on the anti-diagonal cells, so no triangle has three rim vertices
      // (top and bottom would then share it).
      const std::array<std::array<int, 3>, 2> halves = i + j == cells - 1 ? std::array<std::array<int, 3>, 2>{{{a, b, d}, {b, c, d}}}
                                                                        : std::array<std::array<int, 3>, 2>{{{a, b, c}, {a, c, d}}};
      for (const auto& h : halves) {
        triangles.push_back({top[h[0]], top[h[1]], top[h[2]]});
        triangles.push_back({bottom[h[0]], bottom[h[2]], bottom[h[1]]});
      }
    }
  SurfaceMesh pillow = SurfaceMesh::from_triangles(points, triangles, {}, "pillow");
  detect_features(pillow, {});
  const GeometricSupport support = GeometricSupport::build(pillow);
  EXPECT_EQ(support.report().crease_edge_count, 4u * cells);
  const EdgeContinuity continuity = measure_edges(support);
  EXPECT_LT(continuity.max_smooth_angle, 1e-6);
  EXPECT_LT(continuity.max_gap, 1e-14);
  EXPECT_GT(continuity.min_crease_angle, 0.9 * kPi);
}

TEST(GeometricSupport, CubeSupportIsTheCube) {
  SurfaceMesh cube = make_cube(2.0);
  detect_features(cube, {});
  const GeometricSupport support = GeometricSupport::build(cube);
  double worst = 0.0;
  for (std::uint32_t t = 0; t < cube.triangle_slot_count(); ++t) {
    const Vector3 face_normal = normalized(cube.triangle_normal_unnormalized(TriangleId(t)));
    for (const auto& lambda : barycentric_grid(10)) {
      const SupportPoint point = support.evaluate(TriangleId(t), lambda);
      // Distance to the plane of the face, and the normal against the face's.
      worst = std::max(worst, std::abs(dot(point.position - cube.position(VertexId(cube.triangle(TriangleId(t))[0])), face_normal)));
      EXPECT_LT(angle_between(point.normal, face_normal), 1e-9);
    }
  }
  EXPECT_LT(worst, 1e-14);
  EXPECT_EQ(measure_edges(support).crease_edges, 12u);
}

TEST(GeometricSupport, LabelInterfacesAreSmoothFeatureLines) {
  // Two labels on a sphere (split at z = 0): the interface is a feature line, not a crease.
  SurfaceMesh sphere = make_icosphere(3);
  for (std::uint32_t t = 0; t < sphere.triangle_slot_count(); ++t) {
    const TriangleVertices v = sphere.triangle(TriangleId(t));
    const double z = sphere.position(VertexId(v[0])).z + sphere.position(VertexId(v[1])).z + sphere.position(VertexId(v[2])).z;
    sphere.set_label(TriangleId(t), z > 0.0 ? 1 : 2);
  }
  const FeatureReport features = detect_features(sphere, {});
  ASSERT_GT(features.label_interface_edge_count, 0u);
  ASSERT_EQ(features.ridge_edge_count, 0u);
  const GeometricSupport support = GeometricSupport::build(sphere);
  EXPECT_EQ(support.report().split_vertex_count, 0u);
  const EdgeContinuity continuity = measure_edges(support);
  EXPECT_EQ(continuity.crease_edges, 0u);
  EXPECT_LT(continuity.max_smooth_angle, 1e-6);
}

TEST(GeometricSupport, SkipsDeadSlotsAndHandlesNonManifoldVertices) {
  // A torus after a few edge collapses keeps free slots; the support must ignore them.
  SurfaceMesh torus = make_torus(48, 24, 2.0, 0.6);
  int collapsed = 0;
  // Keeps only collapses that leave every triangle facing outward (a collapse without geometric
  // checks can fold a fan).
  auto faces_outward = [](const SurfaceMesh& mesh) {
    for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
      if (!mesh.is_triangle_alive(TriangleId(t))) continue;
      const TriangleVertices v = mesh.triangle(TriangleId(t));
      const Vector3 centre = (mesh.position(VertexId(v[0])) + mesh.position(VertexId(v[1])) + mesh.position(VertexId(v[2]))) / 3.0;
      const Vector3 ring = 2.0 * normalized(Vector3{centre.x, centre.y, 0.0});
      if (dot(normalized(mesh.triangle_normal_unnormalized(TriangleId(t))), normalized(centre - ring)) < 0.8) return false;
    }
    return true;
  };
  for (std::uint32_t c = 0; c < 3 * torus.triangle_slot_count() && collapsed < 5; c += 301) {
    if (!torus.is_triangle_alive(SurfaceMesh::triangle_of(Corner(c)))) continue;
    if (check_collapse(torus, Corner(c)) != TopologyRefusal::kNone) continue;
    SurfaceMesh trial = torus;
    collapse_edge(trial, Corner(c));
    if (!faces_outward(trial)) continue;
    torus = std::move(trial);
    ++collapsed;
  }
  ASSERT_EQ(collapsed, 5);
  ASSERT_LT(torus.triangle_count(), torus.triangle_slot_count());
  const GeometricSupport support = GeometricSupport::build(torus);
  EXPECT_EQ(support.report().triangle_count, torus.triangle_count());
  EXPECT_EQ(support.report().folded_corner_count, 0u);
  EXPECT_LT(measure_edges(support).max_smooth_angle, 1e-6);
  for (int i = 0; i < 50; ++i) {
    const double angle = 0.4 * i;
    const ClosestPoint found = support.closest_point({2.3 * std::cos(angle), 2.3 * std::sin(angle), 0.5 * std::sin(3 * angle)});
    EXPECT_TRUE(found.converged);
    EXPECT_TRUE(torus.is_triangle_alive(found.on_support.triangle));
  }
  expect_error([&] {
    for (std::uint32_t t = 0; t < torus.triangle_slot_count(); ++t)
      if (!torus.is_triangle_alive(TriangleId(t))) support.evaluate(TriangleId(t), {1.0, 0.0, 0.0});
  }, {"not a live triangle"});

  // Two tetrahedra sharing one vertex: two fans there, two sectors, each with its own normal.
  std::vector<Vector3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  std::vector<TriangleVertices> triangles{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3},
                                          {0, 5, 4}, {0, 4, 6}, {0, 6, 5}, {4, 5, 6}};
  SurfaceMesh pinched = SurfaceMesh::from_triangles(points, triangles, {}, "pinched");
  ASSERT_TRUE(pinched.vertex_tags(VertexId(0)) & kVertexNonManifold);
  detect_features(pinched, {});
  const GeometricSupport pinched_support = GeometricSupport::build(pinched);
  EXPECT_LT(measure_edges(pinched_support).max_gap, 1e-14);
  const ClosestPoint near_apex = pinched_support.closest_point({-0.3, -0.3, -0.3});
  EXPECT_TRUE(near_apex.converged);
  EXPECT_GE(near_apex.on_support.triangle.index(), 4u);  // on the second tetrahedron
}

// ----- convergence under refinement ---------------------------------------------------------------

struct Refinement {
  double h = 0.0, support_error = 0.0, flat_error = 0.0;
};

template <class Distance>
Refinement measure_refinement(const SurfaceMesh& mesh, const GeometricSupport& support, Distance&& distance_to_surface) {
  Refinement result;
  result.h = longest_edge(mesh);
  const auto grid = barycentric_grid(8);
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    const TriangleVertices v = mesh.triangle(TriangleId(t));
    for (const auto& lambda : grid) {
      const Vector3 flat = lambda[0] * mesh.position(VertexId(v[0])) + lambda[1] * mesh.position(VertexId(v[1])) +
                           lambda[2] * mesh.position(VertexId(v[2]));
      result.flat_error = std::max(result.flat_error, distance_to_surface(flat));
      result.support_error = std::max(result.support_error, distance_to_surface(support.evaluate(TriangleId(t), lambda).position));
    }
  }
  return result;
}

// Observed orders log(e_i / e_i+1) / log(h_i / h_i+1), printed as a table.
std::vector<double> observed_orders(const char* name, const std::vector<Refinement>& levels) {
  std::vector<double> orders;
  std::printf("%s: h, support error, flat error, order\n", name);
  for (std::size_t i = 0; i < levels.size(); ++i) {
    double order = 0.0;
    if (i > 0) {
      order = std::log(levels[i - 1].support_error / levels[i].support_error) / std::log(levels[i - 1].h / levels[i].h);
      orders.push_back(order);
    }
    std::printf("  %.5f  %.3e  %.3e  %.2f\n", levels[i].h, levels[i].support_error, levels[i].flat_error, order);
  }
  return orders;
}

TEST(GeometricSupport, SphereConvergesAtLeastAsHCubed) {
  std::vector<Refinement> computed, angle, exact;
  for (int level = 1; level <= 4; ++level) {
    const SurfaceMesh mesh = make_icosphere(level, 10.0);
    auto to_sphere = [](const Vector3& p) { return std::abs(norm(p) - 10.0); };
    computed.push_back(measure_refinement(mesh, GeometricSupport::build(mesh), to_sphere));
    angle.push_back(measure_refinement(mesh, GeometricSupport::build(mesh, {.normal_weights = VertexNormalWeights::kAngle, .fit_quadric_normals = false}), to_sphere));
    std::vector<Vector3> normals(mesh.vertex_slot_count());
    for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) normals[v] = mesh.position(VertexId(v));
    exact.push_back(measure_refinement(mesh, GeometricSupport::build(mesh, {.vertex_normals = normals}), to_sphere));
  }
  for (double order : observed_orders("sphere, default (Max) normals", computed)) EXPECT_GT(order, 2.8);
  for (double order : observed_orders("sphere, exact normals", exact)) EXPECT_GT(order, 2.8);
  // Angle-weighted normals are only first-order accurate on the icosphere's irregular fans, so
  // the support converges as h^2 with them: still far closer than the flat mesh.
  EXPECT_GT(observed_orders("sphere, angle-weighted normals", angle).back(), 1.8);
  for (std::size_t i = 0; i < computed.size(); ++i) {
    EXPECT_LT(computed[i].support_error, 0.01 * computed[i].flat_error);
    EXPECT_LT(angle[i].support_error, 0.1 * angle[i].flat_error);
  }
  EXPECT_LT(computed.back().support_error, 0.001 * computed.back().flat_error);
}

TEST(GeometricSupport, EllipsoidConvergesAtLeastAsHCubed) {
  // An icosphere stretched to semi-axes (12, 8, 5): vertex normals are no longer exact for any
  // weighting. The distance to the ellipsoid is taken as |F| / |grad F| for F = Σ (x_i/a_i)² − 1,
  // exact to second order in the (tiny) distance.
  const Vector3 axes{12.0, 8.0, 5.0};
  auto to_ellipsoid = [&](const Vector3& p) {
    const Vector3 scaled{p.x / axes.x, p.y / axes.y, p.z / axes.z};
    const double value = squared_norm(scaled) - 1.0;
    const Vector3 gradient{2.0 * scaled.x / axes.x, 2.0 * scaled.y / axes.y, 2.0 * scaled.z / axes.z};
    return std::abs(value) / norm(gradient);
  };
  std::vector<Refinement> levels, exact, facet;
  for (int level = 2; level <= 5; ++level) {
    SurfaceMesh mesh = make_icosphere(level);
    for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) {
      const Vector3 p = mesh.position(VertexId(v));
      mesh.set_position(VertexId(v), {p.x * axes.x, p.y * axes.y, p.z * axes.z});
    }
    levels.push_back(measure_refinement(mesh, GeometricSupport::build(mesh, {.fit_quadric_normals = true}), to_ellipsoid));
    std::vector<Vector3> normals(mesh.vertex_slot_count());
    for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) {
      const Vector3 p = mesh.position(VertexId(v));
      normals[v] = {p.x / (axes.x * axes.x), p.y / (axes.y * axes.y), p.z / (axes.z * axes.z)};
    }
    exact.push_back(measure_refinement(mesh, GeometricSupport::build(mesh, {.vertex_normals = normals}), to_ellipsoid));
    facet.push_back(measure_refinement(mesh, GeometricSupport::build(mesh), to_ellipsoid));
  }
  for (double order : observed_orders("ellipsoid (12, 8, 5), exact normals", exact)) EXPECT_GT(order, 2.8);
  for (double order : observed_orders("ellipsoid (12, 8, 5), quadric-fit normals", levels)) EXPECT_GT(order, 2.8);
  // Facet normals (Max's weights, the default) are first-order here: the support converges as h^2.
  for (double order : observed_orders("ellipsoid (12, 8, 5), default (Max facet) normals", facet)) EXPECT_GT(order, 1.8);
  EXPECT_LT(levels.back().support_error, 0.05 * levels.back().flat_error);
  EXPECT_LT(facet.back().support_error, 0.1 * facet.back().flat_error);
}

TEST(GeometricSupport, TorusAndCylinderConverge) {
  std::vector<Refinement> torus, cylinder;
  for (int level = 0; level < 3; ++level) {
    const int scale = 1 << level;
    const SurfaceMesh torus_mesh = make_torus(12 * scale, 6 * scale, 20.0, 6.0);
    torus.push_back(measure_refinement(torus_mesh, GeometricSupport::build(torus_mesh),
                                       [](const Vector3& p) { return torus_distance(p, 20.0, 6.0); }));
    SurfaceMesh cylinder_mesh = make_capped_cylinder(12 * scale, 3 * scale, 5.0, 4.0);
    detect_features(cylinder_mesh, {});
    cylinder.push_back(measure_refinement(cylinder_mesh, GeometricSupport::build(cylinder_mesh),
                                          [](const Vector3& p) { return capped_cylinder_distance(p, 5.0, 4.0); }));
  }
  for (double order : observed_orders("torus", torus)) EXPECT_GT(order, 2.8);
  for (double order : observed_orders("capped cylinder (rims as ridges)", cylinder)) EXPECT_GT(order, 2.8);
  EXPECT_LT(torus.back().support_error, 0.02 * torus.back().flat_error);
  EXPECT_LT(cylinder.back().support_error, 0.01 * cylinder.back().flat_error);
}

// ----- edge queries ---------------------------------------------------------------------------------

TEST(GeometricSupport, EdgePointIsTheSameFromBothSides) {
  SurfaceMesh cylinder = make_capped_cylinder(16, 4, 1.0, 1.0);
  detect_features(cylinder, {});
  for (const SurfaceMesh& mesh : {make_torus(12, 8, 2.0, 0.6), cylinder, make_saddle(5)}) {
    const GeometricSupport support = GeometricSupport::build(mesh);
    const double scale = mesh.bounding_box_diagonal();
    for (std::uint32_t c = 0; c < 3 * mesh.triangle_slot_count(); ++c) {
      const Corner corner(c), across = mesh.opposite(corner);
      for (double t : {0.0, 0.25, 0.5, 0.9, 1.0}) {
        const EdgePoint here = support.edge_point(corner, t);
        // The curve is the patch's boundary.
        const SupportPoint on_patch = support.evaluate(SurfaceMesh::triangle_of(corner), on_edge(corner, t));
        EXPECT_LT(distance(here.position, on_patch.position), 1e-13 * scale);
        EXPECT_LT(angle_between(here.normal, on_patch.normal), 1e-12);
        EXPECT_LT(std::abs(dot(here.tangent, here.normal)), 1e-9);
        if (!across.valid()) {
          EXPECT_EQ(here.normal, here.opposite_normal);
          continue;
        }
        const EdgePoint there = support.edge_point(across, 1.0 - t);
        EXPECT_LT(distance(here.position, there.position), 1e-13 * scale);
        EXPECT_LT(norm(here.tangent + there.tangent), 1e-12);
        EXPECT_EQ(here.normal, there.opposite_normal);
        EXPECT_EQ(here.opposite_normal, there.normal);
      }
    }
  }
}

// ----- closest point --------------------------------------------------------------------------------

// Picks points on the support (some on edges and at vertices), moves them along their normal by
// ±offset, and expects the query to return them. `hint_rings` > 0 also starts from a triangle
// that many edge-neighbours away.
void expect_projection_recovers_points(const GeometricSupport& support, double offset, double scale, int samples, unsigned seed) {
  const SurfaceMesh& mesh = support.mesh();
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::uniform_int_distribution<std::uint32_t> pick(0, mesh.triangle_slot_count() - 1);
  double worst = 0.0;
  int not_converged = 0;
  for (int i = 0; i < samples; ++i) {
    const std::uint32_t t = pick(random);
    std::array<double, 3> lambda{uniform(random), uniform(random), uniform(random)};
    if (i % 5 == 1) lambda[i % 3] = 0.0;  // on an edge
    if (i % 5 == 2) lambda[i % 3] = 1e-8;  // just inside an edge
    if (i % 5 == 3) lambda = {i % 2 ? 1.0 - 2e-7 : 1.0, i % 2 ? 1e-7 : 0.0, i % 2 ? 1e-7 : 0.0};  // at / by a vertex
    const double sum = lambda[0] + lambda[1] + lambda[2];
    for (double& value : lambda) value /= sum;
    const SupportPoint original = support.evaluate(TriangleId(t), lambda);
    const double signed_offset = i % 2 ? offset : -offset;
    const Vector3 query = original.position + signed_offset * original.normal;
    // Start two neighbours away for the hinted query.
    Corner hop = SurfaceMesh::corner(TriangleId(t), i % 3);
    for (int step = 0; step < 2; ++step) {
      const Corner across = mesh.opposite(hop);
      if (across.valid()) hop = SurfaceMesh::next(across);
    }
    for (const ClosestPoint& found : {support.closest_point(query), support.closest_point(query, SurfaceMesh::triangle_of(hop))}) {
      worst = std::max(worst, distance(found.on_support.position, original.position));
      not_converged += found.converged ? 0 : 1;
      EXPECT_NEAR(found.distance, offset, 1e-9 * scale);
      EXPECT_NEAR(found.signed_distance, signed_offset, 1e-9 * scale);
      // The returned location evaluates to the returned point.
      const SupportPoint again = support.evaluate(found.on_support.triangle, found.on_support.barycentric);
      EXPECT_LT(distance(again.position, found.on_support.position), 1e-14 * scale);
    }
  }
  EXPECT_LT(worst, 1e-9 * scale);
  EXPECT_EQ(not_converged, 0);
}

TEST(GeometricSupport, ClosestPointRecoversPointsMovedAlongTheNormal) {
  {
    const SurfaceMesh mesh = make_icosphere(3, 5.0);
    expect_projection_recovers_points(GeometricSupport::build(mesh), 0.1 * longest_edge(mesh), 5.0, 300, 1);
  }
  {
    const SurfaceMesh mesh = make_jittered_sphere(2, 0.08, 3);
    expect_projection_recovers_points(GeometricSupport::build(mesh), 0.2 * longest_edge(mesh), 1.0, 300, 2);
  }
  {
    const SurfaceMesh mesh = make_torus(24, 12, 2.0, 0.6);
    expect_projection_recovers_points(GeometricSupport::build(mesh), 0.1 * longest_edge(mesh), 2.6, 300, 3);
  }
}

TEST(GeometricSupport, ClosestPointOnCreasesAndBoundaries) {
  SurfaceMesh cube = make_cube(2.0);
  detect_features(cube, {});
  const GeometricSupport support = GeometricSupport::build(cube);
  // Outside a corner (inside its normal cone): the corner itself, reached by walking to the vertex.
  const ClosestPoint at_corner = support.closest_point({2.3, 2.2, 2.1});
  EXPECT_TRUE(at_corner.converged);
  EXPECT_LT(distance(at_corner.on_support.position, {2.0, 2.0, 2.0}), 1e-12);
  EXPECT_NEAR(at_corner.distance, std::sqrt(0.09 + 0.04 + 0.01), 1e-12);
  // Outside an edge: the foot on the edge, reached along the crease.
  const ClosestPoint on_edge_point = support.closest_point({2.2, 0.7, 2.4}, TriangleId(0));
  EXPECT_TRUE(on_edge_point.converged);
  EXPECT_LT(distance(on_edge_point.on_support.position, {2.0, 0.7, 2.0}), 1e-12);
  // Above a face near an edge: the foot on the face.
  const ClosestPoint on_face = support.closest_point({1.9, 0.3, 2.5});
  EXPECT_LT(distance(on_face.on_support.position, {1.9, 0.3, 2.0}), 1e-12);
  EXPECT_NEAR(on_face.signed_distance, 0.5, 1e-12);
  // Inside, nearer one face: the foot on it, negative signed distance.
  const ClosestPoint inside = support.closest_point({1.0, 1.8, 1.1});
  EXPECT_LT(distance(inside.on_support.position, {1.0, 2.0, 1.1}), 1e-12);
  EXPECT_NEAR(inside.signed_distance, -0.2, 1e-12);

  // An open saddle: a point beyond the boundary lands on the boundary curve.
  const SurfaceMesh saddle = make_saddle(8);
  const GeometricSupport open = GeometricSupport::build(saddle);
  const ClosestPoint beyond = open.closest_point({1.4, 0.1, 0.3});
  EXPECT_TRUE(beyond.converged);
  const Corner boundary_edge = [&] {
    const SurfaceMesh& m = open.mesh();
    for (std::uint32_t c = 0; c < 3 * m.triangle_slot_count(); ++c)
      if (!m.opposite(Corner(c)).valid() && SurfaceMesh::triangle_of(Corner(c)) == beyond.on_support.triangle) return Corner(c);
    return Corner();
  }();
  ASSERT_TRUE(boundary_edge.valid()) << "the foot is not on a boundary triangle";
  EXPECT_EQ(beyond.on_support.barycentric[boundary_edge.index() % 3], 0.0);
  // It is the nearest point of the boundary curve: the residual is normal to the curve there.
  const int slot = static_cast<int>(boundary_edge.index() % 3);
  const EdgePoint curve = open.edge_point(boundary_edge, beyond.on_support.barycentric[(slot + 2) % 3]);
  EXPECT_LT(distance(curve.position, beyond.on_support.position), 1e-14);
  EXPECT_LT(std::abs(dot(curve.tangent, Vector3{1.4, 0.1, 0.3} - curve.position)), 1e-10);
  EXPECT_GT(beyond.distance, 0.3);
}

// ----- real data --------------------------------------------------------------------------------------

TEST(GeometricSupport, FemurIsG1AwayFromRidgesAndProjects) {
  const auto path = testing::shared_data("surfaces/jigsaw_femur.stl");
  if (path.empty()) GTEST_SKIP() << "../shared/data/surfaces/jigsaw_femur.stl is absent";
  SurfaceMesh femur = read_surface(path);
  detect_features(femur, {});
  const GeometricSupport support = GeometricSupport::build(femur);
  const EdgeContinuity continuity = measure_edges(support);
  std::printf("femur: %zu smooth edges (max normal jump %.2e rad), %zu creases, max gap %.2e mm\n", continuity.smooth_edges,
              continuity.max_smooth_angle, continuity.crease_edges, continuity.max_gap);
  EXPECT_LT(continuity.max_smooth_angle, 1e-6);
  EXPECT_LT(continuity.max_gap, 1e-12 * femur.bounding_box_diagonal());
  EXPECT_EQ(support.report().straight_tangent_fallback_count, 0u);
  // Mean edge ~4.3 mm: points 0.2 mm off the support come back to it.
  expect_projection_recovers_points(support, 0.2, femur.bounding_box_diagonal(), 200, 11);
}

// Regression: on Nefertiti's scan a ridge vertex had two sectors with nearly opposite normals
// (sine 0.007); the ridge tangent fell back to the mean-normal plane, in neither side's tangent
// plane, and the smooth edges next to it lost G1 by 6e-4 rad. N_left × N_right is now used down to
// a sine of 1e-6.
TEST(GeometricSupport, NefertitiKnifeEdgesKeepTheirNeighboursG1) {
  const auto path = testing::shared_data("surfaces/nefertiti.obj");
  if (path.empty()) GTEST_SKIP() << "../shared/data/surfaces/nefertiti.obj is absent";
  SurfaceMesh scan = read_surface(path);
  detect_features(scan, {});
  const GeometricSupport support = GeometricSupport::build(scan);
  double worst = 0.0;
  for (std::uint32_t c = 0; c < 3 * scan.triangle_slot_count(); ++c) {
    const Corner across = scan.opposite(Corner(c));
    if (!across.valid() || across.index() < c || (scan.edge_tags(Corner(c)) & kEdgeRidge)) continue;
    for (double t : {0.1, 0.5, 0.9}) {
      const EdgePoint point = support.edge_point(Corner(c), t);
      // Unoriented: where a noisy patch folds, the sides share the plane with opposite normals.
      worst = std::max(worst, std::atan2(norm(cross(point.normal, point.opposite_normal)), std::abs(dot(point.normal, point.opposite_normal))));
    }
  }
  EXPECT_LT(worst, 1e-6);
}

// ----- bad input ----------------------------------------------------------------------------------------

TEST(GeometricSupport, RejectsBadInputWithTheElementNamed) {
  {
    SurfaceMesh mesh = make_icosphere(1);
    mesh.set_position(VertexId(3), {std::nan(""), 0.0, 0.0});
    expect_error([&] { GeometricSupport::build(mesh); }, {"vertex 3", "non-finite"});
  }
  {
    // A flat triangle with three distinct, collinear vertices.
    const SurfaceMesh mesh = SurfaceMesh::from_triangles({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}}, {{0, 1, 3}, {1, 2, 3}, {0, 2, 1}});
    expect_error([&] { GeometricSupport::build(mesh); }, {"triangle 2", "zero area"});
  }
  const SurfaceMesh sphere = make_icosphere(1);
  expect_error([&] { GeometricSupport::build(SurfaceMesh{}); }, {"no triangles"});
  expect_error([&] { GeometricSupport::build(sphere, {.vertex_normals = {{0, 0, 1}}}); }, {"1 vertex normals", "42"});
  {
    std::vector<Vector3> normals(sphere.vertex_slot_count());
    for (std::uint32_t v = 0; v < normals.size(); ++v) normals[v] = sphere.position(VertexId(v));
    normals[5] = {};
    expect_error([&] { GeometricSupport::build(sphere, {.vertex_normals = normals}); }, {"vertex 5", "zero or not finite"});
    normals[5] = -sphere.position(VertexId(5));
    expect_error([&] { GeometricSupport::build(sphere, {.vertex_normals = normals}); }, {"vertex 5", "90 degrees"});
  }
  expect_error([&] { GeometricSupport::build(sphere, {.max_projection_steps = 2}); }, {"max_projection_steps"});
  const GeometricSupport support = GeometricSupport::build(sphere);
  expect_error([&] { support.evaluate(TriangleId(9999), {1, 0, 0}); }, {"triangle 9999"});
  expect_error([&] { support.evaluate(TriangleId(2), {0.5, 0.6, 0.0}); }, {"triangle 2", "barycentric"});
  expect_error([&] { support.evaluate(TriangleId(2), {std::nan(""), 0.5, 0.5}); }, {"triangle 2"});
  expect_error([&] { support.edge_point(Corner(7), 1.5); }, {"corner 7", "outside [0, 1]"});
  expect_error([&] { support.closest_point({std::nan(""), 0, 0}); }, {"non-finite"});
  expect_error([&] { support.closest_point({0, 0, 0}, TriangleId(12345)); }, {"start triangle 12345"});
}

TEST(GeometricSupport, CopiesOwnTheirData) {
  SurfaceMesh mesh = make_icosphere(2);
  const GeometricSupport support = GeometricSupport::build(mesh);
  const SupportPoint before = support.evaluate(TriangleId(4), {0.2, 0.3, 0.5});
  mesh.set_position(VertexId(0), {5.0, 5.0, 5.0});  // the caller's mesh changes; the support does not
  const GeometricSupport copy = support;
  EXPECT_EQ(copy.evaluate(TriangleId(4), {0.2, 0.3, 0.5}).position, before.position);
  EXPECT_NE(copy.mesh().position(VertexId(0)), mesh.position(VertexId(0)));
}

}  // namespace
}  // namespace anatomesh
