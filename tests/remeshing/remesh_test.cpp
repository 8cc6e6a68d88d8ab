// The remesher on analytic surfaces and one real scan: unit edges in the metric, shapes, and the
// promises measured by the verification module (two-sided Hausdorff by dense sampling, exact
// self-intersection test, topology, per-label area), never by the remesher's own bookkeeping.
#include <gtest/gtest.h>

#include <iostream>

#include <map>

#include "../metric/analytic_surfaces.h"
#include "anatomesh/core/error.h"
#include "anatomesh/features/detect_features.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/metric/geometric_metric.h"
#include "anatomesh/remeshing/remesh.h"
#include "anatomesh/simplification/simplify.h"
#include "anatomesh/verification/hausdorff.h"
#include "anatomesh/verification/self_intersection.h"
#include "anatomesh/verification/surface_check.h"
#include "anatomesh/volume/tetrahedralize.h"
#include "test_support.h"

namespace anatomesh {
namespace {

MetricField uniform_metric(const SurfaceMesh& mesh, double size) {
  return {std::vector<SymmetricMatrix3>(mesh.vertex_slot_count(), SymmetricMatrix3::isotropic(size)), false};
}

// The checks every remeshed surface must pass, measured independently.
void expect_promises_kept(const SurfaceMesh& input, const SurfaceMesh& output, double epsilon) {
  const HausdorffReport distance = measure_hausdorff(output, input, {.tolerance_mm = epsilon});
  EXPECT_LE(distance.max_mm, 1.02 * epsilon) << "result->input " << distance.from_first_max_mm << ", input->result "
                                             << distance.from_second_max_mm;
  const SurfaceCheckReport before = check_surface(input), after = check_surface(output);
  EXPECT_TRUE(after.manifold);
  EXPECT_EQ(after.euler_characteristic, before.euler_characteristic);
  EXPECT_EQ(after.component_count, before.component_count);
  EXPECT_EQ(after.closed, before.closed);
  EXPECT_EQ(after.degenerate_triangle_count, 0u);
  EXPECT_EQ(find_self_intersections(output).intersecting_pair_count, 0u);
  EXPECT_EQ(output.validate(), "");
}

TEST(Remesh, RefinesASphereIntoAUnitMeshOfItsGeometricMetric) {
  SurfaceMesh mesh = testing::make_icosphere(2, 10.0);  // 320 triangles, edges ~2.6 mm
  const SurfaceMesh input = mesh;
  const double epsilon = 0.02;
  MetricOptions metric_options;
  metric_options.hausdorff = 0.5 * epsilon;
  const MetricField metric = compute_metric(mesh, metric_options);
  RemeshReport report;
  const MetricField result = remesh(mesh, metric, {.hausdorff = epsilon}, &report);
  EXPECT_GT(mesh.triangle_count(), 4 * input.triangle_count());
  EXPECT_EQ(result.metrics.size(), mesh.vertex_slot_count());
  EXPECT_GE(report.output_unit_mesh.fraction_unit_edges, 0.95);
  EXPECT_GE(report.output_unit_mesh.mean_quality, 0.9);
  EXPECT_GE(report.output_unit_mesh.min_quality, 0.3);
  EXPECT_LT(report.input_unit_mesh.fraction_unit_edges, 0.2);  // the input was far from unit
  EXPECT_GT(report.split_count, 0u);
  expect_promises_kept(input, mesh, epsilon);
}

TEST(Remesh, CoarsensADenseSphereToAUniformSize) {
  SurfaceMesh mesh = testing::make_icosphere(5, 10.0);  // 20,480 triangles, edges ~0.33 mm
  const SurfaceMesh input = mesh;
  RemeshReport report;
  remesh(mesh, uniform_metric(mesh, 1.5), {.hausdorff = 0.1}, &report);
  EXPECT_LT(mesh.triangle_count(), input.triangle_count() / 8);
  EXPECT_GT(report.collapse_count, 0u);
  EXPECT_GE(report.output_unit_mesh.fraction_unit_edges, 0.95);
  EXPECT_GE(report.output_unit_mesh.mean_quality, 0.9);
  EXPECT_GE(report.output_unit_mesh.min_quality, 0.3);
  expect_promises_kept(input, mesh, 0.1);
  // The estimate the call checks first: the sphere's area in the metric over a unit triangle's
  // (4π·10² / 1.5² / (√3/4) = 1,290), within the 20% that a polyhedron's smaller area and the
  // unit mesh's spread of lengths leave.
  EXPECT_NEAR(static_cast<double>(report.estimated_triangle_count), 1290.0, 0.2 * 1290.0);
  EXPECT_NEAR(static_cast<double>(mesh.triangle_count()), static_cast<double>(report.estimated_triangle_count),
              0.3 * static_cast<double>(report.estimated_triangle_count));
}

// A metric asking for more triangles than max_triangles is refused before any work, with its
// estimate: a thin slab whose corners were held to h_min ran on without end.
TEST(Remesh, RefusesAMetricThatAsksForTooManyTriangles) {
  SurfaceMesh mesh = testing::make_icosphere(2, 10.0);
  const SurfaceMesh input = mesh;
  testing::expect_error([&] { remesh(mesh, uniform_metric(mesh, 0.1), {.hausdorff = 0.1, .max_triangles = 100000}); },
                        {"remesh: the metric asks for about 28", "more than max_triangles (100000)"});  // 4π·10²/0.1²/(√3/4) = 290,215 on the sphere
  EXPECT_EQ(mesh.triangle_count(), input.triangle_count());
  testing::expect_error([&] { remesh(mesh, uniform_metric(mesh, 1.0), {.hausdorff = 0.1, .max_triangles = 10}); },
                        {"max_triangles must be in [1000, 1e9]"});
}

TEST(Remesh, KeepsCornersAndRidgesOfACube) {
  SurfaceMesh mesh = testing::make_cube(10.0);  // 12 triangles: every edge a ridge or a diagonal
  const SurfaceMesh input = mesh;
  RemeshReport report;
  remesh(mesh, uniform_metric(mesh, 1.0), {.hausdorff = 0.01}, &report);
  EXPECT_EQ(report.features.corner_vertex_count, 8u);
  EXPECT_GE(report.output_unit_mesh.fraction_unit_edges, 0.95);
  EXPECT_GE(report.output_unit_mesh.min_quality, 0.3);
  // Every corner is still a vertex, every vertex still on the cube, the area unchanged.
  const auto box = input.bounding_box();
  int corners = 0;
  for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) {
    const Vector3& p = mesh.position(VertexId(v));
    int on_faces = 0;
    for (int axis = 0; axis < 3; ++axis) {
      on_faces += std::abs(p[axis] - box[0][axis]) < 1e-9 || std::abs(p[axis] - box[1][axis]) < 1e-9;
    }
    EXPECT_GE(on_faces, 1) << "vertex " << v << " left the cube";
    corners += on_faces == 3;
  }
  EXPECT_EQ(corners, 8);
  EXPECT_NEAR(check_surface(mesh).area_mm2, 600.0, 1e-6);
  expect_promises_kept(input, mesh, 0.01);
}

// A tall, leaning tetrahedron with flat faces, in a uniform metric: three ridges meet at its apex
// at 12.7°, 16.6° and 16.7°, and the ridges have different lengths. Every promise holds, the four
// corners stay, and the quality floor of 0.3 holds: the worst triangle is the one at the
// apex between the ridges 12.7° apart (an isosceles triangle with that apex angle has quality
// 0.37). Until the crossing guard took nearly coplanar points as coplanar, it refused hundreds of
// splits on the flat faces, as crossings of two triangles of one fan, and the minimum was 0.10.
TEST(Remesh, LeaningTetrahedronWithANarrowApexKeepsItsPromises) {
  const std::vector<Vector3> points{{0.0, 0.0, 0.0}, {7.0, 0.0, 0.0}, {2.0, 5.0, 0.0}, {4.0, 1.0, 24.0}};
  const std::vector<TriangleVertices> triangles{{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  const SurfaceMesh input = SurfaceMesh::from_triangles(points, triangles, {1, 1, 1, 1}, "leaning tetrahedron");
  for (const double size : {0.7, 1.0, 1.5}) {
    SCOPED_TRACE("size " + std::to_string(size));
    SurfaceMesh mesh = input;
    RemeshReport report;
    remesh(mesh, uniform_metric(mesh, size), {.hausdorff = 0.05}, &report);
    EXPECT_EQ(report.features.corner_vertex_count, 4u);
    EXPECT_GE(report.output_unit_mesh.min_quality, 0.3);
    EXPECT_GE(report.output_unit_mesh.fraction_unit_edges, 0.9);
    EXPECT_GE(report.output_unit_mesh.mean_quality, 0.88);
    EXPECT_EQ(report.refusal_counts[static_cast<std::size_t>(RemeshRefusal::kSelfIntersection)], 0u);
    expect_promises_kept(input, mesh, 0.05);
  }
}

TEST(Remesh, KeepsTheBoundaryOfAnOpenSheet) {
  SurfaceMesh mesh = testing::make_grid(20, 20, 0.5);  // 10 mm square of 0.5 mm cells, open
  const SurfaceMesh input = mesh;
  RemeshReport report;
  remesh(mesh, uniform_metric(mesh, 1.5), {.hausdorff = 0.01}, &report);
  EXPECT_GT(report.features.boundary_edge_count, 0u);
  EXPECT_GT(report.collapse_count, 0u);
  EXPECT_LT(mesh.triangle_count(), input.triangle_count() / 4);
  EXPECT_GE(report.output_unit_mesh.fraction_unit_edges, 0.9);
  // Still the same square: the area, every vertex in the plane, the four corners kept.
  EXPECT_NEAR(check_surface(mesh).area_mm2, 100.0, 1e-9);
  int corners = 0;
  for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) {
    const Vector3& p = mesh.position(VertexId(v));
    EXPECT_NEAR(p.z, 0.0, 1e-12);
    corners += (std::abs(p.x) < 1e-12 || std::abs(p.x - 10.0) < 1e-12) && (std::abs(p.y) < 1e-12 || std::abs(p.y - 10.0) < 1e-12);
  }
  EXPECT_EQ(corners, 4);
  EXPECT_EQ(check_surface(mesh).boundary_edge_count > 0, true);
  expect_promises_kept(input, mesh, 0.01);
}

TEST(Remesh, CarriesLabelsAndKeepsTheirAreas) {
  SurfaceMesh mesh = testing::make_icosphere(4, 10.0);
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    const auto v = mesh.triangle(TriangleId(t));
    const double z = mesh.position(VertexId(v[0])).z + mesh.position(VertexId(v[1])).z + mesh.position(VertexId(v[2])).z;
    mesh.set_label(TriangleId(t), z > 4.0 ? 7 : 3);
  }
  const SurfaceMesh input = mesh;
  const double epsilon = 0.05;
  MetricOptions metric_options;
  metric_options.hausdorff = 0.5 * epsilon;
  RemeshReport report;
  remesh(mesh, compute_metric(mesh, metric_options), {.hausdorff = epsilon}, &report);
  EXPECT_GT(report.features.label_interface_edge_count, 0u);
  const auto before = area_per_label(input), after = area_per_label(mesh);
  ASSERT_EQ(after.size(), 2u);
  for (const auto& [label, area] : before) EXPECT_NEAR(after.at(label) / area, 1.0, 0.01) << "label " << label;
  EXPECT_GE(report.output_unit_mesh.fraction_unit_edges, 0.9);
  expect_promises_kept(input, mesh, epsilon);
}

TEST(Remesh, AnisotropicMetricStretchesTrianglesAlongACylinder) {
  SurfaceMesh mesh = testing::make_cylinder(96, 5.0, 40.0);  // open: its two rims are boundary lines
  const SurfaceMesh input = mesh;
  const double epsilon = 0.02;
  MetricOptions metric_options;
  metric_options.hausdorff = 0.5 * epsilon;
  metric_options.h_max = 8.0;
  metric_options.anisotropic = true;
  const MetricField anisotropic = compute_metric(mesh, metric_options);
  SurfaceMesh isotropic_mesh = mesh;
  metric_options.anisotropic = false;
  const MetricField isotropic = compute_metric(isotropic_mesh, metric_options);
  RemeshReport report, isotropic_report;
  remesh(mesh, anisotropic, {.hausdorff = epsilon}, &report);
  remesh(isotropic_mesh, isotropic, {.hausdorff = epsilon}, &isotropic_report);
  EXPECT_TRUE(report.anisotropic);
  EXPECT_GE(report.output_unit_mesh.fraction_unit_edges, 0.9);
  EXPECT_GE(report.output_unit_mesh.mean_quality, 0.85);
  // Sizes along the axis are the larger ones: far fewer triangles than the isotropic unit mesh.
  EXPECT_LT(3 * mesh.triangle_count(), isotropic_mesh.triangle_count());
  expect_promises_kept(input, mesh, epsilon);
  expect_promises_kept(input, isotropic_mesh, epsilon);
}

TEST(Remesh, RejectsBadOptionsAndMetrics) {
  SurfaceMesh mesh = testing::make_icosphere(1, 1.0);
  const MetricField metric = uniform_metric(mesh, 0.3);
  testing::expect_error([&] { remesh(mesh, metric, {}); }, {"exactly one of hausdorff"});
  testing::expect_error([&] { remesh(mesh, metric, {.hausdorff = 0.1, .hausdorff_relative = 0.01}); }, {"exactly one of hausdorff"});
  testing::expect_error([&] { remesh(mesh, metric, {.hausdorff = -1.0}); }, {"hausdorff must be positive"});
  testing::expect_error([&] { remesh(mesh, metric, {.hausdorff = 0.1, .iterations = 0}); }, {"iterations"});
  testing::expect_error([&] { remesh(mesh, {{SymmetricMatrix3::isotropic(1.0)}, false}, {.hausdorff = 0.1}); },
                        {"1 tensors for 42 vertex slots"});
  MetricField singular = metric;
  singular.metrics[5] = {1, 0, 0, 0, 0, 0};
  testing::expect_error([&] { remesh(mesh, singular, {.hausdorff = 0.1}); }, {"metric of vertex 5", "not positive definite"});
}

TEST(UnitMeshReport, MeasuresLengthsAndQualitiesInTheMetric) {
  const std::vector<Vector3> points{{0, 0, 0}, {2, 0, 0}, {1, std::sqrt(3.0), 0}};
  const SurfaceMesh triangle = SurfaceMesh::from_triangles(points, {{0, 1, 2}});
  UnitMeshReport unit = measure_unit_mesh(triangle, uniform_metric(triangle, 2.0));
  EXPECT_EQ(unit.edge_count, 3u);
  EXPECT_NEAR(unit.mean_edge_length, 1.0, 1e-12);
  EXPECT_NEAR(unit.mean_quality, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(unit.fraction_unit_edges, 1.0);
  EXPECT_EQ(unit.length_histogram[4], 3u);  // [0.9, 1.3)
  EXPECT_NEAR(unit.max_gradation, 1.0, 1e-12);  // one size everywhere
  // Sizes 1, 2, 4 at the corners of this triangle of 2 mm edges: the largest gradation is on the
  // edge from size 1 to size 4, of metric length 2·ln 4 / 3 = 0.924: 4^(1/0.924) = 4.48.
  MetricField graded{{SymmetricMatrix3::isotropic(1.0), SymmetricMatrix3::isotropic(2.0), SymmetricMatrix3::isotropic(4.0)}, false};
  unit = measure_unit_mesh(triangle, graded);
  EXPECT_NEAR(unit.max_gradation, std::pow(4.0, 3.0 / (2.0 * std::log(4.0))), 1e-3);  // quadrature: ~4e-5
  unit = measure_unit_mesh(triangle, uniform_metric(triangle, 0.5));
  EXPECT_NEAR(unit.mean_edge_length, 4.0, 1e-12);
  EXPECT_DOUBLE_EQ(unit.fraction_unit_edges, 0.0);
  EXPECT_EQ(unit.length_histogram[7], 3u);  // [2, 5)
  // Squashed by an anisotropic metric along y: lengths and shape change with it.
  MetricField squashed{std::vector<SymmetricMatrix3>(3, SymmetricMatrix3{0.25, 0, 0, 4.0, 0, 1.0}), true};
  unit = measure_unit_mesh(triangle, squashed);
  EXPECT_LT(unit.mean_quality, 0.9);
  testing::expect_error([&] { measure_unit_mesh(triangle, uniform_metric(testing::make_cube(), 1.0)); }, {"8 tensors for 3 vertex slots"});
}

// The chain the remesh stage runs, in the library: the geometric mesh of `path` at `relative`
// (returned in `input`), its geometric metric for ε/2, the unit mesh at ε (in `mesh`). With
// `as_the_pipeline`, the metric also takes the remesh stage's defaults: the corners' proximity
// sizes and feature lines at remesh.line_tolerance (0.25) × ε.
// `normal_angle_deg` is the geometric mesh's normal cone θ; `anisotropic` the metric's kind.
RemeshReport remesh_geometric_mesh(const std::filesystem::path& path, double relative, SurfaceMesh& input, SurfaceMesh& mesh,
                                   bool as_the_pipeline = false, double normal_angle_deg = SimplifyOptions{}.normal_angle_deg,
                                   bool anisotropic = false) {
  mesh = read_surface(path);
  simplify(mesh, {.hausdorff_relative = relative, .normal_angle_deg = normal_angle_deg});
  mesh.compact();
  input = mesh;
  const double epsilon = relative * mesh.bounding_box_diagonal();
  MetricOptions metric_options;
  metric_options.hausdorff = 0.5 * epsilon;
  metric_options.anisotropic = anisotropic;
  if (as_the_pipeline) {
    metric_options.corner_proximity = true;
    metric_options.line_hausdorff = 0.25 * epsilon;
  }
  RemeshReport report;
  remesh(mesh, compute_metric(mesh, metric_options), {.hausdorff = epsilon}, &report);
  return report;
}

// A real scan: the geometric mesh of the femur at 0.1% and 0.5% of its diagonal, remeshed for its
// metric, then tetrahedralized with the pre-flight checks on and no repair of any kind.
class RealFemur : public ::testing::TestWithParam<double> {};

TEST_P(RealFemur, GeometricMeshBecomesAUnitMeshThatTetGenFills) {
  const auto path = testing::shared_data("surfaces/jigsaw_femur.stl");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is not here";
  const double relative = GetParam();
  SurfaceMesh input, mesh;
  const RemeshReport report = remesh_geometric_mesh(path, relative, input, mesh);
  const double epsilon = report.hausdorff_mm;
  EXPECT_GE(report.output_unit_mesh.fraction_unit_edges, 0.95);
  EXPECT_GE(report.output_unit_mesh.mean_quality, 0.9);
  EXPECT_GE(report.output_unit_mesh.min_quality, 0.3);
  expect_promises_kept(input, mesh, epsilon);
  VolumeReport volume_report;
  // Throws (SurfaceRejectedError) if the pre-flight finds a crossing, open or degenerate triangle.
  const TetMesh volume = tetrahedralize_surface(mesh, {.preflight = true, .repair_slivers = false}, &volume_report);
  EXPECT_GT(volume.tetrahedra.size(), 0u);
  EXPECT_EQ(volume.validate(), "");
}

INSTANTIATE_TEST_SUITE_P(Tolerances, RealFemur, ::testing::Values(0.001, 0.005));

// A noisy scan whose ridges at 45° branch and end everywhere: pairs of ridges leave one corner
// at 1-4°, and the triangles between them were the unit mesh's worst (0.028 at 0.1%). The repair
// pass merges such lines (collapse_merges_ridge_lines). Measured at 0.1%: min quality 0.155 after
// 29 ridge merges; at 0.5%: 0.204 after 38 (the floor below is 0.15: the worst triangle moves by
// a few hundredths with any change of the geometric mesh, while without the merges it was 0.028;
// before the simplifier's queue took each edge once, 0.198 and 0.204). The caps this surface
// folded onto their ridges are gone from its geometric meshes since then; the folds are tested
// on the frog's liver (RemeshStage.LiverCapsAreFoldedOntoTheirRidgesAndRidgeSliversMerged).
class RealNefertiti : public ::testing::TestWithParam<double> {};

TEST_P(RealNefertiti, RidgeSliversAreMergedAway) {
  const auto path = testing::shared_data("surfaces/nefertiti.obj");
  if (path.empty() || !std::filesystem::exists(path)) GTEST_SKIP() << "../shared/data/surfaces/nefertiti.obj is absent";
  const double relative = GetParam();
  SurfaceMesh input, mesh;
  const RemeshReport report = remesh_geometric_mesh(path, relative, input, mesh);
  const double epsilon = report.hausdorff_mm;
  std::cout << "nefertiti at " << relative << ": " << report.ridge_merge_count << " ridge merges, " << report.cap_fold_count
            << " caps folded, min quality " << report.output_unit_mesh.min_quality << "\n";
  EXPECT_GT(report.ridge_merge_count, 0u);
  EXPECT_GE(report.output_unit_mesh.min_quality, 0.15);
  EXPECT_GE(report.output_unit_mesh.mean_quality, 0.87);
  expect_promises_kept(input, mesh, epsilon);
}

INSTANTIATE_TEST_SUITE_P(Tolerances, RealNefertiti, ::testing::Values(0.001, 0.005));

// The chain of the built-in demo (geometric mesh at θ = 20°, the remesh stage's metric) at 0.5%:
// the worst triangles lay along creases, with all three vertices on lines, and their centre's
// nearest support point across the ridge, so the normal cone refused every repair there.
// Measured: the worst triangle 0.203 before the cone was also taken off the centre, 0.300 after.
TEST(RealNefertiti, TrianglesAlongCreasesAreRepaired) {
  const auto path = testing::shared_data("surfaces/nefertiti.obj");
  if (path.empty() || !std::filesystem::exists(path)) GTEST_SKIP() << "../shared/data/surfaces/nefertiti.obj is absent";
  SurfaceMesh input, mesh;
  const RemeshReport report = remesh_geometric_mesh(path, 0.005, input, mesh, true, 20.0);
  std::cout << "nefertiti at 0.005, 20 degrees: min quality " << report.output_unit_mesh.min_quality << ", unit edges "
            << report.output_unit_mesh.fraction_unit_edges << "\n";
  EXPECT_GE(report.output_unit_mesh.min_quality, 0.28);
  EXPECT_GE(report.output_unit_mesh.fraction_unit_edges, 0.95);
  expect_promises_kept(input, mesh, report.hausdorff_mm);
}

// A scanned bone with ridges where its surface was cut: at 0.5% the worst triangle, 0.283 between
// a corner and two ridge vertices, stayed after the repair rounds; the polish after them (collapse,
// split, flip and relocation passes, then the repairs again) takes it to 0.314.
class RealHip : public ::testing::TestWithParam<double> {};

TEST_P(RealHip, PolishHoldsTheQualityFloor) {
  const auto path = testing::shared_data("surfaces/jigsaw_hip.stl");
  if (path.empty() || !std::filesystem::exists(path)) GTEST_SKIP() << "../shared/data/surfaces/jigsaw_hip.stl is absent";
  SurfaceMesh input, mesh;
  const RemeshReport report = remesh_geometric_mesh(path, GetParam(), input, mesh, true);
  std::cout << "hip at " << GetParam() << ": min quality " << report.output_unit_mesh.min_quality << ", unit edges "
            << report.output_unit_mesh.fraction_unit_edges << "\n";
  EXPECT_GE(report.output_unit_mesh.min_quality, 0.3);
  EXPECT_GE(report.output_unit_mesh.mean_quality, 0.9);
  EXPECT_GE(report.output_unit_mesh.fraction_unit_edges, 0.95);
  expect_promises_kept(input, mesh, report.hausdorff_mm);
}

INSTANTIATE_TEST_SUITE_P(Tolerances, RealHip, ::testing::Values(0.001, 0.005));

// A range scan's needles on a smooth, noisy surface: at 0.1% the worst triangle had a short edge
// between two smooth vertices that neither end could take (the far end left the envelope both
// ways), and it stayed at 0.296. Both ends going to the support's point between them repairs it.
// (The count includes the collapse pass's own middle collapses of short edges.)
TEST(RealBunny, NeedlesOnASmoothScanAreCollapsedToTheirMiddle) {
  const auto path = testing::shared_data("surfaces/stanford_bunny_zipper.ply");
  if (path.empty() || !std::filesystem::exists(path)) GTEST_SKIP() << "../shared/data/surfaces/stanford_bunny_zipper.ply is absent";
  SurfaceMesh input, mesh;
  const RemeshReport report = remesh_geometric_mesh(path, 0.001, input, mesh, true);
  std::cout << "bunny at 0.001: " << report.middle_collapse_count << " middle collapses, min quality "
            << report.output_unit_mesh.min_quality << "\n";
  EXPECT_GT(report.middle_collapse_count, 0u);
  EXPECT_GE(report.output_unit_mesh.min_quality, 0.3);
  EXPECT_GE(report.output_unit_mesh.mean_quality, 0.9);
  expect_promises_kept(input, mesh, report.hausdorff_mm);
}

// The same scan in its anisotropic metric, through a geometric mesh at 20° as the built-in demo
// makes it: short edges between smooth vertices that neither end could take (either end the whole
// way made an edge too long, or left the envelope) are collapsed to their middle by the collapse
// pass too. Measured at 0.1%: unit edges 94.4% before, 96.1% after; min quality 0.296, then 0.311.
TEST(RealBunny, ShortEdgesInAStretchedMetricAreCollapsedToTheirMiddle) {
  const auto path = testing::shared_data("surfaces/stanford_bunny_zipper.ply");
  if (path.empty() || !std::filesystem::exists(path)) GTEST_SKIP() << "../shared/data/surfaces/stanford_bunny_zipper.ply is absent";
  SurfaceMesh input, mesh;
  const RemeshReport report = remesh_geometric_mesh(path, 0.001, input, mesh, true, 20.0, true);
  std::cout << "anisotropic bunny at 0.001, 20 degrees: " << report.middle_collapse_count << " middle collapses, unit edges "
            << report.output_unit_mesh.fraction_unit_edges << ", min quality " << report.output_unit_mesh.min_quality << "\n";
  EXPECT_TRUE(report.anisotropic);
  EXPECT_GE(report.output_unit_mesh.fraction_unit_edges, 0.95);
  EXPECT_GE(report.output_unit_mesh.min_quality, 0.3);
  EXPECT_GE(report.output_unit_mesh.mean_quality, 0.9);
  expect_promises_kept(input, mesh, report.hausdorff_mm);
}

}  // namespace
}  // namespace anatomesh
