// extract_surface: pads the image, runs vtkFlyingEdges3D in index space, orients, labels and maps the result to physical space.
#include "anatomesh/extraction/extract_surface.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>
#include <string>

#include <vtkCellArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>

#include "anatomesh/core/disjoint_sets.h"
#include "anatomesh/core/error.h"
#include "anatomesh/core/timer.h"

namespace anatomesh {
namespace {

// Label values 0..65535 (every label map we meet) are counted in a table; others in a set.
constexpr std::size_t kTableSize = 65536;
// Listing every value of a grey image in an error message helps nobody.
constexpr std::size_t kMaxListedValues = 40;

std::string join(const std::vector<std::int32_t>& values) {
  std::string text;
  for (const std::int32_t value : values) text += (text.empty() ? "" : " ") + std::to_string(value);
  return text;
}

// The distinct values of an image, for "labels present" messages: integral values in the
// table range exactly, anything else up to kMaxListedValues.
class ValueCensus {
 public:
  ValueCensus() : counts_(kTableSize, 0) {}
  void add_table(std::size_t value) { ++counts_[value]; }
  void add_other(float value) {
    if (std::isnan(value)) return;  // would break the set's ordering; a NaN is never a label
    if (others_.size() < kMaxListedValues) others_.insert(value);
    else overflow_ = true;
  }
  std::string describe() const {
    std::string text;
    std::size_t listed = 0, total = others_.size();
    for (std::size_t v = 0; v < kTableSize; ++v) total += counts_[v] ? 1 : 0;
    std::set<double> values(others_.begin(), others_.end());
    for (std::size_t v = 0; v < kTableSize; ++v) {
      if (counts_[v]) values.insert(static_cast<double>(v));
    }
    for (const double value : values) {
      if (listed++ == kMaxListedValues) break;
      std::string number = std::to_string(value);
      number.erase(number.find_last_not_of('0') + 1);
      if (number.back() == '.') number.pop_back();
      text += (text.empty() ? "" : " ") + number;
    }
    if (total > kMaxListedValues || overflow_) text += " ... (" + std::string(overflow_ ? "over " : "") + std::to_string(total) + " distinct values)";
    return text;
  }

