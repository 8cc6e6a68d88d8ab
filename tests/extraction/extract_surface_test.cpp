// Tests of extract_surface on analytic phantoms and hand-made images: closedness, orientation, geometry, labels, errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <numbers>
#include <set>

#include "anatomesh/core/error.h"
#include "anatomesh/core/timer.h"
#include "anatomesh/extraction/extract_surface.h"
#include "anatomesh/image_io/image_io.h"
#include "anatomesh/phantoms/phantoms.h"
#include "test_support.h"

namespace anatomesh {
namespace {

constexpr double kPi = std::numbers::pi;

// ----- measurements on a SurfaceMesh ----------------------------------------------------------------

double signed_volume(const SurfaceMesh& mesh) {
  double volume = 0.0;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    const auto v = mesh.triangle(TriangleId(t));
    volume += dot(mesh.position(VertexId(v[0])), cross(mesh.position(VertexId(v[1])), mesh.position(VertexId(v[2]))));
  }
  return volume / 6.0;
}

double area(const SurfaceMesh& mesh) {
  double total = 0.0;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (mesh.is_triangle_alive(TriangleId(t))) total += mesh.triangle_area(TriangleId(t));
  }
  return total;
}

bool is_closed(const SurfaceMesh& mesh) {
  for (std::uint32_t c = 0; c < 3 * mesh.triangle_slot_count(); ++c) {
    if (mesh.is_triangle_alive(SurfaceMesh::triangle_of(Corner(c))) && !mesh.opposite(Corner(c)).valid()) return false;
  }
  return true;
}

// V - E + F of a closed surface (every edge has two corners).
long euler_characteristic(const SurfaceMesh& mesh) {
  const long faces = mesh.triangle_count();
  return static_cast<long>(mesh.vertex_count()) - 3 * faces / 2 + faces;
}

// Connected components by triangle adjacency, with each one's signed volume.
std::vector<double> component_volumes(const SurfaceMesh& mesh) {
  std::vector<int> component(mesh.triangle_slot_count(), -1);
  std::vector<double> volumes;
  for (std::uint32_t seed = 0; seed < mesh.triangle_slot_count(); ++seed) {
    if (component[seed] >= 0 || !mesh.is_triangle_alive(TriangleId(seed))) continue;
    const int id = static_cast<int>(volumes.size());
    volumes.push_back(0.0);
    std::vector<std::uint32_t> stack{seed};
    component[seed] = id;
    while (!stack.empty()) {
      const std::uint32_t t = stack.back();
      stack.pop_back();
      const auto v = mesh.triangle(TriangleId(t));
      volumes[static_cast<std::size_t>(id)] +=
          dot(mesh.position(VertexId(v[0])), cross(mesh.position(VertexId(v[1])), mesh.position(VertexId(v[2])))) / 6.0;
      for (int slot = 0; slot < 3; ++slot) {
        const Corner across = mesh.opposite(SurfaceMesh::corner(TriangleId(t), slot));
        if (!across.valid()) continue;
        const std::uint32_t n = SurfaceMesh::triangle_of(across).index();
        if (component[n] < 0) {
          component[n] = id;
          stack.push_back(n);
        }
      }
    }
  }
  return volumes;
}

// Largest |distance from centre - radius| over the vertices.
double sphere_deviation(const SurfaceMesh& mesh, const Vector3& centre, double radius) {
  double worst = 0.0;
  for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) {
    if (mesh.is_vertex_alive(VertexId(v))) worst = std::max(worst, std::abs(distance(mesh.position(VertexId(v)), centre) - radius));
  }
  return worst;
}

void expect_valid_closed_outward(const SurfaceMesh& mesh) {
  EXPECT_EQ(mesh.validate(), "");
  EXPECT_TRUE(is_closed(mesh));
  EXPECT_GT(signed_volume(mesh), 0.0);
}

using testing::expect_error;

ExtractionOptions label_options(std::vector<std::int32_t> labels) {
  ExtractionOptions options;
  options.labels = std::move(labels);
  return options;
}

// ----- sphere -----------------------------------------------------------------------------------------

