// Tests of the analytic phantoms: grid geometry, physical-space labelling under any direction, noise, and the facts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "anatomesh/core/error.h"
#include "anatomesh/phantoms/phantoms.h"

namespace anatomesh {
namespace {

constexpr double kPi = std::numbers::pi;

Vector3 index_of(std::size_t i, std::size_t j, std::size_t k) {
  return {static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)};
}

double inside_volume(const Image& image) {
  const auto inside = std::count_if(image.values.begin(), image.values.end(), [](float v) { return v > 0.0f; });
  return static_cast<double>(inside) * image.spacing.x * image.spacing.y * image.spacing.z;
}

Vector3 column(const Image& image, int c) {
  return {image.direction[static_cast<std::size_t>(c)], image.direction[static_cast<std::size_t>(3 + c)],
          image.direction[static_cast<std::size_t>(6 + c)]};
}

double determinant(const Image& image) { return dot(column(image, 0), cross(column(image, 1), column(image, 2))); }

TEST(PhantomShapeNames, RoundTrip) {
  for (const PhantomShape shape :
       {PhantomShape::kSphere, PhantomShape::kTorus, PhantomShape::kBifurcationAneurysm, PhantomShape::kNestedSpheres}) {
    EXPECT_EQ(parse_phantom_shape(phantom_shape_name(shape)), shape);
  }
  EXPECT_EQ(phantom_shape_name(PhantomShape::kBifurcationAneurysm), "bifurcation_aneurysm");
  EXPECT_FALSE(parse_phantom_shape("cube").has_value());
  EXPECT_FALSE(parse_phantom_shape("Sphere").has_value());
}

TEST(MakePhantom, GridIsCentredOnThePhysicalOrigin) {
  const Image image = make_phantom({.shape = PhantomShape::kSphere, .size_mm = 40.0, .spacing = {0.5, 0.5, 0.5}});
  EXPECT_EQ(image.size, (std::array<std::size_t, 3>{80, 80, 80}));
  const Vector3 centre = image.index_to_physical({39.5, 39.5, 39.5});
  EXPECT_NEAR(norm(centre), 0.0, 1e-12);
  // Voxel 0's centre is half a voxel inside the box corner.
  const Vector3 first = image.index_to_physical({0, 0, 0});
  EXPECT_NEAR(first.x, -19.75, 1e-12);
  EXPECT_NEAR(first.y, -19.75, 1e-12);
  EXPECT_NEAR(first.z, -19.75, 1e-12);
  EXPECT_EQ(image.at(40, 40, 40), 1.0f);
  EXPECT_EQ(image.at(0, 0, 0), 0.0f);
}

TEST(MakePhantom, RotationIsAboutTheDiagonalAndFlipMirrors) {
  const Image rotated = make_phantom({.shape = PhantomShape::kSphere, .size_mm = 10.0, .spacing = {1, 1, 1}, .rotation_deg = 30.0});
  const Vector3 diagonal{1, 1, 1};
  const Vector3 turned = rotated.index_to_physical(diagonal) - rotated.index_to_physical({0, 0, 0});
  EXPECT_NEAR(distance(turned, diagonal), 0.0, 1e-12);  // the axis stays put
  EXPECT_NEAR(dot(column(rotated, 0), Vector3{1, 0, 0}), (1.0 + 2.0 * std::cos(kPi / 6.0)) / 3.0, 1e-12);
  EXPECT_NEAR(determinant(rotated), 1.0, 1e-12);
  const Image flipped =
      make_phantom({.shape = PhantomShape::kSphere, .size_mm = 10.0, .spacing = {1, 1, 1}, .rotation_deg = 30.0, .flip_k = true});
  EXPECT_NEAR(determinant(flipped), -1.0, 1e-12);
  EXPECT_NEAR(distance(column(flipped, 2), -column(rotated, 2)), 0.0, 1e-12);
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(dot(column(flipped, a), column(flipped, b)), a == b ? 1.0 : 0.0, 1e-12);
  }
}

