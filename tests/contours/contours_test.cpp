// Contour stacks joined into surfaces: branching, holes, caps, file formats and bad inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include "anatomesh/contours/contours.h"
#include "anatomesh/verification/surface_check.h"
#include "test_support.h"

namespace anatomesh {
namespace {

using testing::expect_error;
using testing::TemporaryDirectory;

Contour circle(double cx, double cy, double radius, int points = 48, bool clockwise = false) {
  Contour contour;
  for (int n = 0; n < points; ++n) {
    const double angle = (clockwise ? -1.0 : 1.0) * 2.0 * std::numbers::pi * n / points;
    contour.points.push_back({cx + radius * std::cos(angle), cy + radius * std::sin(angle)});
  }
  contour.where = "circle";
  return contour;
}

// A closed, manifold, outward surface of the given genus: the promise of contours_to_surface.
void expect_closed_manifold_outward(const SurfaceMesh& mesh, int genus, std::size_t components = 1) {
  const SurfaceCheckReport check = check_surface(mesh);
  EXPECT_TRUE(check.closed) << check.boundary_edge_count << " boundary edges";
  EXPECT_TRUE(check.manifold);
  EXPECT_TRUE(check.outward);
  EXPECT_EQ(check.degenerate_triangle_count, 0u);
  EXPECT_EQ(check.component_count, components);
  EXPECT_EQ(check.genus, genus);
}

// One circle of radius 6 below z = 10 that splits into two circles of radius 4 above: a pair of
// trousers, capped at both ends (a genus-0 surface).
ContourStack trousers() {
  ContourStack stack;
  for (int s = 0; s <= 20; ++s) {
    ContourSlice slice;
    slice.z = 1.0 * s;
    slice.where = "slice " + std::to_string(s);
    if (s < 10) {
      slice.contours.push_back(circle(0.0, 0.0, 6.0));
    } else {
      slice.contours.push_back(circle(-5.0, 0.0, 4.0));
      slice.contours.push_back(circle(5.0, 0.0, 4.0, 40, /*clockwise=*/true));  // orientation is irrelevant
    }
    stack.slices.push_back(slice);
  }
  validate_contours(stack);
  return stack;
}

TEST(ContoursToSurface, BranchingStackGivesOneClosedGenusZeroSurface) {
  ContourSurfaceReport report;
  const SurfaceMesh mesh = contours_to_surface(trousers(), {.pixel_size_mm = 0.25}, &report);
  expect_closed_manifold_outward(mesh, 0);
  EXPECT_EQ(report.min_contours_per_slice, 1u);
  EXPECT_EQ(report.max_contours_per_slice, 2u);
  // Both legs reach the top: the surface spans z in [0, 20] within half a z step, x in [-9, 9].
  const auto box = mesh.bounding_box();
  EXPECT_NEAR(box[0].z, 0.0, 0.5 * report.z_step_mm + 1e-9);
  EXPECT_NEAR(box[1].z, 20.0, 0.5 * report.z_step_mm + 1e-9);
  EXPECT_NEAR(box[0].x, -9.0, 0.3);
  EXPECT_NEAR(box[1].x, 9.0, 0.3);
  // Two separate legs at the top: the plane x = 0 crosses no triangle above the saddle.
  std::size_t crossing_above = 0;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    const auto tri = mesh.triangle(TriangleId(t));
    double low = 1e9, high = -1e9, z = 0.0;
    for (const auto v : tri) {
      low = std::min(low, mesh.position(VertexId(v)).x);
      high = std::max(high, mesh.position(VertexId(v)).x);
      z = std::max(z, mesh.position(VertexId(v)).z);
    }
    if (z > 15.0 && low < 0.0 && high > 0.0) ++crossing_above;
  }
  EXPECT_EQ(crossing_above, 0u);
  // Volume between a cylinder stack of r = 6 below and two of r = 4 above (interpolation only
  // moves the saddle region, about one slice gap): 36 pi 10 + 2 16 pi 10 = 2136 mm^3.
  const double expected = std::numbers::pi * (36.0 * 10.0 + 2.0 * 16.0 * 10.0);
  EXPECT_NEAR(check_surface(mesh).enclosed_volume_mm3, expected, 0.05 * expected);
}

TEST(ContoursToSurface, AnnulusStackGivesGenusOne) {
  ContourStack stack;
  for (int s = 0; s < 8; ++s) {
    ContourSlice slice;
    slice.z = 2.0 * s;  // thick slices: 2 mm apart, 0.3 mm pixels
    slice.contours = {circle(0.0, 0.0, 10.0, 64), circle(0.0, 0.0, 5.0, 48)};
    stack.slices.push_back(slice);
  }
  validate_contours(stack);
  ContourSurfaceReport report;
  const SurfaceMesh mesh = contours_to_surface(stack, {.pixel_size_mm = 0.3}, &report);
  expect_closed_manifold_outward(mesh, 1);
  const double expected = std::numbers::pi * (100.0 - 25.0) * 14.0;
  EXPECT_NEAR(check_surface(mesh).enclosed_volume_mm3, expected, 0.03 * expected);
}

TEST(ContoursToSurface, TwoSeparateObjectsStayTwoComponents) {
  ContourStack stack;
  for (int s = 0; s < 5; ++s) {
    ContourSlice slice;
    slice.z = 1.0 * s;
    slice.contours = {circle(-10.0, 0.0, 3.0), circle(10.0, 0.0, 3.0)};
    stack.slices.push_back(slice);
  }
  validate_contours(stack);
  expect_closed_manifold_outward(contours_to_surface(stack, {.pixel_size_mm = 0.25}), 0, 2);
}

TEST(ContoursToSurface, ThickSlicesOfASphereFollowTheSphereNotTheSlices) {
  // A sphere of radius 10 cut by slices 2.5 mm apart. Shape-based interpolation makes each
  // gap a ruled band between two circles, so vertices stay within the chord deviation of the
  // sphere, far below the 2.5 mm ledges of stacked slabs.
  ContourStack stack;
  for (int s = -3; s <= 3; ++s) {
    const double z = 2.5 * s;
    ContourSlice slice;
    slice.z = z;
    slice.contours = {circle(0.0, 0.0, std::sqrt(100.0 - z * z), 96)};
    stack.slices.push_back(slice);
  }
  validate_contours(stack);
  const SurfaceMesh mesh = contours_to_surface(stack, {.pixel_size_mm = 0.2});
  expect_closed_manifold_outward(mesh, 0);
  double worst = 0.0;
  for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) {
    const Vector3 p = mesh.position(VertexId(v));
    if (std::abs(p.z) > 7.5) continue;  // the flat caps are not on the sphere
    worst = std::max(worst, std::abs(norm(p) - 10.0));
  }
  // Chord of a 2.5 mm gap on radius 10: deviation <= 2.5^2 / (8 * 10) ~ 0.08 mm, plus the
  // raster (0.2 mm pixels, linear interpolation): half a pixel.
  EXPECT_LT(worst, 0.25);
}

