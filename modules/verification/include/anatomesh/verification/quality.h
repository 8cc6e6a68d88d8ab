// Element quality of triangle surfaces and tetrahedral meshes: shape measures, angles, histograms.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/core/tet_mesh.h"

namespace anatomesh {

// counts[i] holds the values in [lower + i·w, lower + (i+1)·w), w = (upper-lower)/bins;
// the value `upper` goes to the last bin, values outside [lower, upper] are clamped.
struct Histogram {
  double lower = 0.0;
  double upper = 1.0;
  std::vector<std::size_t> counts;
};

struct TriangleQualityReport {
  // q = 4·sqrt(3)·area / (l0² + l1² + l2²): 1 for an equilateral triangle, 0 for a
  // degenerate one.  All fields are 0 for a mesh without triangles.
  double min_quality = 0.0;
  double mean_quality = 0.0;
  double min_angle_deg = 0.0;
  double max_angle_deg = 0.0;
  Histogram quality;  // 0..1, 10 bins
};

TriangleQualityReport measure_triangle_quality(const SurfaceMesh& mesh);

struct TetQualityReport {
  std::size_t tetrahedron_count = 0;
  std::size_t point_count = 0;
  // Over all six dihedral angles of every tetrahedron (the mean too).
  double min_dihedral_deg = 0.0;
  double mean_dihedral_deg = 0.0;
  double max_dihedral_deg = 0.0;
  // Circumradius / shortest edge: sqrt(6)/4 ≈ 0.612 for the regular tetrahedron,
  // unbounded for slivers; infinite for a flat tetrahedron.
  double max_radius_edge_ratio = 0.0;
  double mean_radius_edge_ratio = 0.0;
  double min_volume_mm3 = 0.0;    // signed: negative for an inverted tetrahedron
  double max_volume_mm3 = 0.0;
  double total_volume_mm3 = 0.0;  // sum of signed volumes
  std::map<std::int32_t, double> volume_per_region_mm3;
  std::map<std::int32_t, double> boundary_area_per_label_mm2;
  Histogram dihedral_deg;  // 0..180, 18 bins
};

TetQualityReport measure_tet_quality(const TetMesh& mesh);

}  // namespace anatomesh
