// Slice stacks and slice contours as case inputs: the mapping from config keys to the slice readers, interpolation and the contour field.
#include "anatomesh/pipeline/slice_input.h"

#include <algorithm>

#include "anatomesh/contours/slice_interpolation.h"
#include "anatomesh/core/error.h"
#include "anatomesh/image_io/image_io.h"
#include "anatomesh/pipeline/runner.h"

namespace anatomesh::pipeline {

SliceInputKind slice_input_kind(const std::string& input_kind, const std::filesystem::path& input) {
  if (input_kind == "slices") return SliceInputKind::kSlices;
  if (input_kind == "contours") return SliceInputKind::kContours;
  if (input_kind != "auto") return SliceInputKind::kNone;
  std::string extension = input.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".contours") return SliceInputKind::kContours;
  return looks_like_slice_stack(input) ? SliceInputKind::kSlices : SliceInputKind::kNone;
}

SliceStackOptions slice_stack_options(const CaseConfig& config) {
  SliceStackOptions options;
  if (config.has_value("slices.pattern")) options.pattern = config.get_string("slices.pattern");
  if (config.has_value("slices.first_index")) options.first_index = config.get_integer("slices.first_index");
  if (config.has_value("slices.last_index")) options.last_index = config.get_integer("slices.last_index");
  if (config.has_value("slices.pixel_spacing")) {
    const auto spacing = config.get_real_list("slices.pixel_spacing");
    if (spacing.size() != 2) {
      throw Error("slices.pixel_spacing: expected two values (along i and j, mm), got " + std::to_string(spacing.size()));
    }
    options.pixel_spacing = std::array<double, 2>{spacing[0], spacing[1]};
  }
  options.slice_spacing = config.get_real("slices.slice_spacing");
  if (config.has_value("slices.raw_size")) {
    const auto size = config.get_integer_list("slices.raw_size");
    if (size.size() != 2) throw Error("slices.raw_size: expected two values (width height, pixels), got " + std::to_string(size.size()));
    options.raw_size = std::array<std::size_t, 2>{static_cast<std::size_t>(size[0]), static_cast<std::size_t>(size[1])};
  }
  options.raw_pixel_type = config.get_string("slices.raw_pixel_type");
  options.raw_endianness = config.get_string("slices.raw_endianness") == "big" ? RawEndianness::kBig : RawEndianness::kLittle;
  options.raw_header_bytes = static_cast<std::size_t>(config.get_integer("slices.raw_header_bytes"));
  return options;
}

ContourSurfaceOptions contour_surface_options(const CaseConfig& config) {
  ContourSurfaceOptions options;
  options.pixel_size_mm = config.get_real("contours.pixel_size");
  options.z_step_mm = config.get_real("contours.z_step");
  return options;
}

std::vector<std::filesystem::path> slice_input_files(const CaseConfig& config, SliceInputKind kind, const std::filesystem::path& input) {
  if (kind == SliceInputKind::kContours) return {input};
  return slice_stack_files(input, slice_stack_options(config));
}

SliceInput read_slice_input(const CaseConfig& config, SliceInputKind kind, const std::filesystem::path& input, const Logger& logger) {
  SliceInput result;
  if (kind == SliceInputKind::kContours) {
    const ContourStack stack = read_contours(input);
    ContourSurfaceReport field;
    result.image = contour_distance_field(stack, contour_surface_options(config), &field);
    result.inside = distance_field_inside();
    // Contours narrower than the pixel leave no voxel inside: say which key helps (the extraction
    // reported only that no voxel was below its threshold).
    if (std::none_of(result.image.values.begin(), result.image.values.end(), [](float value) { return value < 0.0f; })) {
      throw Error(input.string() + ": no pixel of the " + std::to_string(field.pixel_size_mm) +
                  " mm grid falls inside a contour (the contours are narrow for it, or far apart from each other); give a "
                  "smaller contours.pixel_size");
    }
    result.inside.largest_component = config.get_bool("surface.largest_component");
    result.report = {{"slices", field.slice_count},
                     {"contours", field.contour_count},
                     {"points", field.point_count},
                     {"contours_per_slice", {field.min_contours_per_slice, field.max_contours_per_slice}},
                     {"pixel_size_mm", field.pixel_size_mm},
                     {"z_step_mm", field.z_step_mm},
                     {"field_size", field.field_size}};
    return result;
  }
  const Image stack = read_slice_stack(input, slice_stack_options(config));
  const ExtractionOptions inside = extraction_options(config, stack, logger);
  result.report = {{"slices", stack.size[2]},
                   {"slice_size", {stack.size[0], stack.size[1]}},
                   {"spacing_mm", {stack.spacing.x, stack.spacing.y, stack.spacing.z}}};
  if (config.get_string("slices.interpolation") == "none") {
    result.image = stack;
    result.inside = inside;
    result.report["interpolated"] = false;
    return result;
  }
  InterpolatedSlices interpolated =
      interpolate_thick_slices(stack, inside, {.max_anisotropy = config.get_real("slices.max_anisotropy")});
  result.report["interpolated"] = interpolated.interpolated;
  result.report["samples_per_slice_gap"] = interpolated.substeps;
  result.image = std::move(interpolated.image);
  result.inside = std::move(interpolated.inside);
  return result;
}

}  // namespace anatomesh::pipeline