TEST(MakePhantom, VoxelsAreLabelledAtTheirPhysicalCentres) {
  for (const bool flip : {false, true}) {
    const PhantomOptions options{.shape = PhantomShape::kNestedSpheres, .size_mm = 20.0, .spacing = {0.5, 0.7, 0.9},
                                 .rotation_deg = 37.0, .flip_k = flip};
    const Image image = make_phantom(options);
    EXPECT_EQ(image.size, (std::array<std::size_t, 3>{40, 29, 22}));
    std::size_t checked = 0;
    for (std::size_t k = 0; k < image.size[2]; k += 3) {
      for (std::size_t j = 0; j < image.size[1]; j += 2) {
        for (std::size_t i = 0; i < image.size[0]; ++i) {
          const Vector3 p = image.index_to_physical(index_of(i, j, k));
          ASSERT_EQ(image.at(i, j, k), static_cast<float>(phantom_label(options, p))) << i << " " << j << " " << k;
          ++checked;
        }
      }
    }
    EXPECT_GT(checked, 3000u);
  }
}

TEST(MakePhantom, SamePhysicalObjectWhateverTheDirection) {
  const PhantomOptions straight{.shape = PhantomShape::kTorus, .size_mm = 40.0, .spacing = {0.5, 0.5, 0.5}};
  PhantomOptions turned = straight;
  turned.rotation_deg = 30.0;
  turned.flip_k = true;
  const Image a = make_phantom(straight);
  const Image b = make_phantom(turned);
  const double expected = phantom_facts(straight).volume_mm3;
  EXPECT_NEAR(inside_volume(a), expected, 0.01 * expected);
  EXPECT_NEAR(inside_volume(b), expected, 0.01 * expected);
  // A point clearly inside the tube and one in the hole agree in both grids.
  for (const Vector3& p : {Vector3{11.2, 0.0, 0.0}, Vector3{0.0, -11.2, 1.0}, Vector3{0.0, 0.0, 0.0}}) {
    const auto label_at = [&](const Image& image) {
      const Vector3 index = image.physical_to_index(p);
      return image.at(static_cast<std::size_t>(std::lround(index.x)), static_cast<std::size_t>(std::lround(index.y)),
                      static_cast<std::size_t>(std::lround(index.z)));
    };
    EXPECT_EQ(label_at(a), label_at(b));
    EXPECT_EQ(label_at(a), static_cast<float>(phantom_label(straight, p)));
  }
}

TEST(MakePhantom, AnisotropicSpacing) {
  const PhantomOptions options{.shape = PhantomShape::kSphere, .size_mm = 40.0, .spacing = {0.5, 0.5, 1.5}};
  const Image image = make_phantom(options);
  EXPECT_EQ(image.size, (std::array<std::size_t, 3>{80, 80, 27}));
  const double expected = phantom_facts(options).volume_mm3;
  EXPECT_NEAR(inside_volume(image), expected, 0.01 * expected);
}

TEST(MakePhantom, NestedSpheresHoldBothLabels) {
  const PhantomOptions options{.shape = PhantomShape::kNestedSpheres, .size_mm = 40.0, .spacing = {0.5, 0.5, 0.5}};
  const Image image = make_phantom(options);
  const auto count = [&](float label) { return std::count(image.values.begin(), image.values.end(), label); };
  const double voxel = 0.125;
  const double core = 4.0 / 3.0 * kPi * std::pow(8.0, 3);
  const double shell = 4.0 / 3.0 * kPi * std::pow(15.2, 3) - core;
  EXPECT_NEAR(static_cast<double>(count(2.0f)) * voxel, core, 0.02 * core);
  EXPECT_NEAR(static_cast<double>(count(1.0f)) * voxel, shell, 0.01 * shell);
  EXPECT_EQ(static_cast<std::size_t>(count(0.0f) + count(1.0f) + count(2.0f)), image.voxel_count());
  EXPECT_EQ(phantom_facts(options).labels, (std::vector<int>{1, 2}));
}