 private:
  std::vector<std::uint64_t> counts_;
  std::set<float> others_;
  bool overflow_ = false;
};

std::size_t padded_index(const std::array<std::size_t, 3>& padded, std::size_t i, std::size_t j, std::size_t k) {
  return i + padded[0] * (j + padded[1] * k);
}

// The 0/1 mask of the selected labels, padded by one voxel of 0 on every side.
struct Mask {
  std::vector<unsigned char> inside;
  std::vector<std::int32_t> labels_found;
};

Mask label_mask(const Image& image, const std::vector<std::int32_t>& requested, const std::array<std::size_t, 3>& padded,
                const Logger& logger) {
  std::vector<unsigned char> table(kTableSize, 0);
  std::vector<std::int32_t> other_labels;  // requested labels outside the table range
  for (const std::int32_t label : requested) {
    if (label >= 0 && static_cast<std::size_t>(label) < kTableSize) table[static_cast<std::size_t>(label)] = 1;
    else other_labels.push_back(label);
  }
  std::sort(other_labels.begin(), other_labels.end());

  Mask mask;
  mask.inside.assign(padded[0] * padded[1] * padded[2], 0);
  ValueCensus census;
  std::set<std::int32_t> found;
  std::vector<unsigned char> found_in_table(kTableSize, 0);
  const auto& size = image.size;
  for (std::size_t k = 0; k < size[2]; ++k) {
    for (std::size_t j = 0; j < size[1]; ++j) {
      const float* row = &image.values[image.linear_index(0, j, k)];
      unsigned char* out = &mask.inside[padded_index(padded, 1, j + 1, k + 1)];
      for (std::size_t i = 0; i < size[0]; ++i) {
        const float value = row[i];
        // Exact integer test: labels are stored exactly in float up to 2^24.
        if (value >= 0.0f && value < static_cast<float>(kTableSize) && value == std::floor(value)) {
          const auto index = static_cast<std::size_t>(value);
          census.add_table(index);
          out[i] = table[index];
          found_in_table[index] |= table[index];
          continue;
        }
        census.add_other(value);
        if (!other_labels.empty() && value == std::floor(value) && std::abs(value) < 2147483647.0f) {
          const auto label = static_cast<std::int32_t>(value);
          if (std::binary_search(other_labels.begin(), other_labels.end(), label)) {
            out[i] = 1;
            found.insert(label);
          }
        }
      }
    }
  }
  for (std::size_t v = 0; v < kTableSize; ++v) {
    if (found_in_table[v]) found.insert(static_cast<std::int32_t>(v));
  }
  mask.labels_found.assign(found.begin(), found.end());

  std::vector<std::int32_t> missing;
  for (const std::int32_t label : std::set<std::int32_t>(requested.begin(), requested.end())) {
    if (!found.count(label)) missing.push_back(label);
  }
  if (found.empty()) {
    throw Error(std::string(missing.size() == 1 ? "label " : "labels ") + join(missing) +
                " not found in image; labels present: " + census.describe());
  }
  if (!missing.empty()) {
    logger.warning((missing.size() == 1 ? "label " : "labels ") + join(missing) +
                   " not found in image; extracting " + join(mask.labels_found));
  }
  return mask;
}

// Grey-image mode: a padded field where inside is "value > iso" whatever the side, so the
// rest of the code has one convention. Values exactly at the threshold are outside (the
// test is strict) and are nudged a thousandth below the iso-value, because VTK counts a value
// equal to the iso-value as inside. NaN voxels are outside.
std::vector<float> threshold_field(const Image& image, double threshold, InsideSide side,
                                   const std::array<std::size_t, 3>& padded, double& iso) {
  const float sign = side == InsideSide::kAbove ? 1.0f : -1.0f;
  iso = side == InsideSide::kAbove ? threshold : -threshold;
  const float iso_float = static_cast<float>(iso);
  float low = std::numeric_limits<float>::max();
  float high = std::numeric_limits<float>::lowest();
  std::size_t inside_count = 0;
  std::vector<float> field(padded[0] * padded[1] * padded[2]);
  const auto& size = image.size;
  for (std::size_t k = 0; k < size[2]; ++k) {
    for (std::size_t j = 0; j < size[1]; ++j) {
      const float* row = &image.values[image.linear_index(0, j, k)];
      float* out = &field[padded_index(padded, 1, j + 1, k + 1)];
      for (std::size_t i = 0; i < size[0]; ++i) {
        float value = std::isnan(row[i]) ? std::numeric_limits<float>::lowest() : sign * row[i];
        low = std::min(low, row[i]);
        high = std::max(high, row[i]);
        if (static_cast<double>(value) > iso) {
          ++inside_count;
        } else if (static_cast<double>(value) == iso) {
          // One float step would leave the vertices of every edge through this voxel within
          // 1e-5 voxel of each other, and rounding then makes their tiny triangles cross; a
          // thousandth of the value keeps them a few thousandths of a voxel apart.
          value = static_cast<float>(iso - 1e-3 * (std::abs(iso) + 1.0));
        }
        out[i] = value;
      }
    }
  }
  if (inside_count == 0) {
    throw Error(std::string("no voxel is ") + (side == InsideSide::kAbove ? "above" : "below") + " the threshold " +
                std::to_string(threshold) + "; image values range " + std::to_string(low) + " .. " +
                std::to_string(high));
  }
  // Padding. A pad voxel facing an inside border voxel v gets the mirror value 2 iso - v, so
  // the cap vertex lands exactly half a voxel out, on the field-of-view face, as in label mode
  // (flat caps where vessels leave the box); every other pad voxel is well below everything.
  const float lowest = std::min(sign > 0.0f ? low : -high, iso_float);
  const float outside = lowest - std::max(1.0f, std::abs(lowest) * 1e-3f);
  const auto below_iso = [&](float value) {
    while (static_cast<double>(value) >= iso) value = std::nextafter(value, -std::numeric_limits<float>::infinity());
    return value;
  };
  for (std::size_t k = 0; k < padded[2]; ++k) {
    for (std::size_t j = 0; j < padded[1]; ++j) {
      for (std::size_t i = 0; i < padded[0]; ++i) {
        const std::array<std::size_t, 3> at{i, j, k};
        int boundary_axes = 0;
        std::array<std::size_t, 3> inward = at;
        for (std::size_t axis = 0; axis < 3; ++axis) {
          if (at[axis] == 0 || at[axis] + 1 == padded[axis]) {
            ++boundary_axes;
            inward[axis] = at[axis] == 0 ? 1 : padded[axis] - 2;
          }
        }
        if (boundary_axes == 0) {
          i = padded[0] - 2;  // jump to the far pad of this row
          continue;
        }
        float value = outside;
        if (boundary_axes == 1) {
          const float border = field[padded_index(padded, inward[0], inward[1], inward[2])];
          if (static_cast<double>(border) > iso) value = below_iso(static_cast<float>(2.0 * iso - border));
        }
        field[padded_index(padded, i, j, k)] = value;
      }
    }
  }
  return field;
}

// Runs flying edges on a padded field whose voxel (1,1,1) is image voxel (0,0,0); the VTK
// origin of -1 makes the output coordinates image index coordinates directly.
template <class ArrayType, class Value>
vtkSmartPointer<vtkPolyData> flying_edges(std::vector<Value>& field, const std::array<std::size_t, 3>& padded, double iso) {
  vtkNew<vtkImageData> volume;
  volume->SetDimensions(static_cast<int>(padded[0]), static_cast<int>(padded[1]), static_cast<int>(padded[2]));
  volume->SetOrigin(-1.0, -1.0, -1.0);
  volume->SetSpacing(1.0, 1.0, 1.0);
  vtkNew<ArrayType> scalars;
  // Borrow the buffer (save = 1: VTK must not free it); it outlives the filter run.
  scalars->SetArray(field.data(), static_cast<vtkIdType>(field.size()), 1);
  scalars->SetName("field");
  volume->GetPointData()->SetScalars(scalars);

  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputData(volume);
  contour->SetValue(0, iso);
  contour->ComputeNormalsOff();
  contour->ComputeGradientsOff();
  contour->ComputeScalarsOff();
  contour->InterpolateAttributesOff();
  contour->Update();
  vtkSmartPointer<vtkPolyData> output = contour->GetOutput();
  return output;
}

struct RawSurface {
  std::vector<Vector3> positions;  // index coordinates
  std::vector<TriangleVertices> triangles;
};

RawSurface from_vtk_polydata(vtkPolyData& polydata) {
  RawSurface surface;
  vtkPoints* points = polydata.GetPoints();
  const vtkIdType point_count = points ? points->GetNumberOfPoints() : 0;
  if (point_count >= static_cast<vtkIdType>(std::numeric_limits<std::uint32_t>::max())) {
    throw Error("extracted surface: " + std::to_string(point_count) + " vertices do not fit 32-bit indices");
  }
  surface.positions.resize(static_cast<std::size_t>(point_count));
  if (auto* floats = vtkFloatArray::SafeDownCast(points ? points->GetData() : nullptr)) {
    const float* xyz = floats->GetPointer(0);
    for (vtkIdType p = 0; p < point_count; ++p) {
      surface.positions[static_cast<std::size_t>(p)] = {xyz[3 * p], xyz[3 * p + 1], xyz[3 * p + 2]};
    }
  } else {
    for (vtkIdType p = 0; p < point_count; ++p) {
      double xyz[3];
      points->GetPoint(p, xyz);
      surface.positions[static_cast<std::size_t>(p)] = {xyz[0], xyz[1], xyz[2]};
    }
  }
  vtkCellArray* polys = polydata.GetPolys();
  const vtkIdType cell_count = polys ? polys->GetNumberOfCells() : 0;
  surface.triangles.resize(static_cast<std::size_t>(cell_count));
  const auto copy = [&](auto* offsets, auto* connectivity) {
    for (vtkIdType c = 0; c < cell_count; ++c) {
      const auto begin = offsets->GetValue(c);
      if (offsets->GetValue(c + 1) - begin != 3) throw Error("extracted surface: cell " + std::to_string(c) + " is not a triangle");
      surface.triangles[static_cast<std::size_t>(c)] = {static_cast<std::uint32_t>(connectivity->GetValue(begin)),
                                                        static_cast<std::uint32_t>(connectivity->GetValue(begin + 1)),
                                                        static_cast<std::uint32_t>(connectivity->GetValue(begin + 2))};
    }
  };
  if (cell_count > 0) {
    if (polys->IsStorage64Bit()) copy(polys->GetOffsetsArray64(), polys->GetConnectivityArray64());
    else copy(polys->GetOffsetsArray32(), polys->GetConnectivityArray32());
  }
  return surface;
}

double signed_volume_times_six(const std::vector<Vector3>& positions, const std::vector<TriangleVertices>& triangles) {
  double volume = 0.0;
  for (const auto& t : triangles) volume += dot(positions[t[0]], cross(positions[t[1]], positions[t[2]]));
  return volume;
}

double determinant(const std::array<double, 9>& m) {
  return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6]);
}