TEST(ExtractSphere, ClosedOutwardOnTheAnalyticSphere) {
  const PhantomOptions phantom{.shape = PhantomShape::kSphere, .size_mm = 40.0, .spacing = {0.5, 0.5, 0.5}};
  const Image image = make_phantom(phantom);
  ExtractionReport report;
  const SurfaceMesh mesh = extract_surface(image, label_options({1}), &report);
  expect_valid_closed_outward(mesh);
  EXPECT_EQ(euler_characteristic(mesh), 2);
  EXPECT_EQ(report.component_count, 1u);
  EXPECT_EQ(report.non_manifold_vertex_count, 0u);
  EXPECT_EQ(report.triangle_count, mesh.triangle_count());
  EXPECT_EQ(report.labels_found, (std::vector<std::int32_t>{1}));
  EXPECT_LE(sphere_deviation(mesh, {0, 0, 0}, 14.0), 0.5 * image.voxel_diagonal());
  const PhantomFacts facts = phantom_facts(phantom);
  EXPECT_NEAR(signed_volume(mesh), facts.volume_mm3, 0.01 * facts.volume_mm3);
  // Marching cubes on a binary mask is a chamfered staircase whose facets take only a few
  // orientations, so its area exceeds the smooth sphere's by a margin that does not shrink
  // with the voxel size (measured +8.9% at 0.5 mm and at 0.25 mm); the smoothing stage removes it.
  EXPECT_GT(area(mesh), facts.area_mm2);
  EXPECT_LT(area(mesh), 1.10 * facts.area_mm2);
}

TEST(ExtractSphere, RotatedFlippedDirectionGivesTheSamePhysicalSphere) {
  const PhantomOptions phantom{.shape = PhantomShape::kSphere, .size_mm = 40.0, .spacing = {0.5, 0.5, 0.5},
                               .rotation_deg = 30.0, .flip_k = true};
  const Image image = make_phantom(phantom);
  const SurfaceMesh mesh = extract_surface(image, label_options({1}));
  expect_valid_closed_outward(mesh);
  // Were the direction ignored, the vertices would form a sphere about another centre.
  EXPECT_LE(sphere_deviation(mesh, {0, 0, 0}, 14.0), 0.5 * image.voxel_diagonal());
  const double volume = phantom_facts(phantom).volume_mm3;
  EXPECT_NEAR(signed_volume(mesh), volume, 0.01 * volume);
}

TEST(ExtractSphere, AnisotropicSpacing) {
  const PhantomOptions phantom{.shape = PhantomShape::kSphere, .size_mm = 40.0, .spacing = {0.5, 0.5, 1.5},
                               .rotation_deg = 15.0};
  const Image image = make_phantom(phantom);
  const SurfaceMesh mesh = extract_surface(image, label_options({1}));
  expect_valid_closed_outward(mesh);
  EXPECT_LE(sphere_deviation(mesh, {0, 0, 0}, 14.0), 0.5 * image.voxel_diagonal());
  const PhantomFacts facts = phantom_facts(phantom);
  EXPECT_NEAR(signed_volume(mesh), facts.volume_mm3, 0.01 * facts.volume_mm3);
  // 1.5 mm steps along k make a coarser staircase: measured +16.5%.
  EXPECT_GT(area(mesh), facts.area_mm2);
  EXPECT_LT(area(mesh), 1.20 * facts.area_mm2);
}

// ----- torus, bifurcation, nested spheres -----------------------------------------------------------------

TEST(ExtractTorus, GenusOne) {
  const PhantomOptions phantom{.shape = PhantomShape::kTorus, .size_mm = 40.0, .spacing = {0.5, 0.5, 0.5}, .rotation_deg = 10.0};
  const SurfaceMesh mesh = extract_surface(make_phantom(phantom), label_options({1}));
  expect_valid_closed_outward(mesh);
  EXPECT_EQ(euler_characteristic(mesh), 0);  // genus 1
  const PhantomFacts facts = phantom_facts(phantom);
  EXPECT_EQ(facts.genus, 1);
  EXPECT_NEAR(signed_volume(mesh), facts.volume_mm3, 0.01 * facts.volume_mm3);
  EXPECT_LT(area(mesh), 1.10 * facts.area_mm2);
}

