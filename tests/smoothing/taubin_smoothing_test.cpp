// Tests that Taubin smoothing removes noise without shrinking and keeps fixed vertices fixed.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "anatomesh/core/error.h"
#include "anatomesh/extraction/extract_surface.h"
#include "anatomesh/image_io/image_io.h"
#include "anatomesh/verification/self_intersection.h"
#include "anatomesh/verification/thickness.h"
#include "anatomesh/smoothing/taubin_smoothing.h"
#include "test_support.h"

namespace anatomesh {
namespace {

SurfaceMesh noisy_sphere(double amplitude) {
  SurfaceMesh sphere = testing::make_icosphere(4, 10.0);
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> noise(-amplitude, amplitude);
  for (std::uint32_t v = 0; v < sphere.vertex_slot_count(); ++v) {
    const Vector3 p = sphere.position(VertexId(v));
    sphere.set_position(VertexId(v), p * (1.0 + noise(generator) / 10.0));
  }
  return sphere;
}

TEST(TaubinSmoothing, RemovesNoiseWithoutShrinking) {
  SurfaceMesh sphere = noisy_sphere(0.3);
  const SmoothingReport report = smooth_taubin(sphere, {.iterations = 30});
  EXPECT_LT(report.roughness_after_deg, 0.6 * report.roughness_before_deg);
  EXPECT_LT(std::abs(report.volume_change_percent), 1.0);
  // Radii stay near 10 (a plain Laplacian of this strength would shrink the sphere visibly).
  double radius_sum = 0.0;
  for (std::uint32_t v = 0; v < sphere.vertex_slot_count(); ++v) radius_sum += norm(sphere.position(VertexId(v)));
  EXPECT_NEAR(radius_sum / sphere.vertex_slot_count(), 10.0, 0.1);
  EXPECT_GT(report.max_displacement_mm, 0.0);
  EXPECT_EQ(sphere.validate(), "");
}

TEST(TaubinSmoothing, InverseDistanceWeightsAlsoSmooth) {
  SurfaceMesh sphere = noisy_sphere(0.3);
  const SmoothingReport report = smooth_taubin(sphere, {.iterations = 30, .weighting = SmoothingWeighting::kInverseDistance});
  EXPECT_LT(report.roughness_after_deg, 0.6 * report.roughness_before_deg);
  EXPECT_LT(std::abs(report.volume_change_percent), 1.0);
}

TEST(TaubinSmoothing, KeepsBoundaryCornerAndLabelInterfaceVertices) {
  SurfaceMesh grid = testing::make_grid(6, 6);  // labels 1 | 2 split at x = 3
  std::mt19937 generator(3);
  std::uniform_real_distribution<double> noise(-0.2, 0.2);
  for (std::uint32_t v = 0; v < grid.vertex_slot_count(); ++v) {
    Vector3 p = grid.position(VertexId(v));
    p.z = noise(generator);
    grid.set_position(VertexId(v), p);
  }
  grid.set_vertex_tags(VertexId(8), grid.vertex_tags(VertexId(8)) | kVertexCorner);
  const SurfaceMesh before = grid;
  smooth_taubin(grid, {.iterations = 10});
  for (std::uint32_t v = 0; v < grid.vertex_slot_count(); ++v) {
    const Vector3 p = before.position(VertexId(v));
    const bool boundary = before.vertex_tags(VertexId(v)) & kVertexBoundary;
    const bool interface = std::abs(p.x - 3.0) < 1e-12;
    if (boundary || interface || v == 8) {
      EXPECT_EQ(grid.position(VertexId(v)), p) << "vertex " << v;
    }
  }
  EXPECT_NE(grid.position(VertexId(9)), before.position(VertexId(9)));
}

// Vertices slid along the sphere most of the way to a neighbour make needles and slivers without
// moving the surface; the tangential relaxation alone (no filter iterations) must even them out
// and leave the surface where it was: every vertex stays near radius 10 and the volume barely
// changes. The slid vertices are kept apart (none next to another), so no triangle inverts.
TEST(TaubinSmoothing, TangentialRelaxationEvensOutSliversWithoutMovingTheSurface) {
  SurfaceMesh sphere = testing::make_icosphere(4, 10.0);
  std::vector<bool> blocked(sphere.vertex_slot_count(), false);
  for (std::uint32_t v = 0; v < sphere.vertex_slot_count(); v += 7) {
    if (blocked[v]) continue;
    VertexId toward;
    sphere.for_each_corner_around(VertexId(v), [&](Corner c) {
      const VertexId w = sphere.vertex(SurfaceMesh::next(c));
      blocked[w.index()] = true;
      if (!toward.valid()) toward = w;
    });
    const Vector3 p = sphere.position(VertexId(v));
    sphere.set_position(VertexId(v), 10.0 * normalized(p + 0.92 * (sphere.position(toward) - p)));
  }
  const double volume_before = enclosed_volume(sphere);
  const SmoothingReport report = smooth_taubin(sphere, {.iterations = 0, .tangential_iterations = 10});
  EXPECT_LT(report.min_quality_before, 0.2);
  EXPECT_GT(report.min_quality_after, report.min_quality_before + 0.2);
  EXPECT_GT(report.tangential_move_count, sphere.vertex_count());
  for (std::uint32_t v = 0; v < sphere.vertex_slot_count(); ++v) {
    EXPECT_NEAR(norm(sphere.position(VertexId(v))), 10.0, 0.05) << "vertex " << v;
  }
  EXPECT_LT(std::abs(enclosed_volume(sphere) - volume_before) / volume_before, 0.005);
  EXPECT_EQ(sphere.validate(), "");
  // Off, nothing moves.
  SurfaceMesh untouched = sphere;
  const SmoothingReport off = smooth_taubin(untouched, {.iterations = 0, .tangential_iterations = 0});
  EXPECT_EQ(off.tangential_move_count, 0u);
  EXPECT_EQ(off.max_displacement_mm, 0.0);
}

TEST(TaubinSmoothing, RejectsShrinkingParameters) {
  SurfaceMesh sphere = testing::make_icosphere(1);
  EXPECT_THROW(smooth_taubin(sphere, {.lambda = 0.5, .mu = -0.4}), Error);
  EXPECT_THROW(smooth_taubin(sphere, {.lambda = 0.0}), Error);
  EXPECT_THROW(smooth_taubin(sphere, {.iterations = -1}), Error);
  EXPECT_THROW(smooth_taubin(sphere, {.tangential_iterations = -1}), Error);
  EXPECT_THROW(smooth_taubin(sphere, {.tangential_iterations = 1001}), Error);
}

// A block of 8 x 8 x 8 voxels with a rod one voxel across (1 x 1 x 16 mm) sticking out of it:
// the filter does not shrink the block, but the rod is a high frequency and the unbounded filter
// thins it (measured: to 0.11 of its width). With the thickness bound, each side of the
// rod moves in by at most a quarter of its width, so it keeps at least half; the block's faces,
// whose far side is 8 voxels away, are not held.
Image block_with_rod() {
  Image image;
  image.size = {14, 14, 32};
  image.values.assign(image.voxel_count(), 0.0f);
  for (std::size_t k = 2; k < 10; ++k) {
    for (std::size_t j = 3; j < 11; ++j) {
      for (std::size_t i = 3; i < 11; ++i) image.values[image.linear_index(i, j, k)] = 1.0f;
    }
  }
  for (std::size_t k = 10; k < 26; ++k) image.values[image.linear_index(7, 7, k)] = 1.0f;
  return image;
}

// The rod's width along x at height z: the x extent of the vertices within a quarter voxel of z.
double rod_width_at(const SurfaceMesh& mesh, double z) {
  double low = 1e300, high = -1e300;
  for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) {
    const Vector3 p = mesh.position(VertexId(v));
    if (std::abs(p.z - z) > 0.25 || p.z < 12.0) continue;
    low = std::min(low, p.x);
    high = std::max(high, p.x);
  }
  return high - low;
}

TEST(TaubinSmoothing, ThinStrandKeepsHalfItsWidth) {
  const SurfaceMesh input = extract_surface(block_with_rod(), {.threshold = 0.5});
  const double raw_width = rod_width_at(input, 18.0);
  ASSERT_NEAR(raw_width, 1.0, 1e-9);  // marching cubes puts the rod's sides half a voxel out

  SurfaceMesh unbounded = input;
  const SmoothingReport unbounded_report = smooth_taubin(unbounded, {.min_thickness_fraction = 0.0});
  EXPECT_EQ(unbounded_report.thickness_held_vertex_count, 0u);
  EXPECT_LT(rod_width_at(unbounded, 18.0), 0.4 * raw_width) << "the case no longer thins the rod without the bound";

  SurfaceMesh bounded = input;
  const SmoothingReport report = smooth_taubin(bounded, {});
  EXPECT_GE(rod_width_at(bounded, 18.0), 0.5 * raw_width - 1e-6);
  EXPECT_GT(report.thickness_held_vertex_count, 0u);
  // Only the rod and the block's rim near it are held: most of the block moves freely.
  EXPECT_LT(report.thickness_held_vertex_count, input.vertex_count() / 2);
  EXPECT_EQ(bounded.validate(), "");
  // The staircase is smoothed as much as without the bound (the block's rounded edges and corners
  // dominate this measure: 26.2 -> 24.0 deg unbounded, measured).
  EXPECT_LT(report.roughness_after_deg, unbounded_report.roughness_after_deg + 0.5);
  EXPECT_LT(report.roughness_after_deg, report.roughness_before_deg);
  EXPECT_THROW(smooth_taubin(bounded, {.min_thickness_fraction = -0.1}), Error);
  EXPECT_THROW(smooth_taubin(bounded, {.min_thickness_fraction = 0.95}), Error);
}

// The bound as the independent check measures it (CGAL's rays, not the smoothing's grid): no
// vertex of a thin part ends more than a quarter of its thickness in, after the tangential
// sweeps too. Before those sweeps were held to the bound, they took 23 vertices of the rod past
// it, up to 0.50 of their thickness in (and a vertex of the MNI brain 1.05), measured by this
// check.
TEST(TaubinSmoothing, TheIndependentCheckFindsTheThicknessBoundKept) {
  const SurfaceMesh input = extract_surface(block_with_rod(), {.threshold = 0.5});
  SurfaceMesh bounded = input;
  smooth_taubin(bounded, {});
  const ThicknessReport kept = measure_thickness_kept(input, bounded, {.fraction = 0.5});
  EXPECT_GT(kept.thin_vertex_count, 0u);
  EXPECT_EQ(kept.vertices_over_bound, 0u);
  EXPECT_LE(kept.max_inward_ratio, 0.25 + 1e-9);
  EXPECT_GT(kept.max_inward_ratio, 0.2) << "the rod no longer reaches the bound";

  SurfaceMesh unbounded = input;
  smooth_taubin(unbounded, {.min_thickness_fraction = 0.0});
  const ThicknessReport broken = measure_thickness_kept(input, unbounded, {.fraction = 0.5});
  EXPECT_GT(broken.vertices_over_bound, 0u);
  EXPECT_GT(broken.max_inward_ratio, 0.3);
  EXPECT_LT(broken.thinnest_after_mm, kept.thinnest_after_mm);

  // An icosahedron's vertex normal passes through the opposite vertex, where the smoothing's ray
  // test rounded outside all five triangles: two vertices went unbounded (0.33 of their
  // thickness in), which the check caught.
  const SurfaceMesh icosahedron = testing::make_icosphere(0, 16.0);
  SurfaceMesh smoothed = icosahedron;
  smooth_taubin(smoothed, {});
  const ThicknessReport through_vertices = measure_thickness_kept(icosahedron, smoothed, {.fraction = 0.5});
  EXPECT_EQ(through_vertices.thin_vertex_count, 12u);
  EXPECT_EQ(through_vertices.vertices_over_bound, 0u) << "largest ratio " << through_vertices.max_inward_ratio;
}

TEST(TaubinSmoothing, EnclosedVolumeOfCube) {
  EXPECT_NEAR(enclosed_volume(testing::make_cube(2.0)), 8.0, 1e-12);
}

// The MNI brain template's iso-surface has narrow sulci: 50 Taubin iterations make three pairs
// of triangles cross there (measured). With the guard on, those vertices go back and the result
// is free of crossings, like its input; the rest of the surface is smoothed as before. The
// tangential relaxation is off here: after it the same surface does not cross at all (measured),
// and this case is the guard's.
TEST(TaubinSmoothing, PutsBackVerticesWhereTheSmoothedBrainCrossesItself) {
  const auto path = testing::shared_data("volumes/vtkdata_avg152T1_RL_nifti.nii.gz");
  if (path.empty()) GTEST_SKIP() << "../shared/data/volumes/vtkdata_avg152T1_RL_nifti.nii.gz is absent";
  const SurfaceMesh input = extract_surface(read_image(path), {.threshold = 80.0, .largest_component = true});
  ASSERT_EQ(find_self_intersections(input).intersecting_pair_count, 0u);

  SurfaceMesh unguarded = input;
  const SmoothingReport unguarded_report = smooth_taubin(unguarded, {.prevent_self_intersections = false, .tangential_iterations = 0});
  const std::size_t crossings_without_guard = find_self_intersections(unguarded).intersecting_pair_count;
  EXPECT_GT(crossings_without_guard, 0u) << "the case no longer exercises the guard";

  SurfaceMesh guarded = input;
  const SmoothingReport report = smooth_taubin(guarded, {.tangential_iterations = 0});
  EXPECT_EQ(find_self_intersections(guarded).intersecting_pair_count, 0u);
  EXPECT_EQ(report.self_intersecting_pairs_after, 0u);
  EXPECT_GT(report.reverted_vertex_count, 0u);
  EXPECT_LT(report.reverted_vertex_count, input.vertex_count() / 1000);  // a local repair
  EXPECT_NEAR(report.roughness_after_deg, unguarded_report.roughness_after_deg, 0.1);
  EXPECT_LT(std::abs(report.volume_change_percent), 1.0);
}

}  // namespace
}  // namespace anatomesh