// ----- files ---------------------------------------------------------------------------------

TEST(ReadContours, TextFormatWithCommentsAndRepeatedEndPoint) {
  const TemporaryDirectory folder;
  std::ostringstream text;
  text << "# two squares, the second slice with a square hole\n";
  text << "slice 0\ncontour\n0 0\n10 0\n10 10\n0 10\n0 0   # repeated first point\n\n";
  text << "slice 5.5\ncontour\n0 0\n10 0\n10 10\n0 10\ncontour\n3 3\n7 3\n7 7\n3 7\n";
  testing::write_text_file(folder / "squares.contours", text.str());
  const ContourStack stack = read_contours(folder / "squares.contours");
  ASSERT_EQ(stack.slices.size(), 2u);
  EXPECT_EQ(stack.slices[0].contours[0].points.size(), 4u);
  EXPECT_EQ(stack.slices[1].contours.size(), 2u);
  EXPECT_DOUBLE_EQ(stack.slices[1].z, 5.5);
  EXPECT_NE(stack.slices[1].contours[1].where.find("squares.contours:16"), std::string::npos);
  const SurfaceMesh mesh = contours_to_surface(stack, {.pixel_size_mm = 0.1});
  const SurfaceCheckReport check = check_surface(mesh);
  EXPECT_TRUE(check.closed);
  EXPECT_TRUE(check.manifold);
  EXPECT_EQ(check.genus, 0);  // the hole exists only in the top slice: a dimple, not a tunnel
}

TEST(ReadContours, VtpPolylinesGroupedIntoSlicesByZ) {
  const TemporaryDirectory folder;
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  for (int s = 0; s < 4; ++s) {
    for (const double cx : {-6.0, 6.0}) {
      std::vector<vtkIdType> ids;
      for (int n = 0; n < 32; ++n) {
        const double angle = 2.0 * std::numbers::pi * n / 32;
        ids.push_back(points->InsertNextPoint(cx + 3.0 * std::cos(angle), 3.0 * std::sin(angle), 1.5 * s));
      }
      ids.push_back(ids.front());  // closed by repeating the first point id
      lines->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    }
  }
  vtkNew<vtkPolyData> polydata;
  polydata->SetPoints(points);
  polydata->SetLines(lines);
  vtkNew<vtkXMLPolyDataWriter> writer;
  const std::string path = (folder / "tubes.vtp").string();
  writer->SetFileName(path.c_str());
  writer->SetInputData(polydata);
  ASSERT_EQ(writer->Write(), 1);
  const ContourStack stack = read_contours(path);
  ASSERT_EQ(stack.slices.size(), 4u);
  for (const auto& slice : stack.slices) EXPECT_EQ(slice.contours.size(), 2u);
  EXPECT_EQ(stack.slices[0].contours[0].points.size(), 32u);
  expect_closed_manifold_outward(contours_to_surface(stack, {.pixel_size_mm = 0.2}), 0, 2);
}