TEST(ExtractBifurcation, OneClosedGenusZeroComponentWithCappedEnds) {
  const PhantomOptions phantom{.shape = PhantomShape::kBifurcationAneurysm, .size_mm = 40.0, .spacing = {0.5, 0.5, 0.5}};
  const Image image = make_phantom(phantom);
  ExtractionReport report;
  const SurfaceMesh mesh = extract_surface(image, label_options({1}), &report);
  expect_valid_closed_outward(mesh);
  EXPECT_EQ(report.component_count, 1u);
  EXPECT_EQ(euler_characteristic(mesh), 2);  // genus 0
  const PhantomFacts facts = phantom_facts(phantom);
  EXPECT_NEAR(signed_volume(mesh), facts.volume_mm3, 0.01 * facts.volume_mm3);
  // Measured +5.2%: the flat caps are exact, the tubes carry the staircase excess.
  EXPECT_GT(area(mesh), facts.area_mm2);
  EXPECT_LT(area(mesh), 1.10 * facts.area_mm2);
  // The vessel ends are closed by flat caps on the field-of-view faces, 20 mm from the centre.
  std::size_t on_bottom = 0;
  for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) {
    const Vector3& p = mesh.position(VertexId(v));
    EXPECT_LE(std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}), 20.0 + 1e-9);
    on_bottom += std::abs(p.z + 20.0) < 1e-9;
  }
  EXPECT_GT(on_bottom, 20u);
}

TEST(ExtractBifurcation, RotatedFlippedFieldOfViewStillOneGenusZeroComponent) {
  const PhantomOptions phantom{.shape = PhantomShape::kBifurcationAneurysm, .size_mm = 40.0, .spacing = {0.5, 0.5, 0.5},
                               .rotation_deg = 30.0, .flip_k = true};
  ExtractionReport report;
  const SurfaceMesh mesh = extract_surface(make_phantom(phantom), label_options({1}), &report);
  expect_valid_closed_outward(mesh);
  EXPECT_EQ(report.component_count, 1u);
  EXPECT_EQ(euler_characteristic(mesh), 2);
  // The rotated box cuts the vessels elsewhere: the facts follow the box.
  const PhantomFacts facts = phantom_facts(phantom);
  EXPECT_NEAR(signed_volume(mesh), facts.volume_mm3, 0.01 * facts.volume_mm3);
  EXPECT_LT(area(mesh), 1.10 * facts.area_mm2);
}

TEST(ExtractNestedSpheres, CoreOnly) {
  const PhantomOptions phantom{.shape = PhantomShape::kNestedSpheres, .size_mm = 40.0, .spacing = {0.5, 0.5, 0.5}};
  const Image image = make_phantom(phantom);
  ExtractionReport report;
  const SurfaceMesh mesh = extract_surface(image, label_options({2}), &report);
  expect_valid_closed_outward(mesh);
  EXPECT_LE(sphere_deviation(mesh, {0, 0, 0}, 8.0), 0.5 * image.voxel_diagonal());
  EXPECT_NEAR(signed_volume(mesh), 4.0 / 3.0 * kPi * 512.0, 0.02 * 4.0 / 3.0 * kPi * 512.0);
  for (std::int32_t label : mesh.labels()) EXPECT_EQ(label, 2);
  EXPECT_EQ(report.labels_found, (std::vector<std::int32_t>{2}));
}

TEST(ExtractNestedSpheres, ShellOnlyHasACavityFacingInwards) {
  const PhantomOptions phantom{.shape = PhantomShape::kNestedSpheres, .size_mm = 40.0, .spacing = {0.5, 0.5, 0.5}};
  const SurfaceMesh mesh = extract_surface(make_phantom(phantom), label_options({1}));
  EXPECT_EQ(mesh.validate(), "");
  EXPECT_TRUE(is_closed(mesh));
  std::vector<double> volumes = component_volumes(mesh);
  ASSERT_EQ(volumes.size(), 2u);
  std::sort(volumes.begin(), volumes.end());
  // The cavity wall faces into the cavity (away from the material): negative volume.
  const double core = 4.0 / 3.0 * kPi * 512.0;
  const double outer = 4.0 / 3.0 * kPi * std::pow(15.2, 3);
  EXPECT_NEAR(volumes[0], -core, 0.02 * core);
  EXPECT_NEAR(volumes[1], outer, 0.01 * outer);
}

