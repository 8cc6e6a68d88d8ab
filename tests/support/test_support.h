// Shared helpers for the tests: small meshes written inline, temporary folders, real-data lookup.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include "anatomesh/core/error.h"
#include "anatomesh/core/surface_mesh.h"

namespace anatomesh::testing {

// A fresh, empty folder under the system temp directory, removed when the object dies.
class TemporaryDirectory {
 public:
  TemporaryDirectory();
  ~TemporaryDirectory();
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// A command line run in `directory` through the shell, its stdout and stderr together.
struct CommandResult {
  int exit_code = -1;
  std::string output;
};
CommandResult run_in_directory(const std::string& program, const std::string& arguments, const std::filesystem::path& directory);

// ../shared/data/<relative>, or an empty path when that file is absent (then GTEST_SKIP).
std::filesystem::path shared_data(const std::string& relative);

// Closed, outward-oriented test surfaces.
SurfaceMesh make_tetrahedron();
SurfaceMesh make_cube(double edge = 1.0);                       // 12 triangles
SurfaceMesh make_icosphere(int subdivisions, double radius = 1.0);
SurfaceMesh make_torus(int major_segments, int minor_segments, double major_radius, double minor_radius);
// Open surfaces.
SurfaceMesh make_grid(int cells_x, int cells_y, double cell = 1.0);  // flat square in z = 0
// A corpus for mutation tests: every mesh above in a few sizes.
std::vector<SurfaceMesh> mesh_corpus();

// The message of the anatomesh::Error that f throws, or "" when it throws none.
template <class Function>
std::string error_message(Function&& f) {
  try {
    f();
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

// Runs f and expects an anatomesh::Error whose message contains every one of `parts`.
template <class Function>
void expect_error(Function&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "no Error thrown";
  } catch (const Error& error) {
    const std::string message = error.what();
    for (const std::string& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos) << "message '" << message << "' lacks '" << part << "'";
    }
  }
}

void write_text_file(const std::filesystem::path& path, const std::string& text);
std::string read_text_file(const std::filesystem::path& path);

// folder/NAME.mhd + NAME.raw: a float image of the given size (spacing 1 mm, origin 0) whose voxel
// (i, j, k) holds value(i, j, k).
void write_float_meta_image(const std::filesystem::path& folder, const std::string& name, std::array<std::size_t, 3> size,
                            const std::function<float(std::size_t, std::size_t, std::size_t)>& value);

// folder/NAME.mhd + NAME.raw: an 8x8x8 float image, 1 inside a centred 4x4x4 cube and 0 around,
// but its first three voxels NaN (voxels that are not numbers, as a masked map has).
void write_cube_image_with_three_nans(const std::filesystem::path& folder, const std::string& name);

}  // namespace anatomesh::testing