TEST(ReadContours, VtpUnclosedOrTiltedPolylineIsRefused) {
  const TemporaryDirectory folder;
  const auto write = [&](const std::string& name, bool close, double tilt) {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> lines;
    for (int s = 0; s < 2; ++s) {
      std::vector<vtkIdType> ids;
      for (int n = 0; n < 16; ++n) {
        const double angle = 2.0 * std::numbers::pi * n / 16;
        ids.push_back(points->InsertNextPoint(std::cos(angle), std::sin(angle), s + tilt * std::cos(angle)));
      }
      if (close) ids.push_back(ids.front());
      lines->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    }
    vtkNew<vtkPolyData> polydata;
    polydata->SetPoints(points);
    polydata->SetLines(lines);
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetFileName((folder / name).string().c_str());
    writer->SetInputData(polydata);
    writer->Write();
    return folder / name;
  };
  expect_error([&] { read_contours(write("open.vtp", false, 0.0)); }, {"open.vtp", "polyline 1", "not closed"});
  expect_error([&] { read_contours(write("tilted.vtp", true, 0.1)); }, {"tilted.vtp", "polyline 1", "not in one plane"});
}

// ----- bad inputs: each names the file and line --------------------------------------------

TEST(ReadContours, SyntaxErrorsNameFileAndLine) {
  const std::string good_slice = "slice 1\ncontour\n0 0\n1 0\n0 1\n";
  expect_error([&] { parse_contour_text("slice 0\ncontour\n0 0\n1 zero\n0 1\n" + good_slice, "a.contours"); },
               {"a.contours:4", "expected a number", "zero"});
  expect_error([&] { parse_contour_text("slice 0\ncontour\n0 0 0\n" + good_slice, "b.contours"); },
               {"b.contours:3", "two numbers"});
  expect_error([&] { parse_contour_text("contour\n0 0\n" + good_slice, "c.contours"); }, {"c.contours:1", "before any 'slice"});
  expect_error([&] { parse_contour_text("slice 0\n0 0\n" + good_slice, "d.contours"); }, {"d.contours:2", "before any 'contour'"});
  expect_error([&] { parse_contour_text("slice 0\npolygon\n" + good_slice, "e.contours"); }, {"e.contours:2", "unknown keyword 'polygon'"});
  expect_error([&] { parse_contour_text("slice\n" + good_slice, "f.contours"); }, {"f.contours:1", "slice Z"});
  expect_error([&] { parse_contour_text("", "g.contours"); }, {"g.contours", "no 'slice'"});
}

TEST(ReadContours, DegenerateContoursAreRefused) {
  const std::string good_slice = "slice 1\ncontour\n0 0\n1 0\n0 1\n";
  expect_error([&] { parse_contour_text("slice 0\ncontour\n0 0\n1 1\n0 0\n" + good_slice, "two.contours"); },
               {"two.contours:2", "2 distinct point(s)", "at least 3"});
  expect_error([&] { parse_contour_text("slice 0\ncontour\n0 0\n1 1\n2 2\n" + good_slice, "line.contours"); },
               {"line.contours:2", "encloses no area"});
  expect_error([&] { parse_contour_text("slice 0\ncontour\n0 0\n2 2\n2 0\n0 3\n" + good_slice, "bow.contours"); },
               {"bow.contours:2", "crosses itself"});
  // A symmetric figure eight: its lobes cancel to no signed area, which was reported as collinear.
  expect_error([&] { parse_contour_text("slice 0\ncontour\n0 0\n5 5\n5 0\n0 5\n" + good_slice, "eight.contours"); },
               {"eight.contours:2", "crosses itself"});
  expect_error([&] { parse_contour_text("slice 0\ncontour\n0 0\n2 0\n0 2\ncontour\n1 -1\n3 -1\n1 1\n" + good_slice, "cross.contours"); },
               {"cross.contours", "crosses the contour"});
  expect_error([&] { parse_contour_text("slice 0\n" + good_slice, "empty.contours"); }, {"empty.contours:1", "has no contour"});
  expect_error([&] { parse_contour_text(good_slice, "one.contours"); }, {"one.contours:1", "at least two slices"});
  expect_error([&] { parse_contour_text(good_slice + good_slice, "twice.contours"); }, {"twice.contours:6", "second slice at z"});
  expect_error([&] { read_contours("/nonexistent/x.contours"); }, {"/nonexistent/x.contours", "not found"});
}

}  // namespace
}  // namespace anatomesh