TEST(ExtractNestedSpheres, BothLabelsGiveTheOuterSphereLabelledByItsVoxels) {
  const PhantomOptions phantom{.shape = PhantomShape::kNestedSpheres, .size_mm = 40.0, .spacing = {0.5, 0.5, 0.5}};
  const Image image = make_phantom(phantom);
  ExtractionReport report;
  const SurfaceMesh mesh = extract_surface(image, label_options({1, 2}), &report);
  expect_valid_closed_outward(mesh);
  EXPECT_LE(sphere_deviation(mesh, {0, 0, 0}, 15.2), 0.5 * image.voxel_diagonal());
  for (std::int32_t label : mesh.labels()) EXPECT_EQ(label, 1);  // only the shell touches the outside
  EXPECT_EQ(report.labels_found, (std::vector<std::int32_t>{1, 2}));
}

// ----- hand-made images -------------------------------------------------------------------------------

Image blank_image(std::size_t n) {
  Image image;
  image.size = {n, n, n};
  image.spacing = {1.0, 1.0, 1.0};
  image.values.assign(image.voxel_count(), 0.0f);
  return image;
}

void fill_box(Image& image, std::array<std::size_t, 3> low, std::array<std::size_t, 3> high, float value) {
  for (std::size_t k = low[2]; k < high[2]; ++k)
    for (std::size_t j = low[1]; j < high[1]; ++j)
      for (std::size_t i = low[0]; i < high[0]; ++i) image.values[image.linear_index(i, j, k)] = value;
}

TEST(ExtractLabels, TouchingBlobsKeepTheirOwnLabels) {
  Image image = blank_image(12);
  fill_box(image, {2, 2, 2}, {6, 10, 10}, 3.0f);
  fill_box(image, {6, 2, 2}, {10, 10, 10}, 5.0f);
  ExtractionReport report;
  const SurfaceMesh mesh = extract_surface(image, label_options({3, 5}), &report);
  expect_valid_closed_outward(mesh);
  EXPECT_EQ(report.labels_found, (std::vector<std::int32_t>{3, 5}));
  std::map<std::int32_t, int> counts;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    const auto v = mesh.triangle(TriangleId(t));
    const double x = (mesh.position(VertexId(v[0])).x + mesh.position(VertexId(v[1])).x + mesh.position(VertexId(v[2])).x) / 3.0;
    const std::int32_t label = mesh.label(TriangleId(t));
    ++counts[label];
    // Voxels 2..5 hold label 3 and 6..9 label 5; the surface lies half a voxel outside them.
    if (x < 5.0) {
      EXPECT_EQ(label, 3) << "x " << x;
    }
    if (x > 6.0) {
      EXPECT_EQ(label, 5) << "x " << x;
    }
  }
  EXPECT_EQ(counts.size(), 2u);
  // Mirror images, up to the tie-breaks along the interface.
  EXPECT_NEAR(counts[3], counts[5], 0.05 * counts[3]);
}

TEST(ExtractLabels, LargestComponentDropsTheSmallBlob) {
  Image image = blank_image(16);
  fill_box(image, {1, 1, 1}, {9, 9, 9}, 1.0f);
  fill_box(image, {11, 11, 11}, {14, 14, 14}, 1.0f);
  ExtractionReport all_report;
  const SurfaceMesh all = extract_surface(image, label_options({1}), &all_report);
  EXPECT_EQ(all_report.component_count, 2u);
  EXPECT_EQ(all_report.components_removed, 0u);
  ExtractionOptions options = label_options({1});
  options.largest_component = true;
  ExtractionReport report;
  const SurfaceMesh largest = extract_surface(image, options, &report);
  expect_valid_closed_outward(largest);
  EXPECT_EQ(report.component_count, 2u);
  EXPECT_EQ(report.components_removed, 1u);
  EXPECT_EQ(component_volumes(largest).size(), 1u);
  for (std::uint32_t v = 0; v < largest.vertex_slot_count(); ++v) EXPECT_LT(largest.position(VertexId(v)).x, 10.0);
  EXPECT_LT(largest.triangle_count(), all.triangle_count());
  EXPECT_EQ(largest.vertex_count(), report.vertex_count);
}

