// Curvature estimation against the exact curvatures of analytic surfaces, under refinement,
// with noise, and on ridges (one estimate per side).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "analytic_surfaces.h"
#include "anatomesh/features/detect_features.h"
#include "anatomesh/metric/curvature.h"
#include "test_support.h"

namespace anatomesh {
namespace {

using testing::TrueCurvatures;

struct CurvatureError {
  double max = 0.0;   // over the vertices measured: max(|Δκ_min|, |Δκ_max|) / max(|κ_min|, |κ_max|)
  double mean = 0.0;
  std::size_t measured = 0;
};

CurvatureError measure_error(const SurfaceMesh& mesh, const CurvatureField& field, const std::function<TrueCurvatures(const Vector3&)>& truth,
                             const std::function<bool(const Vector3&)>& include = [](const Vector3&) { return true; }) {
  CurvatureError error;
  double sum = 0.0;
  for (std::uint32_t i = 0; i < mesh.vertex_slot_count(); ++i) {
    const Vector3& p = mesh.position(VertexId(i));
    if (!include(p)) continue;
    const TrueCurvatures exact = truth(p);
    const PrincipalCurvatures& estimate = field.estimate(VertexId(i));
    const double scale = std::max(std::fabs(exact.curvature_min), std::fabs(exact.curvature_max));
    const double e = std::max(std::fabs(estimate.curvature_min - exact.curvature_min), std::fabs(estimate.curvature_max - exact.curvature_max)) / scale;
    error.max = std::max(error.max, e);
    sum += e;
    ++error.measured;
  }
  error.mean = sum / static_cast<double>(error.measured);
  return error;
}

TEST(Curvature, SphereErrorShrinksWithRefinementAndIsBelowFivePercentAtTenEdgesPerRadius) {
  const double radius = 5.0;
  double previous = 1e9;
  for (int level = 2; level <= 4; ++level) {
    const SurfaceMesh sphere = testing::make_icosphere(level, radius);
    const CurvatureField field = estimate_curvature(sphere);
    const CurvatureError error = measure_error(sphere, field, [&](const Vector3&) { return TrueCurvatures{1 / radius, 1 / radius, {}}; });
    EXPECT_LT(error.max, previous) << "level " << level;
    previous = error.max;
    // Icosphere level 4: edges of about 0.06 R, i.e. ~15 per radius.
    if (level == 4) {
      EXPECT_LT(error.max, 0.05);
    }
    for (std::uint32_t i = 0; i < sphere.vertex_slot_count(); ++i) {
      const PrincipalCurvatures& e = field.estimate(VertexId(i));
      EXPECT_GT(dot(e.normal, normalized(sphere.position(VertexId(i)))), 0.999) << "normal of vertex " << i;
    }
  }
}

TEST(Curvature, CylinderCurvaturesAndDirections) {
  const double radius = 2.0, height = 6.0;
  double previous = 1e9;
  for (int segments : {16, 32, 64}) {
    const SurfaceMesh cylinder = testing::make_cylinder(segments, radius, height);
    const CurvatureField field = estimate_curvature(cylinder);
    // Away from the open ends, where the neighbourhood is one-sided.
    const double margin = 3.0 * 2.0 * std::numbers::pi * radius / segments + 1e-9;
    auto interior = [&](const Vector3& p) { return p.z > margin && p.z < height - margin; };
    const CurvatureError error = measure_error(cylinder, field, [&](const Vector3& p) { return testing::cylinder_curvatures(p, radius); }, interior);
    ASSERT_GT(error.measured, 0u);
    EXPECT_LT(error.max, previous) << segments;
    previous = error.max;
    // 64 segments: edge 0.098 R, ten edges per radius.
    if (segments == 64) {
      EXPECT_LT(error.max, 0.05);
    }
    for (std::uint32_t i = 0; i < cylinder.vertex_slot_count(); ++i) {
      const Vector3& p = cylinder.position(VertexId(i));
      if (!interior(p)) continue;
      const PrincipalCurvatures& e = field.estimate(VertexId(i));
      // The direction of zero curvature is the axis; the curved one goes around.
      EXPECT_GT(std::fabs(e.direction_min.z), 0.99) << "vertex " << i;
      EXPECT_GT(std::fabs(dot(e.direction_max, testing::cylinder_curvatures(p, radius).direction_max)), 0.99) << "vertex " << i;
    }
  }
}

TEST(Curvature, TorusErrorShrinksWithRefinement) {
  const double major = 3.0, minor = 1.0;
  double previous = 1e9;
  for (int minor_segments : {16, 32, 64}) {
    // Major segments chosen so that edges along the outer equator match those around the tube.
    const int major_segments = minor_segments * 4;
    const SurfaceMesh torus = testing::make_torus(major_segments, minor_segments, major, minor);
    const CurvatureField field = estimate_curvature(torus);
    const CurvatureError error = measure_error(torus, field, [&](const Vector3& p) { return testing::torus_curvatures(p, major, minor); });
    EXPECT_LT(error.max, previous) << minor_segments;
    previous = error.max;
    if (minor_segments == 64) {
      EXPECT_LT(error.max, 0.05);
    }
  }
}

TEST(Curvature, EllipsoidErrorShrinksWithRefinement) {
  const double a = 3.0, b = 2.0, c = 1.5;
  double previous = 1e9;
  for (int level = 2; level <= 5; ++level) {
    const SurfaceMesh ellipsoid = testing::make_ellipsoid(level, a, b, c);
    const CurvatureField field = estimate_curvature(ellipsoid);
    const CurvatureError error = measure_error(ellipsoid, field, [&](const Vector3& p) { return testing::ellipsoid_curvatures(p, a, b, c); });
    EXPECT_LT(error.max, previous) << level;
    previous = error.max;
    // Level 5: edges about 0.1 of the smallest radius of curvature (c²/a = 0.75).
    if (level == 5) {
      EXPECT_LT(error.max, 0.05);
    }
  }
}

TEST(Curvature, NoisySphereStaysBounded) {
  const double radius = 5.0;
  SurfaceMesh sphere = testing::make_icosphere(4, radius);
  // Radial noise of ±0.5% of the radius (a twelfth of the edge length), as a scanner leaves.
  std::mt19937 random(7);
  std::uniform_real_distribution<double> noise(-0.005 * radius, 0.005 * radius);
  for (std::uint32_t i = 0; i < sphere.vertex_slot_count(); ++i) {
    const Vector3 p = sphere.position(VertexId(i));
    sphere.set_position(VertexId(i), p + normalized(p) * noise(random));
  }
  CurvatureField field = estimate_curvature(sphere);
  const auto truth = [&](const Vector3&) { return TrueCurvatures{1 / radius, 1 / radius, {}}; };
  const CurvatureError two_rings = measure_error(sphere, field, truth);
  // Second derivatives amplify noise by 1/h²; the least-squares fit over two rings keeps the
  // mean error near a quarter and no vertex flips to a concave estimate.
  EXPECT_LT(two_rings.mean, 0.35) << two_rings.max;
  for (std::uint32_t i = 0; i < sphere.vertex_slot_count(); ++i) EXPECT_GT(field.estimate(VertexId(i)).curvature_max, 0.0);
  // A wider neighbourhood averages more noise out.
  field = estimate_curvature(sphere, {.rings = 3});
  const CurvatureError three_rings = measure_error(sphere, field, truth);
  EXPECT_LT(three_rings.mean, two_rings.mean);
  EXPECT_LT(three_rings.mean, 0.2) << three_rings.max;
}

// A closed cylinder: two flat caps meeting the side along 90° ridges.
SurfaceMesh make_capped_cylinder(int segments, double radius, double height) {
  SurfaceMesh side = testing::make_cylinder(segments, radius, height);
  std::vector<Vector3> points(side.positions().begin(), side.positions().end());
  std::vector<TriangleVertices> triangles = side.triangle_list();
  const auto count = static_cast<std::uint32_t>(points.size());
  const std::uint32_t top_start = count - static_cast<std::uint32_t>(segments);
  points.push_back({0, 0, 0});
  points.push_back({0, 0, height});
  const std::uint32_t bottom_center = count, top_center = count + 1;
  for (int i = 0; i < segments; ++i) {
    const auto a = static_cast<std::uint32_t>(i), b = static_cast<std::uint32_t>((i + 1) % segments);
    triangles.push_back({bottom_center, b, a});                       // facing −z
    triangles.push_back({top_center, top_start + a, top_start + b});  // facing +z
  }
  return SurfaceMesh::from_triangles(std::move(points), triangles);
}

TEST(Curvature, RidgeVerticesGetOneEstimatePerSide) {
  const double radius = 2.0, height = 4.0;
  SurfaceMesh mesh = make_capped_cylinder(48, radius, height);
  ASSERT_EQ(mesh.validate(), "");
  const FeatureReport features = detect_features(mesh, {.ridge_angle_deg = 45.0});
  ASSERT_EQ(features.ridge_edge_count, 96u);
  CurvatureReport report;
  const CurvatureField field = estimate_curvature(mesh, {}, &report);
  EXPECT_EQ(report.multi_side_vertex_count, 96u);
  for (std::uint32_t i = 0; i < mesh.vertex_slot_count(); ++i) {
    const VertexId v(i);
    const Vector3& p = mesh.position(v);
    const bool on_rim = std::fabs(std::hypot(p.x, p.y) - radius) < 1e-9 && (p.z < 1e-9 || p.z > height - 1e-9);
    if (!on_rim) {
      EXPECT_EQ(field.side_count(v), 1) << i;
      continue;
    }
    ASSERT_EQ(field.side_count(v), 2) << "rim vertex " << i;
    // One side is the flat cap (normal ±z, no curvature), the other the cylinder (normal radial, 1/R).
    int caps = 0, walls = 0;
    for (int side = 0; side < 2; ++side) {
      const PrincipalCurvatures& e = field.estimate(v, side);
      if (std::fabs(e.normal.z) > 0.99) {
        ++caps;
        EXPECT_LT(std::fabs(e.curvature_max) * radius, 0.02) << "cap side of " << i;
      } else {
        ++walls;
        EXPECT_LT(std::fabs(e.normal.z), 0.05) << "wall side of " << i;
        // The wall side sees the cylinder only from one side of the rim: one-sided fits are
        // less accurate than interior ones, still within 15% of 1/R.
        EXPECT_NEAR(e.curvature_max * radius, 1.0, 0.15) << "wall side of " << i;
      }
    }
    EXPECT_EQ(caps, 1);
    EXPECT_EQ(walls, 1);
    // Every triangle at the vertex names the side it lies on.
    mesh.for_each_corner_around(v, [&](Corner c) {
      const Vector3 n = normalized(mesh.triangle_normal_unnormalized(SurfaceMesh::triangle_of(c)));
      const PrincipalCurvatures& e = field.estimate_at_corner(mesh, c);
      EXPECT_GT(dot(n, e.normal), 0.7) << "corner " << c.index();
    });
  }
}

TEST(Curvature, CubeCornersAndFlatFaces) {
  SurfaceMesh cube = testing::make_cube(2.0);
  detect_features(cube, {.ridge_angle_deg = 45.0});
  CurvatureReport report;
  const CurvatureField field = estimate_curvature(cube, {}, &report);
  for (std::uint32_t i = 0; i < cube.vertex_slot_count(); ++i) {
    const VertexId v(i);
    EXPECT_EQ(field.side_count(v), 3) << "cube corner " << i;
    for (int side = 0; side < field.side_count(v); ++side) {
      const PrincipalCurvatures& e = field.estimate(v, side);
      EXPECT_EQ(e.curvature_min, 0.0);
      EXPECT_EQ(e.curvature_max, 0.0);
      // Each side's normal is one of the three face normals.
      EXPECT_GT(std::max({std::fabs(e.normal.x), std::fabs(e.normal.y), std::fabs(e.normal.z)}), 0.999);
    }
  }
}

}  // namespace
}  // namespace anatomesh
