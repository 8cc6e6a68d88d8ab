// Thick slices: shape-based interpolation before iso-surfacing removes the slice-tall ledges, measured on analytic phantoms.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "anatomesh/contours/slice_interpolation.h"
#include "anatomesh/extraction/extract_surface.h"
#include "anatomesh/phantoms/phantoms.h"
#include "anatomesh/verification/surface_check.h"
#include "test_support.h"

namespace anatomesh {
namespace {

// How far a raw iso-surface strays from the analytic one: vertex distance (max and RMS) and
// the area-weighted mean angle between triangle normals and the analytic normal. Ledges show
// in all three: a ledge one slice tall puts vertices up to half a slice off the surface and
// tilts its triangles toward the slice normal.
struct Deviation {
  double max_distance_mm = 0.0;
  double rms_distance_mm = 0.0;
  double mean_normal_deg = 0.0;
};

// Only the part of the surface between the centres of the first and last thick slices that hold
// the object is compared: beyond them no sampling knows where the object ends (both cases cap it
// half a slice out), so those caps are not ledges between slices.
struct Band {
  double low = -1e9, high = 1e9;
  bool holds(const Vector3& p) const { return p.z >= low && p.z <= high; }
};

Deviation measure(const SurfaceMesh& mesh, const PhantomOptions& phantom, const Band& band) {
  Deviation result;
  double sum_squares = 0.0;
  std::size_t count = 0;
  for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) {
    if (!mesh.is_vertex_alive(VertexId(v)) || !band.holds(mesh.position(VertexId(v)))) continue;
    const double d = phantom_signed_distance(phantom, mesh.position(VertexId(v)));
    result.max_distance_mm = std::max(result.max_distance_mm, std::abs(d));
    sum_squares += d * d;
    ++count;
  }
  result.rms_distance_mm = std::sqrt(sum_squares / static_cast<double>(count));
  double weighted = 0.0, area = 0.0;
  const double h = 1e-4;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    const auto tri = mesh.triangle(TriangleId(t));
    const Vector3 a = mesh.position(VertexId(tri[0])), b = mesh.position(VertexId(tri[1])), c = mesh.position(VertexId(tri[2]));
    const Vector3 n = cross(b - a, c - a);
    const double twice_area = norm(n);
    if (twice_area == 0.0) continue;
    const Vector3 centre = (a + b + c) / 3.0;
    if (!band.holds(centre)) continue;
    const Vector3 gradient{
        phantom_signed_distance(phantom, centre + Vector3{h, 0, 0}) - phantom_signed_distance(phantom, centre - Vector3{h, 0, 0}),
        phantom_signed_distance(phantom, centre + Vector3{0, h, 0}) - phantom_signed_distance(phantom, centre - Vector3{0, h, 0}),
        phantom_signed_distance(phantom, centre + Vector3{0, 0, h}) - phantom_signed_distance(phantom, centre - Vector3{0, 0, h})};
    const double cosine = std::clamp(dot(n, gradient) / (twice_area * norm(gradient)), -1.0, 1.0);
    weighted += twice_area * std::acos(cosine) * 180.0 / 3.14159265358979323846;
    area += twice_area;
  }
  result.mean_normal_deg = weighted / area;
  return result;
}

Deviation extract_and_measure(const PhantomOptions& phantom, bool interpolate, const Band& band, const char* what) {
  const Image image = make_phantom(phantom);
  ExtractionOptions inside;
  inside.labels = {1};
  const InterpolatedSlices prepared = interpolate ? interpolate_thick_slices(image, inside) : InterpolatedSlices{image, inside};
  const SurfaceMesh mesh = extract_surface(prepared.image, prepared.inside);
  const SurfaceCheckReport check = check_surface(mesh);
  EXPECT_TRUE(check.closed && check.manifold && check.outward) << what;
  EXPECT_EQ(check.genus, phantom.shape == PhantomShape::kTorus ? 1 : 0) << what;
  const Deviation deviation = measure(mesh, phantom, band);
  std::cout << "  " << what << ": max " << deviation.max_distance_mm << " mm, rms " << deviation.rms_distance_mm
            << " mm, mean normal deviation " << deviation.mean_normal_deg << " deg\n";
  return deviation;
}

class ThickSlices : public ::testing::TestWithParam<PhantomShape> {};

