// Tests of the voxel-to-physical mapping, including a flipped, rotated direction matrix.
#include <gtest/gtest.h>

#include <cmath>

#include "anatomesh/core/error.h"
#include "anatomesh/core/image.h"

namespace anatomesh {
namespace {

Image make_rotated_flipped_image() {
  Image image;
  image.size = {4, 5, 6};
  image.spacing = {0.5, 0.75, 2.0};
  image.origin = {10.0, -20.0, 5.0};
  const double angle = std::acos(-1.0) / 6.0;  // 30 degrees about z, then the k axis flipped
  image.direction = {std::cos(angle), -std::sin(angle), 0.0, std::sin(angle), std::cos(angle), 0.0, 0.0, 0.0, -1.0};
  image.values.assign(image.voxel_count(), 0.0f);
  return image;
}

TEST(Image, IndexToPhysicalUsesOriginSpacingAndDirection) {
  const Image image = make_rotated_flipped_image();
  const Vector3 p = image.index_to_physical({2, 0, 3});
  const double angle = std::acos(-1.0) / 6.0;
  // index i=2 -> 1 mm along column 0 = (cos, sin, 0); k=3 -> 6 mm along column 2 = (0, 0, -1).
  EXPECT_NEAR(p.x, 10.0 + std::cos(angle), 1e-12);
  EXPECT_NEAR(p.y, -20.0 + std::sin(angle), 1e-12);
  EXPECT_NEAR(p.z, 5.0 - 6.0, 1e-12);
}

TEST(Image, PhysicalToIndexInvertsIndexToPhysical) {
  const Image image = make_rotated_flipped_image();
  const Vector3 index{1.25, 3.5, 4.75};
  const Vector3 back = image.physical_to_index(image.index_to_physical(index));
  EXPECT_NEAR(back.x, index.x, 1e-12);
  EXPECT_NEAR(back.y, index.y, 1e-12);
  EXPECT_NEAR(back.z, index.z, 1e-12);
}

TEST(Image, ValidateRejectsBadImages) {
  Image image = make_rotated_flipped_image();
  EXPECT_NO_THROW(validate_image(image, "ok"));
  image.spacing.y = 0.0;
  EXPECT_THROW(validate_image(image, "zero spacing"), Error);
  image = make_rotated_flipped_image();
  image.values.pop_back();
  EXPECT_THROW(validate_image(image, "short"), Error);
  image = make_rotated_flipped_image();
  image.direction = {1, 0, 0, 1, 0, 0, 0, 0, 1};
  EXPECT_THROW(validate_image(image, "singular"), Error);
}

}  // namespace
}  // namespace anatomesh