TEST(MakePhantom, NoiseFlipsOnlyVoxelsNearTheBoundaryAndIsSeeded) {
  PhantomOptions options{.shape = PhantomShape::kSphere, .size_mm = 20.0, .spacing = {0.5, 0.5, 0.5}};
  const Image clean = make_phantom(options);
  options.noise = 0.3;
  const Image noisy = make_phantom(options);
  EXPECT_EQ(make_phantom(options).values, noisy.values);  // same seed, same image
  options.seed = 2;
  EXPECT_NE(make_phantom(options).values, noisy.values);
  options.noise = 1.0;
  const Image all_flipped = make_phantom(options);
  std::size_t band = 0, flipped = 0, flipped_by_all = 0;
  for (std::size_t k = 0; k < clean.size[2]; ++k) {
    for (std::size_t j = 0; j < clean.size[1]; ++j) {
      for (std::size_t i = 0; i < clean.size[0]; ++i) {
        const double d = phantom_signed_distance(options, clean.index_to_physical(index_of(i, j, k)));
        const bool changed = noisy.at(i, j, k) != clean.at(i, j, k);
        const bool near = std::abs(d) < 0.5;
        band += near;
        flipped += changed;
        flipped_by_all += all_flipped.at(i, j, k) != clean.at(i, j, k);
        if (!near) {
          ASSERT_FALSE(changed) << "voxel " << i << " " << j << " " << k << " at distance " << d;
        }
      }
    }
  }
  EXPECT_GT(band, 1000u);
  EXPECT_EQ(flipped_by_all, band);
  EXPECT_NEAR(static_cast<double>(flipped) / static_cast<double>(band), 0.3, 0.03);
}

TEST(PhantomSignedDistance, ExactForSphereAndTorus) {
  const PhantomOptions sphere{.shape = PhantomShape::kSphere, .size_mm = 40.0};
  EXPECT_NEAR(phantom_signed_distance(sphere, {0, 0, 0}), -14.0, 1e-12);
  EXPECT_NEAR(phantom_signed_distance(sphere, {0, 20, 0}), 6.0, 1e-12);
  const PhantomOptions torus{.shape = PhantomShape::kTorus, .size_mm = 40.0};
  EXPECT_NEAR(phantom_signed_distance(torus, {11.2, 0, 0}), -4.0, 1e-12);  // tube centre line
  EXPECT_NEAR(phantom_signed_distance(torus, {0, 0, 0}), 7.2, 1e-12);      // centre of the hole
  EXPECT_NEAR(phantom_signed_distance(torus, {0, 11.2, 4.0}), 0.0, 1e-12);
}

TEST(PhantomSignedDistance, BifurcationPieces) {
  const PhantomOptions options{.shape = PhantomShape::kBifurcationAneurysm, .size_mm = 40.0};
  // On the parent axis, far below the blends: exact tube distance (radius 3.6 mm).
  EXPECT_NEAR(phantom_signed_distance(options, {0, 0, -15}), -3.6, 1e-9);
  EXPECT_NEAR(phantom_signed_distance(options, {5.6, 0, -15}), 2.0, 1e-9);
  // Dome top of the sac: centre (0,0,4.4), radius 4.8.
  EXPECT_NEAR(phantom_signed_distance(options, {0, 0, 9.2}), 0.0, 1e-9);
  // Along a daughter, far out: Murray radius 3.6 / 2^(1/3).
  const double r = 3.6 / std::cbrt(2.0);
  const Vector3 on_axis = Vector3{0, 0, -3.2} + 15.0 * Vector3{std::sqrt(0.5), 0, std::sqrt(0.5)};
  EXPECT_NEAR(phantom_signed_distance(options, on_axis), -r, 1e-9);
  // Between the daughters, above the sac: outside.
  EXPECT_GT(phantom_signed_distance(options, {0, 0, 14}), 0.0);
}