// Thin slices (0.5 mm cubes) are the voxel case; the same object sampled with 2.5 mm slices is
// the thick case. Marching cubes on the thick mask steps by whole slices; interpolated, the
// thick stack must be no worse than the voxel case (up to the sampling of a 5x coarser axis).
TEST_P(ThickSlices, InterpolatedThickSlicesAreNoWorseThanTheVoxelCase) {
  PhantomOptions phantom;
  phantom.shape = GetParam();
  // The torus lies around z with a minor radius of 0.1 size: 60 mm gives it four thick slices.
  phantom.size_mm = GetParam() == PhantomShape::kTorus ? 60.0 : 30.0;
  phantom.spacing = {0.5, 0.5, 2.5};
  const Image thick = make_phantom(phantom);
  Band band{1e9, -1e9};
  for (std::size_t k = 0; k < thick.size[2]; ++k) {
    for (std::size_t n = 0; n < thick.size[0] * thick.size[1]; ++n) {
      if (thick.values[k * thick.size[0] * thick.size[1] + n] == 0.0f) continue;
      const double z = thick.index_to_physical({0.0, 0.0, double(k)}).z;
      band.low = std::min(band.low, z);
      band.high = std::max(band.high, z);
      break;
    }
  }
  const Deviation ledges = extract_and_measure(phantom, false, band, "thick slices, no interpolation");
  const Deviation interpolated = extract_and_measure(phantom, true, band, "thick slices, shape-based interpolation");
  phantom.spacing = {0.5, 0.5, 0.5};
  const Deviation voxels = extract_and_measure(phantom, false, band, "thin slices (voxel case)");

  // The raw thick stack has the ledges the measure must see (else the test could not fail).
  EXPECT_GT(ledges.max_distance_mm, 2.0 * voxels.max_distance_mm);
  EXPECT_GT(ledges.rms_distance_mm, 2.0 * voxels.rms_distance_mm);
  // Interpolated: no ledge. Thresholds are the voxel case's own figures with a margin for the
  // chord of a 2.5 mm gap on a 3-10 mm radius (up to 2.5^2 / (8 * 3) = 0.26 mm on the torus tube).
  EXPECT_LT(interpolated.max_distance_mm, voxels.max_distance_mm + 0.3);
  EXPECT_LT(interpolated.rms_distance_mm, 1.5 * voxels.rms_distance_mm);
  EXPECT_LT(interpolated.mean_normal_deg, voxels.mean_normal_deg);
}

INSTANTIATE_TEST_SUITE_P(Phantoms, ThickSlices, ::testing::Values(PhantomShape::kSphere, PhantomShape::kTorus));

TEST(InterpolateThickSlices, KeepsNearIsotropicImagesAndGeometry) {
  PhantomOptions phantom;
  phantom.shape = PhantomShape::kSphere;
  phantom.size_mm = 20.0;
  phantom.spacing = {1.0, 1.0, 1.4};
  const Image image = make_phantom(phantom);
  ExtractionOptions inside;
  inside.labels = {1};
  const InterpolatedSlices kept = interpolate_thick_slices(image, inside);
  EXPECT_FALSE(kept.interpolated);
  EXPECT_EQ(kept.image.values, image.values);
  EXPECT_EQ(kept.inside.labels, inside.labels);

  phantom.spacing = {1.0, 1.0, 3.0};
  const Image thick = make_phantom(phantom);
  const InterpolatedSlices resampled = interpolate_thick_slices(thick, inside);
  ASSERT_TRUE(resampled.interpolated);
  EXPECT_EQ(resampled.substeps, 3u);
  EXPECT_EQ(resampled.image.size[2], (thick.size[2] - 1) * 3 + 1);
  EXPECT_DOUBLE_EQ(resampled.image.spacing.z, 1.0);
  // Same physical frame: the last slice is where it was.
  const Vector3 last_before = thick.index_to_physical({0.0, 0.0, double(thick.size[2] - 1)});
  const Vector3 last_after = resampled.image.index_to_physical({0.0, 0.0, double(resampled.image.size[2] - 1)});
  EXPECT_LT(norm(last_before - last_after), 1e-9);
  ASSERT_TRUE(resampled.inside.threshold.has_value());
  EXPECT_EQ(*resampled.inside.threshold, 0.0);
  EXPECT_EQ(resampled.inside.inside, InsideSide::kBelow);
}

TEST(InterpolateThickSlices, GreyLevelsAreInterpolatedLinearlyAndKeepTheirThreshold) {
  Image image;
  image.size = {4, 4, 3};
  image.spacing = {0.5, 0.5, 2.0};
  image.values.resize(image.voxel_count());
  for (std::size_t k = 0; k < 3; ++k) {
    for (std::size_t n = 0; n < 16; ++n) image.values[k * 16 + n] = static_cast<float>(100 * k + n);
  }
  ExtractionOptions inside;
  inside.threshold = 150.0;
  const InterpolatedSlices result = interpolate_thick_slices(image, inside);
  ASSERT_TRUE(result.interpolated);
  EXPECT_EQ(result.substeps, 4u);
  EXPECT_EQ(*result.inside.threshold, 150.0);
  EXPECT_FLOAT_EQ(result.image.at(1, 0, 1), 25.0f + 1.0f);   // a quarter of the way to slice 1
  EXPECT_FLOAT_EQ(result.image.at(2, 1, 6), 150.0f + 6.0f);  // half way from slice 1 to 2
  EXPECT_FLOAT_EQ(result.image.at(3, 3, 8), 200.0f + 15.0f);
}

TEST(InterpolateThickSlices, AbsentLabelIsAnError) {
  PhantomOptions phantom;
  phantom.shape = PhantomShape::kSphere;
  phantom.size_mm = 10.0;
  phantom.spacing = {1.0, 1.0, 3.0};
  ExtractionOptions inside;
  inside.labels = {7};
  testing::expect_error([&] { interpolate_thick_slices(make_phantom(phantom), inside); }, {"none of the selected labels"});
}

}  // namespace
}  // namespace anatomesh
