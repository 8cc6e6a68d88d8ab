// Independent check of an extracted surface against the voxels it came from: the distance of
// every vertex to the boundary between inside and outside voxels (the faces shared by an inside
// and an outside voxel), in physical millimetres.
#pragma once

#include <cstddef>

#include "anatomesh/core/image.h"
#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/extraction/extract_surface.h"

namespace anatomesh::pipeline {

struct LabelBoundaryDistance {
  double max_distance_mm = 0.0;
  double mean_distance_mm = 0.0;
  std::size_t vertices_over_bound = 0;  // farther than half a voxel diagonal
};

// Inside follows the extraction options (labels, or every non-zero label, or the threshold).
// The direction matrix is assumed orthonormal (true for every scanner image), so distances can
// be measured in the spacing-scaled index frame.
LabelBoundaryDistance measure_label_boundary_distance(const SurfaceMesh& surface, const Image& image,
                                                      const ExtractionOptions& options);

}  // namespace anatomesh::pipeline