TEST(PhantomFacts, AnalyticValues) {
  const PhantomFacts sphere = phantom_facts({.shape = PhantomShape::kSphere, .size_mm = 40.0});
  EXPECT_NEAR(sphere.volume_mm3, 4.0 / 3.0 * kPi * 14.0 * 14.0 * 14.0, 1e-9);
  EXPECT_NEAR(sphere.area_mm2, 4.0 * kPi * 14.0 * 14.0, 1e-9);
  EXPECT_EQ(sphere.genus, 0);
  const PhantomFacts torus = phantom_facts({.shape = PhantomShape::kTorus, .size_mm = 40.0});
  EXPECT_NEAR(torus.volume_mm3, 2.0 * kPi * kPi * 11.2 * 16.0, 1e-9);
  EXPECT_NEAR(torus.area_mm2, 4.0 * kPi * kPi * 11.2 * 4.0, 1e-9);
  EXPECT_EQ(torus.genus, 1);
  EXPECT_EQ(torus.components, 1);
}

TEST(PhantomFacts, NumericIntegrationMatchesTheAnalyticShapes) {
  for (const PhantomShape shape : {PhantomShape::kSphere, PhantomShape::kTorus}) {
    const PhantomOptions options{.shape = shape, .size_mm = 40.0, .rotation_deg = 20.0, .flip_k = true};
    const PhantomFacts exact = phantom_facts(options);
    const PhantomFacts numeric = integrate_phantom_facts(options, 120);
    // Measured within 1e-4 relative at 100 cells; the default 200 is tighter still.
    EXPECT_NEAR(numeric.volume_mm3, exact.volume_mm3, 5e-4 * exact.volume_mm3) << phantom_shape_name(shape);
    EXPECT_NEAR(numeric.area_mm2, exact.area_mm2, 5e-4 * exact.area_mm2) << phantom_shape_name(shape);
  }
}

TEST(PhantomFacts, BifurcationAgreesWithTheVoxelCountAndIsStable) {
  const PhantomOptions options{.shape = PhantomShape::kBifurcationAneurysm, .size_mm = 40.0, .spacing = {0.25, 0.25, 0.25}};
  const PhantomFacts facts = phantom_facts(options);
  EXPECT_EQ(facts.genus, 0);
  EXPECT_EQ(facts.components, 1);
  EXPECT_EQ(facts.labels, (std::vector<int>{1}));
  // Voxel counting at a quarter millimetre is unbiased to well under a percent.
  EXPECT_NEAR(inside_volume(make_phantom(options)), facts.volume_mm3, 0.01 * facts.volume_mm3);
  // A coarser integration grid agrees: the extrapolation has converged.
  const PhantomFacts coarse = integrate_phantom_facts(options, 120);
  EXPECT_NEAR(coarse.volume_mm3, facts.volume_mm3, 3e-3 * facts.volume_mm3);
  EXPECT_NEAR(coarse.area_mm2, facts.area_mm2, 3e-3 * facts.area_mm2);
  const PhantomFacts cached = phantom_facts(options);
  EXPECT_EQ(cached.area_mm2, facts.area_mm2);
}

TEST(PhantomOptionsErrors, AreNamed) {
  EXPECT_THROW(make_phantom({.size_mm = -1.0}), Error);
  EXPECT_THROW(make_phantom({.spacing = {0.5, 0.0, 0.5}}), Error);
  EXPECT_THROW(make_phantom({.noise = 1.5}), Error);
  EXPECT_THROW(make_phantom({.size_mm = 1000.0, .spacing = {0.1, 0.1, 0.1}}), Error);
  try {
    make_phantom({.noise = -0.1});
    FAIL();
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("noise"), std::string::npos);
  }
}

}  // namespace
}  // namespace anatomesh
