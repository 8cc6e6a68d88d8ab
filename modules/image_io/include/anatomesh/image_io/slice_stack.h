// Reading a stack of parallel 2D slices (PNG, TIFF, JPEG, BMP through ITK, or headerless raw
// files) named by a folder, a printf pattern or a glob pattern, into one anatomesh::Image.
//
// The slices are stacked along the image's third index axis k in the order of their index (a
// printf pattern) or of their file names (a folder or a glob, sorted naturally so that "s2"
// comes before "s10"). A detached NRRD header naming many data files, and a DICOM series
// folder of single-frame slices, are volumes read_image() already reads; read_slice_stack()
// hands them to it.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "anatomesh/core/image.h"

namespace anatomesh {

enum class RawEndianness { kLittle, kBig };

struct SliceStackOptions {
  // File-name pattern inside the folder `path` names, when `path` is a folder: a printf
  // pattern with one integer conversion ("slice%03d.png") or a glob with * and ? ("*.tif").
  // Empty: every slice file of the folder (by the extensions below, or .raw with raw_size).
  // When `path` itself contains '%' or '*'/'?' in its file name, that is the pattern.
  std::string pattern;
  // Index range of a printf pattern (inclusive). Not given: first_index from 0 or 1, whichever
  // exists, and last_index the last consecutive index that exists. Given: every index in the
  // range must exist (a missing slice is an Error naming its file). For a glob or a folder the
  // range selects positions 0.. in the sorted list.
  std::optional<long> first_index;
  std::optional<long> last_index;
  // In-plane pixel size along i and j, mm, > 0. Not given: what the files say (PNG pHYs,
  // TIFF resolution), 1 mm when they say nothing. Raw slices need it or default to 1 mm.
  std::optional<std::array<double, 2>> pixel_spacing;
  // Distance between the centres of adjacent slices, mm, > 0 (the slice thickness when the
  // slices are contiguous). 2D files carry no such value: default 1 mm.
  double slice_spacing = 1.0;
  // Raw slices (headerless files): width and height in pixels, both > 0; required for .raw
  // files and for any file that is not an image format ITK recognises.
  std::optional<std::array<std::size_t, 2>> raw_size;
  // "uint8", "int8", "uint16", "int16", "uint32", "int32", "float" or "double".
  std::string raw_pixel_type = "uint16";
  RawEndianness raw_endianness = RawEndianness::kLittle;
  // Bytes to skip at the start of every raw file (a fixed-size header), >= 0.
  std::size_t raw_header_bytes = 0;
};

// The files of the stack, in stacking order, as read_slice_stack() would read them; for a
// NRRD header or a DICOM folder, just that path. Throws the same errors as read_slice_stack()
// for an empty folder, an unmatched pattern or a missing slice file.
std::vector<std::filesystem::path> slice_stack_files(const std::filesystem::path& path, const SliceStackOptions& options);

// Reads the stack into a volume with spacing (pixel_spacing, slice_spacing), origin 0 and the
// identity direction (row j of a slice goes to +y; slices are stacked to +z). Colour files are
// converted to grey by their luminance. Throws Error naming the file when: the folder is
// missing or holds no slice file, the pattern matches nothing, a slice of the range is missing,
// a slice has a different size from the first one (both sizes named), a raw file's size is not
// raw_header_bytes + width * height * pixel bytes, a file is not readable, fewer than two
// slices are found, or an option is out of range.
Image read_slice_stack(const std::filesystem::path& path, const SliceStackOptions& options);

// Writes every k slice of `image` as one 2D file named by the printf pattern `pattern` (index
// from `first_index`), in a format chosen by its extension: .png (pixel_type uint8 or uint16),
// .tif/.tiff (uint8, uint16 or float). In-plane spacing is stored where the format allows;
// the slice spacing is not (give it when reading back). Values are rounded and range-checked
// as by write_image.
void write_slice_stack(const Image& image, const std::filesystem::path& pattern, const std::string& pixel_type = "uint16",
                       long first_index = 1);

// True when `path` looks like a slice stack for automatic input detection: a pattern
// (contains '%', '*' or '?' in its file name) or a folder holding 2D image or raw files
// rather than DICOM files.
bool looks_like_slice_stack(const std::filesystem::path& path);

}  // namespace anatomesh