// Label of the inside voxel a triangle bounds: the triangle lies in one marching-cubes cell;
// of that cell's eight voxel centres, the nearest inside one is on the triangle's inside.
std::int32_t triangle_label(const Image& image, const std::vector<unsigned char>& mask,
                            const std::array<std::size_t, 3>& padded, const Vector3& centroid) {
  std::array<long, 3> base{};
  for (int axis = 0; axis < 3; ++axis) {
    const long limit = static_cast<long>(image.size[static_cast<std::size_t>(axis)]) - 1;
    base[static_cast<std::size_t>(axis)] = std::clamp(static_cast<long>(std::floor(centroid[axis])), -1L, limit);
  }
  double best = std::numeric_limits<double>::max();
  std::int32_t label = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const long i = base[0] + (corner & 1);
    const long j = base[1] + ((corner >> 1) & 1);
    const long k = base[2] + ((corner >> 2) & 1);
    if (!mask[padded_index(padded, static_cast<std::size_t>(i + 1), static_cast<std::size_t>(j + 1),
                           static_cast<std::size_t>(k + 1))]) {
      continue;  // outside (the padding is always outside)
    }
    const double d = squared_norm(centroid - Vector3{static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)});
    if (d < best) {
      best = d;
      label = static_cast<std::int32_t>(image.at(static_cast<std::size_t>(i), static_cast<std::size_t>(j), static_cast<std::size_t>(k)));
    }
  }
  return label;
}

}  // namespace