TEST(ExtractLabels, ObjectFillingTheImageIsClosedOnTheFieldOfView) {
  Image image = blank_image(6);
  std::fill(image.values.begin(), image.values.end(), 1.0f);
  image.origin = {10.0, 20.0, 30.0};
  image.spacing = {0.5, 1.0, 2.0};
  const SurfaceMesh mesh = extract_surface(image, label_options({1}));
  expect_valid_closed_outward(mesh);
  const auto [low, high] = mesh.bounding_box();
  // Half a voxel beyond the outer voxel centres on every side.
  EXPECT_NEAR(low.x, 9.75, 1e-9);
  EXPECT_NEAR(high.x, 12.75, 1e-9);
  EXPECT_NEAR(low.z, 29.0, 1e-9);
  EXPECT_NEAR(high.z, 41.0, 1e-9);
}

TEST(ExtractLabels, NoisyPhantomStaysAValidMeshAndCountsPinches) {
  const PhantomOptions phantom{.shape = PhantomShape::kSphere, .size_mm = 20.0, .spacing = {0.5, 0.5, 0.5}, .noise = 0.4};
  ExtractionReport report;
  const SurfaceMesh mesh = extract_surface(make_phantom(phantom), label_options({1}), &report);
  EXPECT_EQ(mesh.validate(), "");
  EXPECT_TRUE(is_closed(mesh));
  EXPECT_GT(report.component_count, 1u);  // speckle outside the sphere
  std::size_t tagged = 0;
  for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) tagged += (mesh.vertex_tags(VertexId(v)) & kVertexNonManifold) != 0;
  EXPECT_EQ(report.non_manifold_vertex_count, tagged);
}

// ----- threshold mode --------------------------------------------------------------------------------

Image radial_image(double scale, double offset) {
  Image image = blank_image(40);
  image.spacing = {0.5, 0.5, 0.5};
  image.origin = {-9.75, -9.75, -9.75};
  for (std::size_t k = 0; k < 40; ++k)
    for (std::size_t j = 0; j < 40; ++j)
      for (std::size_t i = 0; i < 40; ++i) {
        const Vector3 p = image.index_to_physical({static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)});
        image.values[image.linear_index(i, j, k)] = static_cast<float>(offset + scale * norm(p));
      }
  return image;
}

TEST(ExtractThreshold, AboveAndBelowGiveTheSameSphere) {
  ExtractionOptions above;
  above.threshold = 93.0;  // 100 - r > 93: r < 7
  above.inside = InsideSide::kAbove;
  const SurfaceMesh bright = extract_surface(radial_image(-1.0, 100.0), above);
  expect_valid_closed_outward(bright);
  // Linear interpolation of a field linear in r: off the sphere only by chord sag, O(h^2 / r).
  EXPECT_LE(sphere_deviation(bright, {0, 0, 0}, 7.0), 0.05);
  ExtractionOptions below;
  below.threshold = 7.0;
  below.inside = InsideSide::kBelow;
  ExtractionReport report;
  const SurfaceMesh dark = extract_surface(radial_image(1.0, 0.0), below, &report);
  expect_valid_closed_outward(dark);
  EXPECT_LE(sphere_deviation(dark, {0, 0, 0}, 7.0), 0.05);
  EXPECT_NEAR(signed_volume(dark), signed_volume(bright), 1e-3 * signed_volume(bright));
  EXPECT_EQ(report.labels_found, (std::vector<std::int32_t>{1}));
  for (std::int32_t label : dark.labels()) EXPECT_EQ(label, 1);
}

