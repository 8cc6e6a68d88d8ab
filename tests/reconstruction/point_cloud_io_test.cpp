// Reading PLY / XYZ / PTS / OFF point sets, the point-file detection, and malformed files.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "anatomesh/reconstruction/point_cloud.h"
#include "test_support.h"

namespace anatomesh {
namespace {

using testing::expect_error;
using testing::TemporaryDirectory;
using testing::write_text_file;

void expect_near(const Vector3& a, const Vector3& b) {
  EXPECT_NEAR(a.x, b.x, 1e-12);
  EXPECT_NEAR(a.y, b.y, 1e-12);
  EXPECT_NEAR(a.z, b.z, 1e-12);
}

TEST(PointCloudIo, XyzWithAndWithoutNormals) {
  TemporaryDirectory folder;
  write_text_file(folder / "plain.xyz", "# a comment\n1 2 3\n\n4.5 -5 6e-1\n7,8,9\n");
  const PointCloud plain = read_point_cloud(folder / "plain.xyz");
  ASSERT_EQ(plain.positions.size(), 3u);
  EXPECT_FALSE(plain.has_normals());
  expect_near(plain.positions[1], {4.5, -5, 0.6});
  expect_near(plain.positions[2], {7, 8, 9});
  write_text_file(folder / "normals.xyz", "0 0 0 0 0 1\n1 0 0 0 0 -1\n");
  const PointCloud with_normals = read_point_cloud(folder / "normals.xyz");
  ASSERT_TRUE(with_normals.has_normals());
  expect_near(with_normals.normals[1], {0, 0, -1});
}

TEST(PointCloudIo, XyzSyntaxErrorsNameFileAndLine) {
  TemporaryDirectory folder;
  write_text_file(folder / "bad.xyz", "1 2 3\n4 5 6\n7 8 x\n");
  expect_error([&] { read_point_cloud(folder / "bad.xyz"); }, {"bad.xyz:3", "'x' is not a number"});
  write_text_file(folder / "short.xyz", "1 2 3\n4 5\n");
  expect_error([&] { read_point_cloud(folder / "short.xyz"); }, {"short.xyz:2", "got 2 fields"});
  write_text_file(folder / "mixed.xyz", "1 2 3\n\n4 5 6 0 0 1\n");
  expect_error([&] { read_point_cloud(folder / "mixed.xyz"); }, {"mixed.xyz:3", "line 1 has 3"});
}

TEST(PointCloudIo, PtsWithCountAndExtraColumns) {
  TemporaryDirectory folder;
  write_text_file(folder / "scan.pts", "2\n1 2 3 -1200 10 20 30\n4 5 6 -1100 40 50 60\n");
  const PointCloud cloud = read_point_cloud(folder / "scan.pts");
  ASSERT_EQ(cloud.positions.size(), 2u);
  expect_near(cloud.positions[1], {4, 5, 6});
  write_text_file(folder / "wrong_count.pts", "3\n1 2 3\n4 5 6\n");
  expect_error([&] { read_point_cloud(folder / "wrong_count.pts"); }, {"wrong_count.pts", "declares 3 points", "holds 2"});
}

TEST(PointCloudIo, OffVerticesWithNormalsFacesIgnored) {
  TemporaryDirectory folder;
  write_text_file(folder / "points.off", "NOFF\n# comment\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n");
  const PointCloud cloud = read_point_cloud(folder / "points.off");
  ASSERT_EQ(cloud.positions.size(), 3u);
  ASSERT_TRUE(cloud.has_normals());
  expect_near(cloud.positions[2], {0, 1, 0});
  EXPECT_FALSE(is_point_cloud_file(folder / "points.off"));  // it has a face
  write_text_file(folder / "only_points.off", "OFF\n2 0 0\n0 0 0\n1 1 1\n");
  EXPECT_TRUE(is_point_cloud_file(folder / "only_points.off"));
  write_text_file(folder / "truncated.off", "OFF\n3 0 0\n0 0 0\n1 1 1\n");
  expect_error([&] { read_point_cloud(folder / "truncated.off"); }, {"truncated.off:4", "the file ends"});
}

TEST(PointCloudIo, AsciiPlyWithNormalsAndFaceElement) {
  TemporaryDirectory folder;
  write_text_file(folder / "points.ply",
                  "ply\nformat ascii 1.0\ncomment test\nelement vertex 2\nproperty float x\nproperty float y\n"
                  "property float z\nproperty uchar red\nproperty float nx\nproperty float ny\nproperty float nz\n"
                  "element face 0\nproperty list uchar int vertex_indices\nend_header\n"
                  "1 2 3 255 0 0 1\n4 5 6 0 1 0 0\n");
  const PointCloud cloud = read_point_cloud(folder / "points.ply");
  ASSERT_EQ(cloud.positions.size(), 2u);
  ASSERT_TRUE(cloud.has_normals());
  expect_near(cloud.positions[1], {4, 5, 6});
  expect_near(cloud.normals[1], {1, 0, 0});
  EXPECT_TRUE(is_point_cloud_file(folder / "points.ply"));
  write_text_file(folder / "mesh.ply",
                  "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                  "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_FALSE(is_point_cloud_file(folder / "mesh.ply"));
  write_text_file(folder / "short.ply",
                  "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                  "end_header\n0 0 0\n1 0\n");
  expect_error([&] { read_point_cloud(folder / "short.ply"); }, {"short.ply:9", "vertex 1 has 2 values"});
}

TEST(PointCloudIo, BinaryPlyRoundTripAndBigEndian) {
  TemporaryDirectory folder;
  PointCloud cloud;
  cloud.positions = {{0.5, -1.25, 3.0}, {1e-3, 2e6, -7.0}};
  cloud.normals = {{0, 0, 1}, {0.6, 0.8, 0}};
  write_point_cloud(cloud, folder / "round.ply");
  const PointCloud again = read_point_cloud(folder / "round.ply");
  ASSERT_EQ(again.positions.size(), 2u);
  ASSERT_TRUE(again.has_normals());
  expect_near(again.positions[1], cloud.positions[1]);
  expect_near(again.normals[1], cloud.normals[1]);
  EXPECT_TRUE(is_point_cloud_file(folder / "round.ply"));

  // A big-endian file with an element before the vertices and a float/short mix.
  std::string bytes =
      "ply\nformat binary_big_endian 1.0\nelement camera 1\nproperty list uchar short view\n"
      "element vertex 1\nproperty short x\nproperty float y\nproperty double z\nend_header\n";
  auto put_big = [&bytes](const void* data, std::size_t size) {
    const auto* raw = static_cast<const unsigned char*>(data);
    for (std::size_t i = size; i-- > 0;) bytes.push_back(static_cast<char>(raw[i]));
  };
  const unsigned char list_length = 2;
  bytes.push_back(static_cast<char>(list_length));
  const std::int16_t view[2] = {7, 8};
  put_big(&view[0], 2);
  put_big(&view[1], 2);
  const std::int16_t x = -12;
  const float y = 2.5f;
  const double z = 1e-9;
  put_big(&x, 2);
  put_big(&y, 4);
  put_big(&z, 8);
  write_text_file(folder / "big.ply", bytes);
  const PointCloud big = read_point_cloud(folder / "big.ply");
  ASSERT_EQ(big.positions.size(), 1u);
  expect_near(big.positions[0], {-12, 2.5, 1e-9});

  write_text_file(folder / "truncated.ply", bytes.substr(0, bytes.size() - 3));
  expect_error([&] { read_point_cloud(folder / "truncated.ply"); }, {"truncated.ply", "truncated binary PLY", "vertex 0"});
}

TEST(PointCloudIo, XyzRoundTripAndMissingFiles) {
  TemporaryDirectory folder;
  PointCloud cloud;
  cloud.positions = {{0.1, 0.2, 0.3}, {1.0 / 3.0, 2, 3}};
  write_point_cloud(cloud, folder / "round.xyz");
  const PointCloud again = read_point_cloud(folder / "round.xyz");
  ASSERT_EQ(again.positions.size(), 2u);
  EXPECT_EQ(again.positions[1].x, 1.0 / 3.0);  // 17 digits round-trip exactly
  expect_error([&] { read_point_cloud(folder / "absent.xyz"); }, {"absent.xyz", "not found"});
  expect_error([&] { read_point_cloud(folder / "cloud.las"); }, {"cloud.las", "unknown point cloud extension"});
  expect_error([&] { write_point_cloud(cloud, folder / "cloud.stl"); }, {"cloud.stl", ".xyz or .ply"});
  EXPECT_TRUE(is_point_cloud_file(folder / "round.xyz"));
  EXPECT_FALSE(is_point_cloud_file(folder / "surface.stl"));
}

TEST(PointCloudIo, RealMergedBunnyScansReadAsPoints) {
  const auto path = testing::shared_data("pointclouds/bunny_scans_merged_points.ply");
  if (path.empty()) GTEST_SKIP() << "shared data pointclouds/bunny_scans_merged_points.ply is absent";
  EXPECT_TRUE(is_point_cloud_file(path));
  const PointCloud cloud = read_point_cloud(path);
  EXPECT_EQ(cloud.positions.size(), 362272u);  // README: 362272 vertices, 0 faces
  EXPECT_FALSE(cloud.has_normals());
  Vector3 low = cloud.positions[0], high = cloud.positions[0];
  for (const Vector3& p : cloud.positions) {
    low = component_min(low, p);
    high = component_max(high, p);
  }
  // The scans cover the zipper surface's box (0.156 x 0.154 x 0.121, metres-scale units) and
  // reach a little beyond it (stray returns, which outlier removal deals with).
  EXPECT_GT(high.x - low.x, 0.156);
  EXPECT_LT(high.x - low.x, 0.2);
  EXPECT_GT(high.y - low.y, 0.154);
  EXPECT_LT(high.y - low.y, 0.2);
}

}  // namespace
}  // namespace anatomesh