SurfaceMesh extract_surface(const Image& image, const ExtractionOptions& options, ExtractionReport* report,
                            const Logger& logger) {
  const Stopwatch stopwatch;
  validate_image(image, "extract_surface input");
  const bool label_mode = !options.labels.empty();
  if (label_mode == options.threshold.has_value()) {
    throw Error(label_mode ? "extract_surface: give labels or a threshold, not both"
                           : "extract_surface: give either labels (label map) or a threshold (grey image)");
  }
  if (options.threshold && !std::isfinite(*options.threshold)) {
    throw Error("extract_surface: threshold is not a finite number");
  }
  const std::array<std::size_t, 3> padded{image.size[0] + 2, image.size[1] + 2, image.size[2] + 2};
  if (padded[0] * padded[1] * padded[2] >= static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw Error("extract_surface: image too large for VTK's 32-bit dimensions");
  }

  // ----- iso-surface in index space ---------------------------------------------------------
  Mask mask;
  vtkSmartPointer<vtkPolyData> polydata;
  if (label_mode) {
    mask = label_mask(image, options.labels, padded, logger);
    // 0.5 is halfway between outside and inside: vertices at edge midpoints, never on a voxel.
    polydata = flying_edges<vtkUnsignedCharArray>(mask.inside, padded, 0.5);
  } else {
    double iso = 0.0;
    std::vector<float> field = threshold_field(image, *options.threshold, options.inside, padded, iso);
    polydata = flying_edges<vtkFloatArray>(field, padded, iso);
    mask.labels_found = {1};
  }
  RawSurface surface = from_vtk_polydata(*polydata);
  polydata = nullptr;
  logger.debug("flying edges: " + std::to_string(surface.triangles.size()) + " triangles, " +
               std::to_string(surface.positions.size()) + " vertices");

  // ----- orientation ------------------------------------------------------------------------
  // VTK orients all triangles consistently with the field's gradient; the inside has positive
  // volume, so the sign of the total signed volume tells whether that convention is outward.
  // (Per-component signs would be wrong for cavities, whose walls must face into the cavity.)
  // Then a mirroring direction matrix (det < 0) reverses every triangle once more.
  bool flip = signed_volume_times_six(surface.positions, surface.triangles) < 0.0;
  if (determinant(image.direction) < 0.0) flip = !flip;
  if (flip) {
    for (auto& t : surface.triangles) std::swap(t[1], t[2]);
  }

  // ----- labels, before the positions leave index space ---------------------------------------
  std::vector<std::int32_t> labels(surface.triangles.size(), 1);
  if (label_mode) {
    for (std::size_t t = 0; t < surface.triangles.size(); ++t) {
      const auto& tri = surface.triangles[t];
      const Vector3 centroid = (surface.positions[tri[0]] + surface.positions[tri[1]] + surface.positions[tri[2]]) / 3.0;
      labels[t] = triangle_label(image, mask.inside, padded, centroid);
    }
  }
  mask.inside.clear();
  mask.inside.shrink_to_fit();

  for (Vector3& p : surface.positions) p = image.index_to_physical(p);

  // ----- components ----------------------------------------------------------------------------
  DisjointSets sets(surface.positions.size());
  for (const auto& t : surface.triangles) {
    sets.unite(t[0], t[1]);
    sets.unite(t[1], t[2]);
  }
  std::vector<std::uint32_t> component_of_root(surface.positions.size(), std::numeric_limits<std::uint32_t>::max());
  std::vector<double> component_area;
  std::vector<std::uint32_t> triangle_component(surface.triangles.size());
  for (std::size_t t = 0; t < surface.triangles.size(); ++t) {
    const auto& tri = surface.triangles[t];
    const std::uint32_t root = sets.find(tri[0]);
    if (component_of_root[root] == std::numeric_limits<std::uint32_t>::max()) {
      component_of_root[root] = static_cast<std::uint32_t>(component_area.size());
      component_area.push_back(0.0);
    }
    const std::uint32_t component = component_of_root[root];
    triangle_component[t] = component;
    const Vector3& p0 = surface.positions[tri[0]];
    component_area[component] += 0.5 * norm(cross(surface.positions[tri[1]] - p0, surface.positions[tri[2]] - p0));
  }
  const std::size_t component_count = component_area.size();
  std::size_t components_removed = 0;
  if (options.largest_component && component_count > 1) {
    const auto largest = static_cast<std::uint32_t>(
        std::max_element(component_area.begin(), component_area.end()) - component_area.begin());
    std::size_t kept = 0;
    for (std::size_t t = 0; t < surface.triangles.size(); ++t) {
      if (triangle_component[t] != largest) continue;
      surface.triangles[kept] = surface.triangles[t];
      labels[kept] = labels[t];
      ++kept;
    }
    surface.triangles.resize(kept);
    labels.resize(kept);
    components_removed = component_count - 1;
    logger.info("largest_component: kept 1 of " + std::to_string(component_count) + " components (" +
                std::to_string(kept) + " triangles)");
  }

  // Flying edges shares every edge vertex, so no points need merging; from_triangles drops
  // the vertices of removed components.
  SurfaceMesh mesh = SurfaceMesh::from_triangles(std::move(surface.positions), surface.triangles, std::move(labels),
                                                 "extracted surface");
  std::size_t non_manifold = 0;
  for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) {
    if (mesh.vertex_tags(VertexId(v)) & kVertexNonManifold) ++non_manifold;
  }
  if (non_manifold > 0) {
    logger.warning("extracted surface has " + std::to_string(non_manifold) + " non-manifold vertices");
  }
  if (report) {
    report->vertex_count = mesh.vertex_count();
    report->triangle_count = mesh.triangle_count();
    report->component_count = component_count;
    report->components_removed = components_removed;
    report->non_manifold_vertex_count = non_manifold;
    report->seconds = stopwatch.seconds();
    report->labels_found = mask.labels_found;
  }
  return mesh;
}

}  // namespace anatomesh