TEST(ExtractThreshold, ValuesEqualToTheThresholdAreOutside) {
  // Integer grey levels with many voxels exactly at the threshold.
  Image image = blank_image(10);
  fill_box(image, {2, 2, 2}, {8, 8, 8}, 100.0f);
  fill_box(image, {3, 3, 3}, {7, 7, 7}, 200.0f);
  ExtractionOptions options;
  options.threshold = 100.0;
  const SurfaceMesh mesh = extract_surface(image, options);
  expect_valid_closed_outward(mesh);
  const auto [low, high] = mesh.bounding_box();
  // Only the 200 block is inside: its surface lies (just) beyond voxels 2 and 7, which hold
  // the threshold value itself, and never reaches the background.
  EXPECT_GE(low.x, 2.0 - 1e-6);
  EXPECT_LE(high.x, 7.0 + 1e-6);
}

TEST(ExtractThreshold, BorderObjectCapsSitOnTheFieldOfView) {
  Image image = blank_image(8);
  for (std::size_t k = 0; k < 8; ++k)
    for (std::size_t j = 0; j < 8; ++j)
      for (std::size_t i = 0; i < 8; ++i) image.values[image.linear_index(i, j, k)] = static_cast<float>(10 + 3 * i);
  ExtractionOptions options;
  options.threshold = 20.0;  // inside from i = 4 (22) to the border i = 7
  const SurfaceMesh mesh = extract_surface(image, options);
  expect_valid_closed_outward(mesh);
  const auto [low, high] = mesh.bounding_box();
  EXPECT_NEAR(high.x, 7.5, 1e-6);
  EXPECT_NEAR(low.y, -0.5, 1e-6);
  EXPECT_NEAR(low.x, 10.0 / 3.0, 1e-6);  // interpolated between 19 and 22
}

// ----- errors ------------------------------------------------------------------------------------------

TEST(ExtractErrors, MissingLabelListsThePresentOnes) {
  const Image image = make_phantom({.shape = PhantomShape::kNestedSpheres, .size_mm = 10.0, .spacing = {1, 1, 1}});
  expect_error([&] { extract_surface(image, label_options({7})); }, {"label 7 not found in image; labels present: 0 1 2"});
  // A missing label next to a present one is only a warning.
  ExtractionReport report;
  extract_surface(image, label_options({2, 7}), &report);
  EXPECT_EQ(report.labels_found, (std::vector<std::int32_t>{2}));
}

TEST(ExtractErrors, ModeMustBeExactlyOne) {
  const Image image = make_phantom({.shape = PhantomShape::kSphere, .size_mm = 10.0, .spacing = {1, 1, 1}});
  expect_error([&] { extract_surface(image, {}); }, {"labels", "threshold"});
  ExtractionOptions both = label_options({1});
  both.threshold = 0.5;
  expect_error([&] { extract_surface(image, both); }, {"not both"});
  ExtractionOptions nothing;
  nothing.threshold = 5.0;
  expect_error([&] { extract_surface(image, nothing); }, {"no voxel is above the threshold", "0", "1"});
  Image broken = image;
  broken.values.pop_back();
  expect_error([&] { extract_surface(broken, label_options({1})); }, {"values"});
}

// ----- real data: the frog's 25 tissues ------------------------------------------------------------------

TEST(ExtractRealData, FrogAllTissues) {
  const auto path = testing::shared_data("volumes/vtkdata_frog/frogtissue.mhd");
  if (path.empty()) GTEST_SKIP() << "shared data volumes/vtkdata_frog/frogtissue.mhd is absent";
  const Image image = read_image(path);
  ExtractionOptions options;
  for (std::int32_t label = 1; label <= 29; ++label) options.labels.push_back(label);
  ExtractionReport report;
  const Stopwatch stopwatch;
  const SurfaceMesh mesh = extract_surface(image, options, &report);
  std::cout << "frog: " << report.triangle_count << " triangles, " << report.vertex_count << " vertices, "
            << report.component_count << " components, " << report.non_manifold_vertex_count
            << " non-manifold vertices, " << report.seconds << " s\n";
  EXPECT_EQ(report.labels_found.size(), 25u);  // labels 18, 19, 22 and 28 are not used
  EXPECT_GT(report.triangle_count, 1'200'000u);
  EXPECT_LT(report.triangle_count, 1'800'000u);
  EXPECT_EQ(mesh.validate(), "");
  EXPECT_TRUE(is_closed(mesh));
  EXPECT_GT(signed_volume(mesh), 0.0);
}

}  // namespace
}  // namespace anatomesh
