// Tests of tetrahedralize_surface: the promises (surface kept, regions, bounds) and clean failures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "anatomesh/core/error.h"
#include "anatomesh/verification/self_intersection.h"
#include "anatomesh/verification/surface_check.h"
#include "anatomesh/verification/volume_boundary.h"
#include "anatomesh/volume/tetrahedralize.h"
#include "test_support.h"

namespace anatomesh {
namespace {

using testing::make_cube;
using testing::make_icosphere;

class RecordingLogger final : public Logger {
 public:
  void log(LogLevel level, std::string_view message) const override {
    messages.push_back((level == LogLevel::kWarning ? "warning: " : "") + std::string(message));
  }
  mutable std::vector<std::string> messages;
};

// Several surfaces in one mesh; each gets its label, the second and later are shifted.
SurfaceMesh combine(const std::vector<SurfaceMesh>& parts, const std::vector<std::int32_t>& labels,
                    const std::vector<Vector3>& offsets) {
  std::vector<Vector3> positions;
  std::vector<TriangleVertices> triangles;
  std::vector<std::int32_t> triangle_labels;
  for (std::size_t part = 0; part < parts.size(); ++part) {
    const auto shift = static_cast<std::uint32_t>(positions.size());
    for (const auto& p : parts[part].positions()) positions.push_back(p + offsets[part]);
    for (auto t : parts[part].triangle_list()) {
      triangles.push_back({t[0] + shift, t[1] + shift, t[2] + shift});
      triangle_labels.push_back(labels[part]);
    }
  }
  return SurfaceMesh::from_triangles(positions, triangles, triangle_labels, "combined");
}

std::string error_message(const SurfaceMesh& surface, const VolumeOptions& options) {
  try {
    tetrahedralize_surface(surface, options);
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

TEST(Tetrahedralize, IcosphereKeepsItsSurfaceAndVolume) {
  const auto surface = make_icosphere(3, 10.0);
  VolumeReport report;
  RecordingLogger logger;
  const TetMesh mesh = tetrahedralize_surface(surface, {.quality = 1.5, .min_dihedral_deg = 10.0}, &report, logger);
  EXPECT_EQ(mesh.validate(), "");
  EXPECT_EQ(compare_volume_boundary(mesh, surface), "");
  EXPECT_EQ(report.tetgen_switches, "pYq1.5/10mAQ");  // graded by default: the second run sizes by -m
  EXPECT_EQ(report.surface_triangle_count, 1280u);
  EXPECT_GT(report.steiner_point_count, 0u);  // refinement added interior points
  EXPECT_EQ(report.quality.tetrahedron_count, mesh.tetrahedra.size());
  EXPECT_GT(report.quality.min_volume_mm3, 0.0);
  // The boundary is the surface, so the volumes agree to rounding.
  const double enclosed = check_surface(surface).enclosed_volume_mm3;
  EXPECT_NEAR(report.quality.total_volume_mm3, enclosed, 1e-9 * enclosed);
  // The surface points come first, unchanged, and the boundary keeps the surface's order.
  for (std::uint32_t v = 0; v < surface.vertex_count(); ++v) EXPECT_EQ(mesh.points[v], surface.position(VertexId(v)));
  EXPECT_EQ(mesh.boundary_triangles, surface.triangle_list());
  ASSERT_EQ(report.quality.volume_per_region_mm3.size(), 1u);
  EXPECT_EQ(report.quality.volume_per_region_mm3.begin()->first, 0);
  EXPECT_FALSE(logger.messages.empty());
}

// What TetGen 1.5 delivers on smooth surfaces whose triangles are fine, without a size field:
// the radius-edge bound holds (Delaunay refinement guarantees it wherever it may split); the
// dihedral bound is only a refinement target.  Measured with Debian's TetGen 1.5.0: sphere
// ratio 1.495 / min dihedral 10.04°, torus 1.496 / 9.45° (10.12° after the sliver repair).
TEST(Tetrahedralize, RadiusEdgeBoundHoldsOnSmoothSurfaces) {
  for (const auto& surface : {make_icosphere(3, 1.0), testing::make_torus(48, 16, 3.0, 1.0)}) {
    VolumeReport report;
    const TetMesh mesh =
        tetrahedralize_surface(surface, {.quality = 1.5, .min_dihedral_deg = 10.0, .gradation = 0.0}, &report);
    EXPECT_EQ(compare_volume_boundary(mesh, surface), "");
    EXPECT_LE(report.quality.max_radius_edge_ratio, 1.5);
    EXPECT_GT(report.quality.min_dihedral_deg, 9.0);
    EXPECT_LT(report.quality.max_dihedral_deg, 170.0);
  }
}

TEST(Tetrahedralize, TighterRadiusEdgeBoundIsMet) {
  VolumeReport report;
  tetrahedralize_surface(make_icosphere(3, 1.0), {.quality = 1.2, .min_dihedral_deg = 0.0, .gradation = 0.0}, &report);
  EXPECT_EQ(report.tetgen_switches, "pYq1.2/0AQ");
  EXPECT_LE(report.quality.max_radius_edge_ratio, 1.2);
}

TEST(Tetrahedralize, UnmetBoundsAreReportedNotHidden) {
  // A unit cube's six tetrahedra cannot be split: every circumcentre encroaches on a
  // face, and the faces are kept.  The volume bound is missed, and says so.
  RecordingLogger logger;
  VolumeReport report;
  const TetMesh mesh = tetrahedralize_surface(make_cube(1.0), {.max_volume_mm3 = 0.01}, &report, logger);
  EXPECT_EQ(mesh.validate(), "");
  EXPECT_GT(report.quality.max_volume_mm3, 0.01);
  const bool warned = std::any_of(logger.messages.begin(), logger.messages.end(), [](const std::string& message) {
    return message.find("warning: the largest tetrahedron") == 0;
  });
  EXPECT_TRUE(warned);
}

TEST(Tetrahedralize, WithoutRefinementNoPointIsAdded) {
  const auto surface = make_icosphere(2);
  VolumeReport report;
  const TetMesh mesh = tetrahedralize_surface(surface, {.quality = 0.0}, &report);
  EXPECT_EQ(report.tetgen_switches, "pYAQ");
  EXPECT_EQ(report.steiner_point_count, 0u);
  EXPECT_EQ(mesh.points.size(), surface.vertex_count());
  EXPECT_EQ(compare_volume_boundary(mesh, surface), "");
}

TEST(Tetrahedralize, NestedSpheresGiveTwoRegions) {
  const auto outer = make_icosphere(3, 2.0);
  const auto inner = make_icosphere(2, 1.0);
  const auto surface = combine({outer, inner}, {1, 2}, {{0, 0, 0}, {0.1, -0.05, 0.02}});
  VolumeReport report;
  const TetMesh mesh = tetrahedralize_surface(surface, {}, &report);
  EXPECT_EQ(mesh.validate(), "");
  EXPECT_EQ(compare_volume_boundary(mesh, surface), "");
  const double outer_volume = check_surface(outer).enclosed_volume_mm3;
  const double inner_volume = check_surface(inner).enclosed_volume_mm3;
  const auto& regions = report.quality.volume_per_region_mm3;
  ASSERT_EQ(regions.size(), 2u);
  ASSERT_TRUE(regions.count(1) && regions.count(2));
  EXPECT_NEAR(regions.at(2), inner_volume, 1e-9 * inner_volume);
  EXPECT_NEAR(regions.at(1), outer_volume - inner_volume, 1e-9 * outer_volume);
  // The inner sphere is an interface: its triangles are boundary triangles with label 2.
  EXPECT_NEAR(report.quality.boundary_area_per_label_mm2.at(2), check_surface(inner).area_mm2, 1e-9);
}

TEST(Tetrahedralize, MaxVolumeBoundsEveryTetrahedron) {
  const auto surface = make_icosphere(3, 1.0);
  VolumeReport report;
  const TetMesh mesh = tetrahedralize_surface(surface, {.max_volume_mm3 = 0.002}, &report);
  EXPECT_EQ(report.tetgen_switches, "pYq1.5/10ma0.002AQ");
  double largest = 0.0;
  for (const auto& tet : mesh.tetrahedra) {
    largest = std::max(largest, tetrahedron_signed_volume(mesh.points[tet[0]], mesh.points[tet[1]],
                                                          mesh.points[tet[2]], mesh.points[tet[3]]));
  }
  EXPECT_LE(largest, 0.002);
  EXPECT_EQ(report.quality.max_volume_mm3, largest);
  // 4.15 mm³ in tetrahedra of at most 0.002 mm³.
  EXPECT_GE(mesh.tetrahedra.size(), 4.15 / 0.002);
  EXPECT_EQ(compare_volume_boundary(mesh, surface), "");
}

TEST(Tetrahedralize, ThinShellBetweenCloseSpheres) {
  // A 0.1% gap between two labelled shells: a thin region of its own.
  const auto outer = make_icosphere(2, 1.001);
  const auto inner = make_icosphere(2, 1.0);
  const auto surface = combine({outer, inner}, {1, 2}, {{0, 0, 0}, {0, 0, 0}});
  VolumeReport report;
  const TetMesh mesh = tetrahedralize_surface(surface, {.quality = 0.0}, &report);
  EXPECT_EQ(compare_volume_boundary(mesh, surface), "");
  const double shell = check_surface(outer).enclosed_volume_mm3 - check_surface(inner).enclosed_volume_mm3;
  EXPECT_NEAR(report.quality.volume_per_region_mm3.at(1), shell, 1e-9);
}

TEST(Tetrahedralize, CubeKeepsItsFaceLabels) {
  const auto surface = make_cube(2.0);
  const TetMesh mesh = tetrahedralize_surface(surface, {});
  EXPECT_EQ(compare_volume_boundary(mesh, surface), "");
  EXPECT_EQ(mesh.boundary_labels, std::vector<std::int32_t>({1, 1, 2, 2, 3, 3, 3, 3, 3, 3, 3, 3}));
  // One region, bounded by three labels: it takes the largest by area (label 3, 16 mm²).
  EXPECT_EQ(mesh.region_labels, std::vector<std::int32_t>(mesh.tetrahedra.size(), 3));
}

TEST(Tetrahedralize, RegionBoundedBySeveralLabelsIsOneRegion) {
  // A torus whose surface carries three face ids (like inlet / outlet / wall): one region,
  // not three pieces (what several TetGen region seeds in one subdomain would give).
  auto surface = testing::make_torus(48, 16, 3.0, 1.0);
  for (std::uint32_t t = 0; t < surface.triangle_count(); ++t) {
    surface.set_label(TriangleId(t), t < 200 ? 5 : (t < 700 ? 6 : 7));
  }
  RecordingLogger logger;
  VolumeReport report;
  const TetMesh mesh = tetrahedralize_surface(surface, {}, &report, logger);
  EXPECT_EQ(compare_volume_boundary(mesh, surface), "");
  EXPECT_EQ(mesh.region_labels, std::vector<std::int32_t>(mesh.tetrahedra.size(), 7));  // 836 of 1536 triangles
  const bool explained = std::any_of(logger.messages.begin(), logger.messages.end(), [](const std::string& message) {
    return message.find("bounded from inside by labels 5, 6, 7 takes label 7") != std::string::npos;
  });
  EXPECT_TRUE(explained);
}

TEST(Tetrahedralize, DisjointShellsKeepTheirOwnLabels) {
  const auto sphere = make_icosphere(2);
  const auto surface = combine({sphere, sphere}, {4, 9}, {{0, 0, 0}, {3.0, 0, 0}});
  VolumeReport report;
  const TetMesh mesh = tetrahedralize_surface(surface, {}, &report);
  const double volume = check_surface(sphere).enclosed_volume_mm3;
  ASSERT_EQ(report.quality.volume_per_region_mm3.size(), 2u);
  EXPECT_NEAR(report.quality.volume_per_region_mm3.at(4), volume, 1e-9 * volume);
  EXPECT_NEAR(report.quality.volume_per_region_mm3.at(9), volume, 1e-9 * volume);
}

TEST(Tetrahedralize, EnclosedCavityIsLeftEmpty) {
  // An outer sphere with an inward-facing inner sphere: a hollow ball.
  const auto outer = make_icosphere(3, 2.0);
  const auto inner = make_icosphere(2, 1.0);
  std::vector<Vector3> positions(outer.positions().begin(), outer.positions().end());
  auto triangles = outer.triangle_list();
  std::vector<std::int32_t> labels(triangles.size(), 1);
  const auto shift = static_cast<std::uint32_t>(positions.size());
  for (const auto& p : inner.positions()) positions.push_back(p);
  for (auto t : inner.triangle_list()) {
    triangles.push_back({t[0] + shift, t[2] + shift, t[1] + shift});
    labels.push_back(2);
  }
  const auto surface = SurfaceMesh::from_triangles(positions, triangles, labels, "hollow ball");
  VolumeReport report;
  const TetMesh mesh = tetrahedralize_surface(surface, {}, &report);
  EXPECT_EQ(mesh.validate(), "");
  EXPECT_EQ(compare_volume_boundary(mesh, surface), "");
  // The signed enclosed volume of the surface is outer minus inner: the shell.
  const double shell = check_surface(surface).enclosed_volume_mm3;
  ASSERT_EQ(report.quality.volume_per_region_mm3.size(), 1u);
  EXPECT_NEAR(report.quality.volume_per_region_mm3.at(1), shell, 1e-9 * shell);
  // No tetrahedron inside the cavity, and no point left over from it.
  for (const auto& tet : mesh.tetrahedra) {
    const Vector3 centroid = 0.25 * (mesh.points[tet[0]] + mesh.points[tet[1]] + mesh.points[tet[2]] + mesh.points[tet[3]]);
    EXPECT_GT(norm(centroid), 0.9);
  }
  std::vector<char> used(mesh.points.size(), 0);
  for (const auto& tet : mesh.tetrahedra) {
    for (std::uint32_t v : tet) used[v] = 1;
  }
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
}

TEST(Tetrahedralize, InsideOutShellIsMeshedWithAWarning) {
  auto surface = make_icosphere(2);
  std::vector<Vector3> positions(surface.positions().begin(), surface.positions().end());
  auto triangles = surface.triangle_list();
  for (auto& t : triangles) std::swap(t[1], t[2]);
  const auto inverted = SurfaceMesh::from_triangles(positions, triangles, std::vector<std::int32_t>(triangles.size(), 3));
  RecordingLogger logger;
  const TetMesh mesh = tetrahedralize_surface(inverted, {}, nullptr, logger);
  EXPECT_EQ(compare_volume_boundary(mesh, inverted), "");
  EXPECT_EQ(mesh.region_labels, std::vector<std::int32_t>(mesh.tetrahedra.size(), 3));
  const auto warnings = std::count_if(logger.messages.begin(), logger.messages.end(),
                                      [](const std::string& message) { return message.rfind("warning: ", 0) == 0; });
  EXPECT_GE(warnings, 2);  // not outward; no patch facing into the region
}

TEST(Tetrahedralize, CrossingSpheresAreRefusedWithTheirTriangles) {
  const auto sphere = make_icosphere(2);
  const auto surface = combine({sphere, sphere}, {1, 1}, {{0, 0, 0}, {1.0, 0.2, 0.1}});
  const auto crossings = find_self_intersections(surface, 1);
  ASSERT_GT(crossings.intersecting_pair_count, 0u);
  const std::string message = error_message(surface, {});
  EXPECT_NE(message.find("intersecting"), std::string::npos) << message;
  const std::string first_pair =
      std::to_string(crossings.pairs[0].first) + " and " + std::to_string(crossings.pairs[0].second);
  EXPECT_NE(message.find(first_pair), std::string::npos) << message;
}

TEST(Tetrahedralize, OpenSurfaceIsRefused) {
  auto surface = make_icosphere(2);
  surface.delete_triangle(TriangleId(7));
  const std::string message = error_message(surface, {});
  EXPECT_NE(message.find("not closed"), std::string::npos) << message;
  EXPECT_NE(message.find("3 open edges"), std::string::npos) << message;
  EXPECT_NE(error_message(testing::make_grid(3, 3), {}).find("not closed"), std::string::npos);
}

TEST(Tetrahedralize, DuplicateTrianglesAreRefused) {
  // A tetrahedron with one face doubled (turned around, so the mesh can be built).
  std::vector<Vector3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::vector<TriangleVertices> triangles{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  SurfaceMesh surface;
  for (const auto& p : points) surface.add_vertex(p);
  for (const auto& t : triangles) surface.add_triangle(t, 0);
  surface.add_triangle({1, 3, 2}, 0);
  const std::string message = error_message(surface, {});
  EXPECT_NE(message.find("duplicate"), std::string::npos) << message;
  EXPECT_NE(message.find("non-manifold edges"), std::string::npos) << message;
}

TEST(Tetrahedralize, TetGenFailureIsAnErrorNotACrash) {
  // Without the pre-flight check, crossing facets reach TetGen, which aborts, crashes or
  // stops with an error code in its child process: the test process must survive.
  const auto sphere = make_icosphere(2);
  const auto surface = combine({sphere, sphere}, {1, 2}, {{0, 0, 0}, {1.0, 0.2, 0.1}});
  const std::string message = error_message(surface, {.preflight = false});
  // The first of the two runs (the background of the size field) is the one that fails.
  EXPECT_NE(message.find("TetGen (switches \"pYq1.5/0AQ\""), std::string::npos) << message;
}

TEST(Tetrahedralize, TetGenCrashQuotesTetGensOutput) {
  // A tetrahedron with one face doubled: TetGen notices the duplicate, prints so, and
  // crashes; the message carries what it printed.
  SurfaceMesh surface;
  for (const Vector3& p : {Vector3{0, 0, 0}, Vector3{1, 0, 0}, Vector3{0, 1, 0}, Vector3{0, 0, 1}}) surface.add_vertex(p);
  for (const TriangleVertices& t : {TriangleVertices{0, 2, 1}, TriangleVertices{0, 1, 3}, TriangleVertices{0, 3, 2},
                                    TriangleVertices{1, 2, 3}, TriangleVertices{1, 3, 2}}) {
    surface.add_triangle(t, 0);
  }
  const std::string message = error_message(surface, {.quality = 0.0, .preflight = false});
  EXPECT_NE(message.find("TetGen (switches \"pYAQ\", 5 surface triangles)"), std::string::npos) << message;
  EXPECT_NE(message.find("duplicated facets"), std::string::npos) << message;
}

TEST(Tetrahedralize, TimeoutKillsTetGen) {
  const std::string message = error_message(make_icosphere(4), {.timeout_seconds = 1e-6});
  EXPECT_NE(message.find("did not finish within"), std::string::npos) << message;
}

TEST(Tetrahedralize, OptionsOutOfRangeAreRefused) {
  const auto surface = make_icosphere(1);
  EXPECT_NE(error_message(surface, {.quality = 0.5}).find("VolumeOptions.quality"), std::string::npos);
  EXPECT_NE(error_message(surface, {.min_dihedral_deg = 25.0}).find("VolumeOptions.min_dihedral_deg"), std::string::npos);
  EXPECT_NE(error_message(surface, {.max_volume_mm3 = -1.0}).find("VolumeOptions.max_volume_mm3"), std::string::npos);
  EXPECT_NE(error_message(surface, {.timeout_seconds = 0.0}).find("VolumeOptions.timeout_seconds"), std::string::npos);
}

// A bound of 1e-9 mm³ ran TetGen until its timeout, growing by about 47 MB/s: refused at once.
TEST(Tetrahedralize, AVolumeBoundAskingForTooManyTetrahedraIsRefused) {
  const auto surface = make_icosphere(2);
  const std::string message = error_message(surface, {.max_volume_mm3 = 1e-9});
  EXPECT_NE(message.find("max_volume"), std::string::npos) << message;
  EXPECT_NE(message.find("asks for at least"), std::string::npos) << message;
  EXPECT_NO_THROW(tetrahedralize_surface(surface, {.max_volume_mm3 = 0.05}));
}

TEST(Tetrahedralize, SurfaceWithDeletedSlotsIsCompacted) {
  // A cube whose triangle 0 is copied to a new slot 12 and then deleted: slot 0 is dead
  // and the volume must use the live triangles only.
  auto surface = make_cube(1.0);
  surface.add_triangle(surface.triangle(TriangleId(0)), surface.label(TriangleId(0)));
  surface.delete_triangle(TriangleId(0));
  ASSERT_EQ(surface.triangle_slot_count(), 13u);
  const TetMesh mesh = tetrahedralize_surface(surface, {.quality = 0.0});
  EXPECT_EQ(compare_volume_boundary(mesh, surface), "");
  EXPECT_NEAR(measure_tet_quality(mesh).total_volume_mm3, 1.0, 1e-12);
}

}  // namespace
}  // namespace anatomesh
