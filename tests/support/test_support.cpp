// Inline test meshes, temporary folders and the lookup of the real data beside the project.
#include "test_support.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>

namespace anatomesh::testing {

TemporaryDirectory::TemporaryDirectory() {
  std::random_device device;
  const auto base = std::filesystem::temp_directory_path();
  for (int attempt = 0; attempt < 100; ++attempt) {
    auto candidate = base / ("anatomesh_test_" + std::to_string(device()));
    if (std::filesystem::create_directory(candidate)) {
      path_ = candidate;
      return;
    }
  }
  throw std::runtime_error("could not create a temporary directory");
}

TemporaryDirectory::~TemporaryDirectory() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

CommandResult run_in_directory(const std::string& program, const std::string& arguments, const std::filesystem::path& directory) {
  const std::string command = "cd '" + directory.string() + "' && '" + program + "' " + arguments + " 2>&1";
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) result.output += buffer.data();
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

std::filesystem::path shared_data(const std::string& relative) {
  std::filesystem::path root;
  if (const char* from_environment = std::getenv("ANATOMESH_SHARED_DATA")) {
    root = from_environment;
  } else {
    root = std::filesystem::path(ANATOMESH_SOURCE_DIR) / ".." / "shared" / "data";
  }
  const auto path = root / relative;
  return std::filesystem::exists(path) ? path : std::filesystem::path();
}

SurfaceMesh make_tetrahedron() {
  std::vector<Vector3> points{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::vector<TriangleVertices> triangles{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return SurfaceMesh::from_triangles(points, triangles, {}, "tetrahedron");
}

SurfaceMesh make_cube(double edge) {
  std::vector<Vector3> points;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) points.push_back({i * edge, j * edge, k * edge});
  // Vertex (i,j,k) is i + 2j + 4k; each face is two outward counter-clockwise triangles.
  std::vector<TriangleVertices> triangles{
      {0, 2, 3}, {0, 3, 1},  // z = 0, normal -z
      {4, 5, 7}, {4, 7, 6},  // z = 1
      {0, 1, 5}, {0, 5, 4},  // y = 0
      {2, 6, 7}, {2, 7, 3},  // y = 1
      {0, 4, 6}, {0, 6, 2},  // x = 0
      {1, 3, 7}, {1, 7, 5},  // x = 1
  };
  std::vector<std::int32_t> labels{1, 1, 2, 2, 3, 3, 3, 3, 3, 3, 3, 3};
  return SurfaceMesh::from_triangles(points, triangles, labels, "cube");
}

SurfaceMesh make_icosphere(int subdivisions, double radius) {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vector3> points{{-1, phi, 0}, {1, phi, 0}, {-1, -phi, 0}, {1, -phi, 0}, {0, -1, phi}, {0, 1, phi},
                              {0, -1, -phi}, {0, 1, -phi}, {phi, 0, -1}, {phi, 0, 1}, {-phi, 0, -1}, {-phi, 0, 1}};
  std::vector<TriangleVertices> triangles{{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                          {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                          {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                          {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& p : points) p = normalized(p);
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
    auto middle = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto found = midpoint.find(key);
      if (found != midpoint.end()) return found->second;
      points.push_back(normalized(points[a] + points[b]));
      const auto index = static_cast<std::uint32_t>(points.size() - 1);
      midpoint.emplace(key, index);
      return index;
    };
    std::vector<TriangleVertices> finer;
    for (const auto& t : triangles) {
      const std::uint32_t ab = middle(t[0], t[1]), bc = middle(t[1], t[2]), ca = middle(t[2], t[0]);
      finer.push_back({t[0], ab, ca});
      finer.push_back({t[1], bc, ab});
      finer.push_back({t[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    triangles = std::move(finer);
  }
  for (auto& p : points) p *= radius;
  return SurfaceMesh::from_triangles(points, triangles, {}, "icosphere");
}

SurfaceMesh make_torus(int major_segments, int minor_segments, double major_radius, double minor_radius) {
  std::vector<Vector3> points;
  const double two_pi = 2.0 * std::acos(-1.0);
  for (int i = 0; i < major_segments; ++i) {
    const double u = two_pi * i / major_segments;
    for (int j = 0; j < minor_segments; ++j) {
      const double w = two_pi * j / minor_segments;
      const double ring = major_radius + minor_radius * std::cos(w);
      points.push_back({ring * std::cos(u), ring * std::sin(u), minor_radius * std::sin(w)});
    }
  }
  auto index = [&](int i, int j) {
    return static_cast<std::uint32_t>(((i + major_segments) % major_segments) * minor_segments +
                                      (j + minor_segments) % minor_segments);
  };
  std::vector<TriangleVertices> triangles;
  for (int i = 0; i < major_segments; ++i) {
    for (int j = 0; j < minor_segments; ++j) {
      triangles.push_back({index(i, j), index(i + 1, j), index(i + 1, j + 1)});
      triangles.push_back({index(i, j), index(i + 1, j + 1), index(i, j + 1)});
    }
  }
  return SurfaceMesh::from_triangles(points, triangles, {}, "torus");
}

SurfaceMesh make_grid(int cells_x, int cells_y, double cell) {
  std::vector<Vector3> points;
  for (int j = 0; j <= cells_y; ++j)
    for (int i = 0; i <= cells_x; ++i) points.push_back({i * cell, j * cell, 0.0});
  auto index = [&](int i, int j) { return static_cast<std::uint32_t>(j * (cells_x + 1) + i); };
  std::vector<TriangleVertices> triangles;
  std::vector<std::int32_t> labels;
  for (int j = 0; j < cells_y; ++j) {
    for (int i = 0; i < cells_x; ++i) {
      triangles.push_back({index(i, j), index(i + 1, j), index(i + 1, j + 1)});
      triangles.push_back({index(i, j), index(i + 1, j + 1), index(i, j + 1)});
      labels.push_back(i < cells_x / 2 ? 1 : 2);
      labels.push_back(i < cells_x / 2 ? 1 : 2);
    }
  }
  return SurfaceMesh::from_triangles(points, triangles, labels, "grid");
}

std::vector<SurfaceMesh> mesh_corpus() {
  std::vector<SurfaceMesh> corpus;
  corpus.push_back(make_tetrahedron());
  corpus.push_back(make_cube());
  corpus.push_back(make_icosphere(0));
  corpus.push_back(make_icosphere(2, 3.0));
  corpus.push_back(make_torus(12, 8, 2.0, 0.6));
  corpus.push_back(make_grid(1, 1));
  corpus.push_back(make_grid(5, 4, 0.5));
  return corpus;
}

void write_float_meta_image(const std::filesystem::path& folder, const std::string& name, std::array<std::size_t, 3> size,
                            const std::function<float(std::size_t, std::size_t, std::size_t)>& value) {
  std::string voxels;
  voxels.reserve(4 * size[0] * size[1] * size[2]);
  for (std::size_t k = 0; k < size[2]; ++k)
    for (std::size_t j = 0; j < size[1]; ++j)
      for (std::size_t i = 0; i < size[0]; ++i) {
        const float voxel = value(i, j, k);
        voxels.append(reinterpret_cast<const char*>(&voxel), sizeof voxel);
      }
  write_text_file(folder / (name + ".raw"), voxels);
  write_text_file(folder / (name + ".mhd"), "ObjectType = Image\nNDims = 3\nDimSize = " + std::to_string(size[0]) + " " +
                                             std::to_string(size[1]) + " " + std::to_string(size[2]) +
                                             "\nElementType = MET_FLOAT\nBinaryDataByteOrderMSB = False\nElementDataFile = " + name + ".raw\n");
}

void write_cube_image_with_three_nans(const std::filesystem::path& folder, const std::string& name) {
  write_float_meta_image(folder, name, {8, 8, 8}, [](std::size_t i, std::size_t j, std::size_t k) {
    if (k == 0 && j == 0 && i < 3) return std::numeric_limits<float>::quiet_NaN();
    return (i > 1 && i < 6 && j > 1 && j < 6 && k > 1 && k < 6) ? 1.0f : 0.0f;
  });
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream stream(path, std::ios::binary);
  stream << text;
  if (!stream) throw std::runtime_error("could not write " + path.string());
}

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream text;
  text << stream.rdbuf();
  return text.str();
}

}  // namespace anatomesh::testing
