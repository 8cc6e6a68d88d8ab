// Helpers shared by the image_io translation units: pixel conversion, atomic writes, the legacy VTK and DICOM paths.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "anatomesh/core/error.h"
#include "anatomesh/core/image.h"

namespace anatomesh::image_io_detail {

// A value of type Value stored at `bytes`, its bytes reversed first when `swapped` (the file's byte
// order is not this machine's).
template <class Value>
Value load_value(const unsigned char* bytes, bool swapped) {
  unsigned char copy[sizeof(Value)];
  std::memcpy(copy, bytes, sizeof(Value));
  if (swapped) std::reverse(copy, copy + sizeof(Value));
  Value value;
  std::memcpy(&value, copy, sizeof(Value));
  return value;
}

enum class PixelType { kUint8, kInt16, kUint16, kFloat };

// Parses "uint8" | "int16" | "uint16" | "float"; the error names the file being written.
PixelType parse_pixel_type(const std::string& name, const std::filesystem::path& target);
const char* pixel_type_name(PixelType type);

// "i j k" of a linear voxel index, for messages.
std::string voxel_name(const Image& image, std::size_t linear_index);

// Rounds to the nearest integer and checks the range of T; floats pass through.
template <class T>
std::vector<T> convert_values(const Image& image, const std::filesystem::path& target) {
  std::vector<T> out(image.values.size());
  for (std::size_t n = 0; n < image.values.size(); ++n) {
    const float value = image.values[n];
    if constexpr (std::numeric_limits<T>::is_integer) {
      const double rounded = std::nearbyint(static_cast<double>(value));
      if (!(rounded >= static_cast<double>(std::numeric_limits<T>::min()) &&
            rounded <= static_cast<double>(std::numeric_limits<T>::max()))) {
        throw Error(target.string() + ": voxel (" + voxel_name(image, n) + ") has value " + std::to_string(value) +
                    ", outside the range " + std::to_string(static_cast<long>(std::numeric_limits<T>::min())) + ".." +
                    std::to_string(static_cast<long>(std::numeric_limits<T>::max())) +
                    " of the requested pixel type; choose a wider pixel_type");
      }
      out[n] = static_cast<T>(rounded);
    } else {
      out[n] = static_cast<T>(value);
    }
  }
  return out;
}

// Lower-case extension, with ".nii.gz" recognised as one extension.
std::string image_extension(const std::filesystem::path& path);

// A fresh name beside `target` (same folder, so renaming it into place is atomic).
std::filesystem::path temporary_sibling(const std::filesystem::path& target);

// Calls write(path_inside_temporary_folder) with the target's file name inside a fresh folder
// beside `target`, then renames every file produced into target's folder (the target itself
// last, so a header never appears before its data file) and removes the temporary folder.
void write_through_temporary_folder(const std::filesystem::path& target,
                                    const std::function<void(const std::filesystem::path&)>& write);

// NRRD headers that give "space" together with per-axis "spacings" (and no "space
// directions") are inconsistent by the NRRD specification, and ITK refuses them; classic
// datasets (VTK's headsq slice stack) are written that way. Returns the header text (plus any
// attached data) with the space fields dropped, so the spacings are used, and with every data
// file path made absolute so the text works from another folder; nullopt when the header is
// fine as it is or cannot be rewritten safely.
std::optional<std::string> repaired_nrrd(const std::filesystem::path& path);

// Legacy VTK structured points, read and written without ITK (see legacy_vtk.cpp).
Image read_legacy_vtk(const std::filesystem::path& path);
void write_legacy_vtk(const Image& image, const std::filesystem::path& path, PixelType pixel_type);

// DICOM series through GDCM (see dicom_series.cpp).
Image read_dicom_folder(const std::filesystem::path& folder);

// The voxels of a zlib-compressed MetaImage (.mhd + .zraw, or .mha with LOCAL data), inflated by
// us and checked to be complete; nullopt when the file is not compressed or not a case handled
// here (then ITK's voxels are used). Throws Error on incomplete or corrupt compressed data.
std::optional<std::vector<float>> read_compressed_meta_voxels(const std::filesystem::path& header_path, std::size_t voxel_count);

// Throws Error naming `name` when the single-file NIfTI (.nii or .nii.gz) at `path` holds less
// voxel data after its vox_offset than its dimensions and datatype ask for, its compressed
// stream is corrupt, or the numbers of its geometry are unusable (a non-finite sform or qform,
// a voxel size that is zero or not finite where no sform gives one, a non-finite scaling), or it
// is a NIfTI-2 file (which ITK 5.2 does not read). Made before ITK reads the header.
void check_nifti_file(const std::filesystem::path& path, const std::string& name);

// Throws Error naming `name` unless the PNG at `path` is whole: every chunk within the file with
// a matching CRC, IHDR first, image data and an IEND (libpng aborted the process on a cut file).
void check_png_structure(const std::filesystem::path& path, const std::string& name);

}  // namespace anatomesh::image_io_detail
