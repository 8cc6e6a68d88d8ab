// Closed, outward-oriented iso-surfaces of label maps or grey images, in physical coordinates (flying edges).
//
// Follows Schroeder, Maynard and Geveci, "Flying Edges: A High-Performance Scalable
// Isocontouring Algorithm" (LDAV 2015), through VTK's vtkFlyingEdges3D: marching-cubes output
// (the same case table), with each edge's vertex computed once and shared.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "anatomesh/core/image.h"
#include "anatomesh/core/logger.h"
#include "anatomesh/core/surface_mesh.h"

namespace anatomesh {

enum class InsideSide { kAbove, kBelow };

struct ExtractionOptions {
  // Label-map mode: voxels whose value is any of these labels are inside (their union is
  // extracted as one surface; the interfaces between two selected labels are not).
  std::vector<std::int32_t> labels;
  // Grey-image mode: inside where the value is strictly above (kAbove) or below (kBelow) this.
  std::optional<double> threshold;
  InsideSide inside = InsideSide::kAbove;
  // Keep only the connected component with the largest area (drops speckle and islands).
  bool largest_component = false;
};

struct ExtractionReport {
  std::size_t vertex_count = 0;
  std::size_t triangle_count = 0;
  std::size_t component_count = 0;     // before largest_component
  std::size_t components_removed = 0;  // by largest_component
  std::size_t non_manifold_vertex_count = 0;  // vertices joining two fans (tagged kVertexNonManifold); expected 0
  double seconds = 0.0;
  std::vector<std::int32_t> labels_found;  // selected labels present in the image (label mode) or {1}
};

// Extracts the boundary of the inside voxels as a closed triangle surface in PHYSICAL
// coordinates (mm). Exactly one of options.labels / options.threshold must be given.
//
// The image is padded with one voxel of outside, so objects touching the border are closed
// by flat caps half a voxel beyond the last voxel centre (on the field-of-view faces). The
// iso-surface is computed in index space, on a 0/1 mask at 0.5 in label mode or on the grey
// values at the threshold, then every vertex is mapped with Image::index_to_physical (origin,
// spacing, direction). Orientation: triangles are counter-clockwise seen from outside, i.e.
// normals point from inside voxels to outside ones; a negative-determinant direction matrix
// mirrors the mesh and is compensated explicitly. So every solid component has positive signed
// volume, and the wall of an enclosed cavity faces into the cavity (negative signed volume).
// Each triangle's label is the label of the inside voxel it bounds (label mode) or 1.
//
// Throws Error when nothing is inside ("label 7 not found in image; labels present: 0 1 2"),
// when both or neither mode is given, or when the image is invalid. A requested label that is
// absent while others are present is only logged as a warning.
//
// Manifoldness: every marching-cubes vertex lies on one voxel edge and each of the four cells
// around that edge contributes one polygon through it, chained face to face, so with VTK's
// consistent case table the output is expected to be an edge- and vertex-manifold closed
// surface (the 1.5M-triangle frog and noisy phantoms have none). Should a vertex still join
// two fans, it is kept, tagged kVertexNonManifold by SurfaceMesh, counted in the report and
// logged as a warning.
SurfaceMesh extract_surface(const Image& image, const ExtractionOptions& options, ExtractionReport* report = nullptr,
                            const Logger& logger = null_logger());

}  // namespace anatomesh
