// Slice contours: closed polylines in parallel planes z = const, read from a text or VTP file,
// and joined between adjacent slices into one closed, manifold, outward surface.
//
// Joining follows shape-based interpolation (Raya and Udupa, "Shape-based interpolation of
// multidimensional objects", IEEE TMI 9(1), 1990; Herman, Zheng and Bucholtz, IEEE CG&A 1992):
// each slice's contours become a signed distance field on a raster (negative inside, inside by
// the even-odd rule, so a contour inside another is a hole), the fields are interpolated
// linearly between adjacent slices, the ends are capped by the distance beyond the first and
// last slice, and the zero level set is extracted by extract_surface (flying edges). Because
// the surface is a level set, a contour count that changes between slices (branching, METHOD.md
// §0) needs no correspondence between contours: one contour splitting into two is a saddle of
// the interpolated field.
//
// Text format (".contours" or ".txt"; '#' starts a comment, blank lines are ignored):
//
//     slice 0.0          # a plane z = 0.0 mm; its contours follow
//     contour            # a closed polyline: one "x y" line (mm) per point, at least 3;
//     0 0                #   the last point joins the first (repeating the first point at the
//     10 0               #   end is allowed and dropped)
//     10 10
//     contour            # another contour of the same slice (a second object, or a hole
//     ...                #   when it lies inside the first)
//     slice 2.5
//     ...
//
// VTP (".vtp"): every line or polygon cell is a contour; a line must be closed (its last point
// repeats its first, as an id or within 1e-6 of the bounding-box diagonal), and all its points
// must share one z, which names its slice.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "anatomesh/core/image.h"
#include "anatomesh/core/logger.h"
#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/extraction/extract_surface.h"

namespace anatomesh {

struct ContourPoint {
  double x = 0.0;  // mm
  double y = 0.0;  // mm
};

struct Contour {
  std::vector<ContourPoint> points;  // closed: the last point joins the first; no repeated end point
  std::string where;                 // "file:line" or "file: polyline 3", for messages
};

struct ContourSlice {
  double z = 0.0;  // mm
  std::vector<Contour> contours;
  std::string where;
};

struct ContourStack {
  std::vector<ContourSlice> slices;  // by increasing z after reading
};

// Reads by extension: .vtp as VTK polylines, anything else as the text format. Throws Error
// naming file:line (text) or the polyline (VTP) for syntax errors, a point outside a contour, a
// contour before any slice, an unclosed polyline, a polyline not in a plane z = const, and
// every failure of validate_contours().
ContourStack read_contours(const std::filesystem::path& path);
// The text format from memory; `name` is used in messages.
ContourStack parse_contour_text(const std::string& text, const std::string& name);

// Sorts the slices by z and checks that the stack can be joined: at least two slices, no two
// slices at the same z, every slice with a contour, every contour with at least 3 distinct
// points, a non-zero enclosed area, no contour crossing itself or another contour of its
// slice. Consecutive repeated points are dropped first. Throws Error naming the contour.
void validate_contours(ContourStack& stack);

struct ContourSurfaceOptions {
  // Raster pixel size in each slice, mm, >= 0. 0: automatic, 1/128 of the larger extent of the
  // contours in x and y, made finer (to at most 1/512) when a contour is narrower than 4 pixels.
  double pixel_size_mm = 0.0;
  // Sample spacing between slices along z, mm, >= 0. 0: the pixel size, so the field the
  // iso-surface is taken from has near-cubic voxels whatever the slice spacing.
  double z_step_mm = 0.0;
  // Label of every triangle of the result.
  std::int32_t label = 1;
};

struct ContourSurfaceReport {
  std::size_t slice_count = 0;
  std::size_t contour_count = 0;
  std::size_t point_count = 0;
  std::size_t max_contours_per_slice = 0;
  std::size_t min_contours_per_slice = 0;
  double pixel_size_mm = 0.0;
  double z_step_mm = 0.0;
  std::array<std::size_t, 3> field_size{0, 0, 0};
  ExtractionReport extraction;
};

// The signed distance field of the stack (mm, negative inside) sampled on a grid whose voxels
// are pixel_size x pixel_size x z_step, with identity direction, covering the contours with a
// margin of two pixels and the slices from half a z step below the first to half a z step
// above the last. Between slices the field is the linear interpolation of the two slices'
// fields; beyond the end slices it is max(end slice field, distance beyond the slice), which
// closes the object by flat caps within half a z step of the end slices. Throws Error when the
// grid would exceed 2^28 voxels (choose a coarser pixel_size_mm / z_step_mm).
Image contour_distance_field(const ContourStack& stack, const ContourSurfaceOptions& options,
                             ContourSurfaceReport* report = nullptr);

// contour_distance_field, then its zero level set by extract_surface: a closed, manifold,
// outward surface in the contours' coordinates. The stack must have passed validate_contours
// (read_contours does it).
SurfaceMesh contours_to_surface(const ContourStack& stack, const ContourSurfaceOptions& options,
                                ContourSurfaceReport* report = nullptr, const Logger& logger = null_logger());

// The extraction options that pick the inside of contour_distance_field's image (below 0).
ExtractionOptions distance_field_inside();

}  // namespace anatomesh
