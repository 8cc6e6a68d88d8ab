// Slice stacks and slice-contour files as case inputs: what they are, their files, and the
// volume (with what is inside it) that the surface stage extracts from.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "anatomesh/contours/contours.h"
#include "anatomesh/core/image.h"
#include "anatomesh/extraction/extract_surface.h"
#include "anatomesh/image_io/slice_stack.h"
#include "anatomesh/pipeline/config.h"

namespace anatomesh::pipeline {

enum class SliceInputKind { kNone, kSlices, kContours };

// input_kind "slices" / "contours" say so; "auto" picks contours for .contours files and slices
// for a file pattern (a name with %, * or ?) or a folder of 2D image or raw files (a folder of
// DICOM files stays an image, as before). Anything else: kNone (the image/surface readers).
SliceInputKind slice_input_kind(const std::string& input_kind, const std::filesystem::path& input);

// Options from the slices.* and contours.* keys. Throws Error naming the key when a list has
// the wrong length.
SliceStackOptions slice_stack_options(const CaseConfig& config);
ContourSurfaceOptions contour_surface_options(const CaseConfig& config);

// The files the input consists of, for the report's hashes (every slice of a stack).
std::vector<std::filesystem::path> slice_input_files(const CaseConfig& config, SliceInputKind kind,
                                                     const std::filesystem::path& input);

struct SliceInput {
  Image image;                // what the surface stage extracts from
  ExtractionOptions inside;   // what is inside `image`
  nlohmann::json report;      // slices / contours read, interpolation done
};

// Slices: the stack (read_slice_stack, or read_image for a NRRD header or DICOM folder), its
// inside from surface.labels / surface.threshold, and, for thick slices, the shape-based
// interpolation of slices.interpolation. Contours: the stack's signed distance field, inside
// below 0. surface.largest_component is kept in both.
SliceInput read_slice_input(const CaseConfig& config, SliceInputKind kind, const std::filesystem::path& input, const Logger& logger);

}  // namespace anatomesh::pipeline
