// The geometric metric against the size formula on analytic surfaces, gradation checked by an
// independent loop over the edges, user sizes, .sol round trips and bad inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <queue>
#include <random>

#include "analytic_surfaces.h"
#include "anatomesh/metric/geometric_metric.h"
#include "anatomesh/metric/metric_operations.h"
#include "anatomesh/mesh_io/solution_io.h"
#include "test_support.h"

namespace anatomesh {
namespace {

double formula_size(double radius, double hausdorff) { return 2.0 * std::sqrt(hausdorff * (2.0 * radius - hausdorff)); }

TEST(GeometricSize, FollowsTheChordFormulaAndClamps) {
  EXPECT_DOUBLE_EQ(geometric_size(1.0 / 10.0, 0.01, 1e-4, 100.0), formula_size(10.0, 0.01));
  EXPECT_DOUBLE_EQ(geometric_size(-1.0 / 10.0, 0.01, 1e-4, 100.0), formula_size(10.0, 0.01));  // sign does not matter
  // The chord of that length deviates from the arc by exactly ε.
  const double h = geometric_size(1.0 / 10.0, 0.01, 1e-4, 100.0);
  EXPECT_NEAR(10.0 - std::sqrt(100.0 - h * h / 4.0), 0.01, 1e-12);
  EXPECT_DOUBLE_EQ(geometric_size(0.0, 0.01, 1e-4, 3.0), 3.0);     // flat: h_max
  EXPECT_DOUBLE_EQ(geometric_size(1e-9, 0.01, 1e-4, 3.0), 3.0);    // nearly flat: clamped to h_max
  EXPECT_DOUBLE_EQ(geometric_size(1e6, 0.01, 0.5, 3.0), 0.5);      // tiny radius: clamped to h_min
  // ρ below ε: the diameter, continuous at ρ = ε.
  EXPECT_DOUBLE_EQ(geometric_size(1.0 / 0.004, 0.01, 1e-6, 3.0), 0.008);
  EXPECT_NEAR(geometric_size(1.0 / 0.01, 0.01, 1e-6, 3.0), 0.02, 1e-15);
}

double smallest_size(const SymmetricMatrix3& m) { return size_range(m)[0]; }
double largest_size(const SymmetricMatrix3& m) { return size_range(m)[1]; }

TEST(GeometricMetric, SphereIsIsotropicWithTheFormulaSize) {
  const double radius = 5.0, hausdorff = 0.01;
  for (bool anisotropic : {false, true}) {
    SurfaceMesh sphere = testing::make_icosphere(4, radius);
    MetricReport report;
    const MetricField field = compute_metric(sphere, {.hausdorff = hausdorff, .h_min = 1e-3, .h_max = 10.0, .anisotropic = anisotropic}, &report);
    const double expected = formula_size(radius, hausdorff);
    for (std::uint32_t i = 0; i < sphere.vertex_slot_count(); ++i) {
      const auto range = size_range(field.metrics[i]);
      EXPECT_NEAR(range[0], expected, 0.05 * expected) << i;
      EXPECT_NEAR(range[1], expected, 0.05 * expected) << i;
      EXPECT_LT(range[1] / range[0], 1.05) << "sphere metric of vertex " << i << " is not isotropic";
    }
    EXPECT_LT(report.anisotropy_max, 1.05);
    EXPECT_EQ(report.multi_side_vertex_count, 0u);
  }
}

TEST(GeometricMetric, CylinderIsAnisotropicAlongTheAxis) {
  const double radius = 2.0, height = 8.0, hausdorff = 0.01, h_max = 3.0;
  SurfaceMesh cylinder = testing::make_cylinder(64, radius, height);
  MetricReport report;
  MetricOptions options{.hausdorff = hausdorff, .h_min = 1e-3, .h_max = h_max, .gradation = 1e6, .anisotropic = true};
  const MetricField ungraded = compute_metric(cylinder, options, &report);
  options.gradation = 1.3;
  const MetricField graded = compute_metric(cylinder, options, &report);
  const double around = formula_size(radius, hausdorff);
  const double margin = 3.0 * 2.0 * std::numbers::pi * radius / 64 + 1e-9;
  std::size_t interior = 0;
  for (std::uint32_t i = 0; i < cylinder.vertex_slot_count(); ++i) {
    const Vector3& p = cylinder.position(VertexId(i));
    if (p.z < margin || p.z > height - margin) continue;
    ++interior;
    for (const MetricField* field : {&ungraded, &graded}) {
      const SymmetricMatrix3& m = field->metrics[i];
      // h_max along the axis, the chord size around, the surface size across.
      EXPECT_NEAR(directional_size(m, {0, 0, 1}), h_max, 0.05 * h_max) << i;
      EXPECT_NEAR(directional_size(m, testing::cylinder_curvatures(p, radius).direction_max), around, 0.05 * around) << i;
      EXPECT_NEAR(directional_size(m, normalized(Vector3{p.x, p.y, 0})), around, 0.05 * around) << i;
    }
    // Gradation keeps the anisotropy where the field is smooth.
    const double ratio_before = largest_size(ungraded.metrics[i]) / smallest_size(ungraded.metrics[i]);
    const double ratio_after = largest_size(graded.metrics[i]) / smallest_size(graded.metrics[i]);
    EXPECT_GT(ratio_after, 0.95 * ratio_before) << i;
    EXPECT_GT(ratio_after, 0.9 * h_max / around) << i;
  }
  EXPECT_GT(interior, 1000u);
  // Isotropic variant: the smaller size, everywhere.
  options.anisotropic = false;
  const MetricField isotropic = compute_metric(cylinder, options);
  for (std::uint32_t i = 0; i < cylinder.vertex_slot_count(); ++i) {
    const Vector3& p = cylinder.position(VertexId(i));
    if (p.z < margin || p.z > height - margin) continue;
    EXPECT_NEAR(smallest_size(isotropic.metrics[i]), around, 0.05 * around);
    EXPECT_NEAR(largest_size(isotropic.metrics[i]), around, 0.05 * around);
  }
}

TEST(GeometricMetric, TorusAndEllipsoidSizesMatchTheFormula) {
  const double hausdorff = 0.005;
  {
    SurfaceMesh torus = testing::make_torus(256, 64, 3.0, 1.0);
    const MetricField field = compute_metric(torus, {.hausdorff = hausdorff, .h_min = 1e-4, .h_max = 100.0, .gradation = 1e6, .anisotropic = true});
    for (std::uint32_t i = 0; i < torus.vertex_slot_count(); ++i) {
      const Vector3& p = torus.position(VertexId(i));
      const auto truth = testing::torus_curvatures(p, 3.0, 1.0);
      const double expected_small = geometric_size(std::max(std::fabs(truth.curvature_min), std::fabs(truth.curvature_max)), hausdorff, 1e-4, 100.0);
      EXPECT_NEAR(smallest_size(field.metrics[i]), expected_small, 0.05 * expected_small) << i;
      // Around the tube the size is that of radius r = 1.
      const Vector3 ring_center = normalized(Vector3{p.x, p.y, 0}) * 3.0;
      const Vector3 around_tube = normalized(cross(normalized(p - ring_center), normalized(Vector3{-p.y, p.x, 0})));
      EXPECT_NEAR(directional_size(field.metrics[i], around_tube), expected_small, 0.05 * expected_small) << i;
    }
  }
  {
    const double a = 3.0, b = 2.0, c = 1.5;
    SurfaceMesh ellipsoid = testing::make_ellipsoid(5, a, b, c);
    const MetricField field = compute_metric(ellipsoid, {.hausdorff = hausdorff, .h_min = 1e-4, .h_max = 100.0, .gradation = 1e6, .anisotropic = true});
    for (std::uint32_t i = 0; i < ellipsoid.vertex_slot_count(); ++i) {
      const auto truth = testing::ellipsoid_curvatures(ellipsoid.position(VertexId(i)), a, b, c);
      const auto range = size_range(field.metrics[i]);
      const double expected_small = geometric_size(truth.curvature_max, hausdorff, 1e-4, 100.0);
      const double expected_large = geometric_size(truth.curvature_min, hausdorff, 1e-4, 100.0);
      EXPECT_NEAR(range[0], expected_small, 0.05 * expected_small) << i;
      EXPECT_NEAR(range[1], expected_large, 0.05 * expected_large) << i;
    }
  }
}

// The size-variation bound of METHOD.md §3, measured independently of grade_metric: directional
// sizes at both ends, the edge length in the metric by a fine midpoint rule over sizes varying
// linearly, c = max(h_A/h_B, h_B/h_A)^(1/l).
double worst_gradation(const SurfaceMesh& mesh, const MetricField& field) {
  double worst = 1.0;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    const TriangleVertices v = mesh.triangle(TriangleId(t));
    for (int k = 0; k < 3; ++k) {
      const Vector3 a = mesh.position(VertexId(v[k])), b = mesh.position(VertexId(v[(k + 1) % 3]));
      const Vector3 unit = normalized(b - a);
      const double size_a = 1.0 / std::sqrt(field.metrics[v[k]].quadratic_form(unit));
      const double size_b = 1.0 / std::sqrt(field.metrics[v[(k + 1) % 3]].quadratic_form(unit));
      double length = 0.0;
      const int steps = 400;
      for (int s = 0; s < steps; ++s) {
        const double u = (s + 0.5) / steps;
        length += distance(a, b) / ((1 - u) * size_a + u * size_b) / steps;
      }
      worst = std::max(worst, std::pow(std::max(size_a / size_b, size_b / size_a), 1.0 / length));
    }
  }
  return worst;
}

TEST(Gradation, NoEdgeViolatesTheBoundOnRandomFields) {
  SurfaceMesh sphere = testing::make_icosphere(3, 2.0);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> log_size(std::log(0.005), std::log(1.0));
  std::normal_distribution<double> gauss;
  for (double gradation : {1.1, 1.3, 2.0}) {
    for (bool anisotropic : {false, true}) {
      MetricField field;
      field.anisotropic = anisotropic;
      for (std::uint32_t i = 0; i < sphere.vertex_slot_count(); ++i) {
        if (!anisotropic) {
          field.metrics.push_back(SymmetricMatrix3::isotropic(std::exp(log_size(random))));
        } else {
          const Vector3 x = normalized(Vector3{gauss(random), gauss(random), gauss(random)});
          const Vector3 y = normalized(cross(x, Vector3{gauss(random), gauss(random), gauss(random)}));
          field.metrics.push_back(metric_from_sizes(x, y, cross(x, y), std::exp(log_size(random)), std::exp(log_size(random)),
                                                    std::exp(log_size(random))));
        }
      }
      ASSERT_GT(worst_gradation(sphere, field), 2.0 * gradation);  // the raw field violates it widely
      const MetricField before = field;
      const GradationReport report = grade_metric(sphere, field, gradation);
      EXPECT_GT(report.corrections, 0u);
      EXPECT_LE(worst_gradation(sphere, field), gradation * (1 + 1e-4)) << "beta " << gradation << (anisotropic ? " aniso" : " iso");
      // Gradation only ever reduces sizes.
      for (std::uint32_t i = 0; i < sphere.vertex_slot_count(); ++i) {
        for (int k = 0; k < 20; ++k) {
          const Vector3 u = normalized(Vector3{gauss(random), gauss(random), gauss(random)});
          EXPECT_GE(field.metrics[i].quadratic_form(u), before.metrics[i].quadratic_form(u) * (1 - 1e-9));
        }
      }
    }
  }
}

// Frames that turn from vertex to vertex (a torus's principal directions) at a gradation near 1:
// intersections of crossing metrics drifted below the smallest size in the field (a probe: a third
// of it, and 5x the triangles of the isotropic field). A graded field needs no size below it; the
// floor's one intersection with each vertex's own metric (so that no size grows) may leave it a
// few percent under.
TEST(Gradation, TurningFramesNeverGoBelowTheFieldsSmallestSize) {
  const double major = 11.0, minor = 4.0, along = 2.5, across = 0.8;
  const SurfaceMesh torus = testing::make_torus(48, 20, major, minor);
  MetricField field;
  field.anisotropic = true;
  for (std::uint32_t i = 0; i < torus.vertex_slot_count(); ++i) {
    const Vector3 p = torus.position(VertexId(i));
    const Vector3 ring = normalized(Vector3{p.x, p.y, 0.0});
    const Vector3 toroidal = normalized(Vector3{-p.y, p.x, 0.0});
    const Vector3 normal = normalized(p - major * ring);
    field.metrics.push_back(metric_from_sizes(toroidal, cross(normal, toroidal), normal, along, across, across));
  }
  for (const double gradation : {1.0, 1.01, 1.3}) {
    MetricField graded = field;
    const GradationReport report = grade_metric(torus, graded, gradation);
    double smallest = std::numeric_limits<double>::infinity();
    for (const SymmetricMatrix3& metric : graded.metrics) smallest = std::min(smallest, size_range(metric)[0]);
    EXPECT_GE(smallest, 0.9 * across) << "beta " << gradation << ", " << report.floored_vertices << " floored";
    if (gradation == 1.0) {
      // The uniform field of the smallest size is where β = 1 leads (and the floor is needed).
      double largest = 0.0;
      for (const SymmetricMatrix3& metric : graded.metrics) largest = std::max(largest, size_range(metric)[1]);
      EXPECT_LT(largest, along);
      EXPECT_GT(report.floored_vertices, 0u);
    }
  }
}

TEST(Gradation, SizesGrowAwayFromOneSmallFeatureAtTheAllowedRate) {
  const SurfaceMesh grid = testing::make_grid(40, 40, 0.5);
  const double h_small = 0.05, h_large = 4.0, gradation = 1.4;
  const std::uint32_t feature = 20 * 41 + 20;  // the centre vertex
  MetricField field;
  field.metrics.assign(grid.vertex_slot_count(), SymmetricMatrix3::isotropic(h_large));
  field.metrics[feature] = SymmetricMatrix3::isotropic(h_small);
  grade_metric(grid, field, gradation);
  // Independent: Dijkstra over the edges from the feature; the bound h_B <= h_A + |AB| ln β
  // chained along the shortest path gives h = min(h_large, h_small + d·ln β), and no smaller
  // size is needed.
  std::vector<double> d(grid.vertex_slot_count(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  d[feature] = 0.0;
  queue.push({0.0, feature});
  while (!queue.empty()) {
    const auto [distance_here, u] = queue.top();
    queue.pop();
    if (distance_here > d[u]) continue;
    grid.for_each_corner_around(VertexId(u), [&](Corner c) {
      for (const Corner other : {SurfaceMesh::next(c), SurfaceMesh::prev(c)}) {
        const std::uint32_t w = grid.vertex(other).index();
        const double candidate = d[u] + distance(grid.position(VertexId(u)), grid.position(VertexId(w)));
        if (candidate < d[w]) {
          d[w] = candidate;
          queue.push({candidate, w});
        }
      }
    });
  }
  std::size_t grown = 0;
  for (std::uint32_t i = 0; i < grid.vertex_slot_count(); ++i) {
    const double expected = std::min(h_large, h_small + d[i] * std::log(gradation));
    EXPECT_NEAR(1.0 / std::sqrt(field.metrics[i].xx), expected, 1e-6 * expected) << "vertex " << i << " at distance " << d[i];
    if (expected < h_large) ++grown;
  }
  EXPECT_GT(grown, 100u);  // the feature's influence reaches well beyond its ring
  EXPECT_LE(worst_gradation(grid, field), gradation * (1 + 1e-4));
}

TEST(GeometricMetric, UserSizesAreIntersected) {
  SurfaceMesh sphere = testing::make_icosphere(3, 5.0);
  const MetricField plain = compute_metric(sphere, {.hausdorff = 0.01, .h_max = 10.0});
  const double geometric = smallest_size(plain.metrics[0]);
  // A constant h_size below the geometric size wins; above it changes nothing.
  const MetricField small = compute_metric(sphere, {.hausdorff = 0.01, .h_max = 10.0, .h_size = 0.5 * geometric});
  const MetricField large = compute_metric(sphere, {.hausdorff = 0.01, .h_max = 10.0, .h_size = 3.0 * geometric});
  for (std::uint32_t i = 0; i < sphere.vertex_slot_count(); ++i) {
    EXPECT_NEAR(largest_size(small.metrics[i]), 0.5 * geometric, 1e-9);
    EXPECT_NEAR(smallest_size(large.metrics[i]), smallest_size(plain.metrics[i]), 1e-9);
  }
  // A per-vertex field: half the vertices get a tiny size, graded outward from them.
  MetricOptions options{.hausdorff = 0.01, .h_max = 10.0, .anisotropic = true};
  options.user_metric.assign(sphere.vertex_slot_count(), SymmetricMatrix3::isotropic(100.0));
  for (std::uint32_t i = 0; i < sphere.vertex_slot_count(); ++i) {
    if (sphere.position(VertexId(i)).z > 4.0) options.user_metric[i] = SymmetricMatrix3::isotropic(0.05);
  }
  const MetricField user = compute_metric(sphere, options);
  const MetricField plain_anisotropic = compute_metric(sphere, {.hausdorff = 0.01, .h_max = 10.0, .anisotropic = true});
  for (std::uint32_t i = 0; i < sphere.vertex_slot_count(); ++i) {
    if (sphere.position(VertexId(i)).z > 4.0) {
      EXPECT_NEAR(largest_size(user.metrics[i]), 0.05, 1e-9);
    }
    EXPECT_LE(largest_size(user.metrics[i]), largest_size(plain_anisotropic.metrics[i]) * (1 + 1e-9));
  }
}

// A size file of 1e-6 mm made the remesher run without end: given sizes are held to h_min, in
// every direction, as MMG truncates a given metric, and the report counts the vertices raised.
TEST(GeometricMetric, GivenSizesAreHeldToHMin) {
  SurfaceMesh sphere = testing::make_icosphere(3, 5.0);
  for (const bool anisotropic : {false, true}) {
    MetricOptions options{.hausdorff = 0.01, .h_min = 0.1, .h_max = 10.0, .anisotropic = anisotropic};
    options.user_metric.assign(sphere.vertex_slot_count(), SymmetricMatrix3::isotropic(1e-6));
    options.user_metric[0] = SymmetricMatrix3::isotropic(2.0);  // above h_min: kept as the geometric metric makes it
    MetricReport report;
    const MetricField field = compute_metric(sphere, options, &report);
    EXPECT_EQ(report.h_min_raised_vertex_count, sphere.vertex_count() - 1);
    for (std::uint32_t i = 0; i < sphere.vertex_slot_count(); ++i) {
      EXPECT_GE(smallest_size(field.metrics[i]), 0.1 * (1 - 1e-9)) << "vertex " << i;
    }
    EXPECT_NEAR(report.size_min_mm, 0.1, 1e-9);
  }
}

// A 10 x 10 x 0.5 mm slab: flat faces ask for h_max everywhere, but each of its eight corners is
// 0.5 mm from another, and gets that size with the corner proximity on (h_max with it off).
TEST(GeometricMetric, CloseCornersBoundTheirSizes) {
  for (const bool proximity : {false, true}) {
    // make_cube's faces carry labels; the slab is one label, so its corners are ridge corners.
    const SurfaceMesh cube = testing::make_cube(1.0);
    std::vector<Vector3> positions;
    for (const Vector3& p : cube.positions()) positions.push_back({10.0 * p.x, 10.0 * p.y, 0.5 * p.z});
    std::vector<std::array<std::uint32_t, 3>> triangles;
    for (std::uint32_t t = 0; t < cube.triangle_slot_count(); ++t) triangles.push_back(cube.triangle(TriangleId(t)));
    SurfaceMesh slab = SurfaceMesh::from_triangles(positions, triangles);
    MetricReport report;
    const MetricField field =
        compute_metric(slab, {.hausdorff = 0.01, .h_min = 0.05, .h_max = 20.0, .gradation = 1e6, .corner_proximity = proximity}, &report);
    for (std::uint32_t i = 0; i < slab.vertex_slot_count(); ++i) {
      ASSERT_TRUE(slab.vertex_tags(VertexId(i)) & kVertexCorner);
      if (proximity) {
        EXPECT_NEAR(largest_size(field.metrics[i]), 0.5, 1e-9);
      } else {
        EXPECT_NEAR(smallest_size(field.metrics[i]), 20.0, 1e-9);
      }
    }
    EXPECT_EQ(report.proximity_sized_vertex_count, proximity ? 8u : 0u);
  }
}

// A flat 20 mm square with a label strip 0.5 mm wide down its middle: the two pairs of junction
// corners where the strip meets the rim are 0.5 mm apart, but corners on label interfaces keep
// their curvature sizes (here h_max), so the small labels' areas are not refined away.
TEST(GeometricMetric, LabelJunctionCornersKeepTheirSizes) {
  const SurfaceMesh grid = testing::make_grid(40, 40, 0.5);
  std::vector<Vector3> positions(grid.positions().begin(), grid.positions().end());
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::int32_t> labels;
  for (std::uint32_t t = 0; t < grid.triangle_slot_count(); ++t) {
    const auto v = grid.triangle(TriangleId(t));
    triangles.push_back(v);
    const double x = (positions[v[0]].x + positions[v[1]].x + positions[v[2]].x) / 3.0;
    labels.push_back(x < 10.0 ? 1 : (x < 10.5 ? 2 : 3));
  }
  SurfaceMesh strip = SurfaceMesh::from_triangles(positions, triangles, labels);
  MetricReport report;
  const MetricField field =
      compute_metric(strip, {.hausdorff = 0.01, .h_min = 0.05, .h_max = 10.0, .gradation = 1e6, .corner_proximity = true}, &report);
  std::size_t junctions = 0;
  for (std::uint32_t i = 0; i < strip.vertex_slot_count(); ++i) {
    const Vector3& p = strip.position(VertexId(i));
    if ((std::abs(p.x - 10.0) < 1e-9 || std::abs(p.x - 10.5) < 1e-9) && (p.y < 1e-9 || p.y > 20.0 - 1e-9)) {
      ++junctions;
      EXPECT_TRUE(strip.vertex_tags(VertexId(i)) & kVertexCorner);
      EXPECT_NEAR(smallest_size(field.metrics[i]), 10.0, 1e-9) << p.x << " " << p.y;
    }
  }
  EXPECT_EQ(junctions, 4u);
  EXPECT_EQ(report.proximity_sized_vertex_count, 0u);  // the rim's four corners are 20 mm apart
}

TEST(GeometricMetric, SolutionRoundTrip) {
  testing::TemporaryDirectory folder;
  SurfaceMesh torus = testing::make_torus(48, 16, 3.0, 1.0);
  for (bool anisotropic : {false, true}) {
    const MetricField field = compute_metric(torus, {.hausdorff_relative = 0.001, .anisotropic = anisotropic});
    const auto path = folder / (anisotropic ? "tensor.sol" : "size.sol");
    write_medit_solution(to_solution(field), path);
    const VertexSolution read = read_medit_solution(path);
    EXPECT_EQ(read.kind, anisotropic ? VertexSolution::Kind::kTensor : VertexSolution::Kind::kScalar);
    const std::vector<SymmetricMatrix3> back = user_metric_from_solution(read, torus.vertex_count(), path.string());
    ASSERT_EQ(back.size(), field.metrics.size());
    for (std::size_t i = 0; i < back.size(); ++i) {
      for (const Vector3& u : {Vector3{1, 0, 0}, Vector3{0, 1, 0}, normalized(Vector3{1, 1, 1})}) {
        EXPECT_NEAR(back[i].quadratic_form(u), field.metrics[i].quadratic_form(u), 1e-6 * field.metrics[i].quadratic_form(u));
      }
    }
  }
}

TEST(GeometricMetric, BadInputsGiveClearErrors) {
  SurfaceMesh sphere = testing::make_icosphere(2, 1.0);
  testing::expect_error([&] { compute_metric(sphere, {.hausdorff = 0.01, .h_min = 0.5, .h_max = 0.1}); }, {"h_min", "exceeds h_max"});
  testing::expect_error([&] { compute_metric(sphere, {.hausdorff = -0.01}); }, {"hausdorff", "positive"});
  testing::expect_error([&] { compute_metric(sphere, {.hausdorff = 0.0, .hausdorff_relative = 0.0}); }, {"hausdorff_relative"});
  testing::expect_error([&] { compute_metric(sphere, {.hausdorff = 0.01, .gradation = 0.9}); }, {"gradation", "at least 1"});
  MetricOptions wrong_count{.hausdorff = 0.01};
  wrong_count.user_metric.assign(5, SymmetricMatrix3::identity());
  testing::expect_error([&] { compute_metric(sphere, wrong_count); }, {"user metric", "5 values", "162 vertices"});
  VertexSolution sizes;
  sizes.scalars = {1.0, 2.0, 3.0};
  testing::expect_error([&] { user_metric_from_solution(sizes, 162, "sizes.sol"); }, {"sizes.sol", "3 values", "162 vertices"});
  sizes.scalars = {1.0, -2.0, 3.0};
  testing::expect_error([&] { user_metric_from_solution(sizes, 3, "sizes.sol"); }, {"sizes.sol", "vertex 2", "not positive"});
  VertexSolution tensors;
  tensors.kind = VertexSolution::Kind::kTensor;
  tensors.tensors = {SymmetricMatrix3::identity(), SymmetricMatrix3{1, 2, 0, 1, 0, 1}};
  testing::expect_error([&] { user_metric_from_solution(tensors, 2, "metric.sol"); }, {"metric.sol", "vertex 2", "positive definite"});
  SurfaceMesh empty;
  testing::expect_error([&] { compute_metric(empty, {.hausdorff = 0.01}); }, {"empty"});
}

}  // namespace
}  // namespace anatomesh
