// Taubin's lambda|mu low-pass filter: removes marching-cubes staircases without shrinking the
// object (G. Taubin, "A signal processing approach to fair surface design", SIGGRAPH 1995;
// Frey 2004 §3.2).
#pragma once

#include <cstdint>

#include "anatomesh/core/logger.h"
#include "anatomesh/core/surface_mesh.h"

namespace anatomesh {

enum class SmoothingWeighting {
  kUniform,          // w_ij = 1 / valence: the paper's choice
  kInverseDistance,  // w_ij ∝ 1 / |x_j - x_i| (Fujiwara): less tangential drift on uneven meshes
};

struct SmoothingOptions {
  int iterations = 50;      // λ|μ pairs; the paper uses 150 for raw voxel staircases. Range [0, 100000]
  double lambda = 0.33;     // positive (shrinking) step, (0, 1)
  double mu = -0.34;        // negative (inflating) step; must satisfy mu < -lambda for no shrinkage
  SmoothingWeighting weighting = SmoothingWeighting::kUniform;
  // Vertices tagged corner, required or non-manifold never move. Vertices on one ridge line
  // (edges tagged kEdgeRidge, e.g. by detect_features) move only along it. Boundary and label-
  // interface vertices are kept fixed by these two switches; when a switch is off they slide
  // along their line like ridge vertices. Line ends and junctions never move.
  bool keep_boundaries = true;
  bool keep_label_interfaces = true;
  // Smoothing can fold a thin sheet or close a narrow gap (brain sulci): where the smoothed
  // surface self-intersects, the vertices of the crossing triangles (then their rings, round by
  // round) give back half their displacement, then half again, then all of it, until no crossing
  // is left that the input did not have.
  bool prevent_self_intersections = true;
  // Sweeps of tangential relaxation after the filter (0: none; at most 1000): each free vertex
  // moves halfway toward the centroid of its ring within its tangent plane, when that raises the
  // worst quality of its triangles and turns none of their normals by more than 30°. The filter
  // leaves marching-cubes slivers as slivers, whose noisy normals become ridges and corners that
  // every later stage must keep (measured on the MNI brain: the geometric mesh's worst triangle
  // at 0.1%, 0.042, was an input triangle enclosed by such ridges; docs/benchmarks.md).
  int tangential_iterations = 10;
  // The filter is non-shrinking for the low frequencies only: a strand or sheet a voxel or two
  // across is a high frequency, and 50 pairs thin it to a fraction of its width (the frog's label
  // 13: a strand of 1 x 1.5 mm became 0.15 x 0.2 mm, whose two sides no later stage meshes with
  // good triangles; a vessel that thin has lost most of its lumen). Each vertex's local thickness
  // is the distance from it along its inward normal to the far side of the input surface, looked
  // for up to 8 mean edge lengths; after each λ|μ pair, and in each tangential sweep, a vertex is
  // held so that it has moved inward by at most (1 − min_thickness_fraction) / 2 of that
  // thickness, so that a structure whose two sides both move in keeps at least this fraction of
  // its width. A free vertex gives back the excess along its input normal, a vertex sliding along
  // a feature line the part of its slide that takes it past the limit. Thicker parts (most of an
  // organ) are never held. 0 turns the bound off; at most 0.9.
  double min_thickness_fraction = 0.5;
};

struct SmoothingReport {
  int iterations = 0;
  std::size_t moved_vertex_count = 0;   // vertices free to move
  std::size_t line_vertex_count = 0;    // vertices sliding along a ridge, boundary or interface
  std::size_t fixed_vertex_count = 0;   // corners, required, kept boundary / interface vertices
  double volume_before_mm3 = 0.0;       // signed enclosed volume (meaningful for closed surfaces)
  double volume_after_mm3 = 0.0;
  double volume_change_percent = 0.0;
  double max_displacement_mm = 0.0;
  double mean_displacement_mm = 0.0;
  // Root-mean-square angle (degrees) between the normals of edge-adjacent triangles: voxel
  // staircases are few edges with large angles, which the square weights (a plain mean can rise
  // as smoothing spreads curvature evenly over a round object).
  double roughness_before_deg = 0.0;
  double roughness_after_deg = 0.0;
  std::size_t tangential_move_count = 0;            // vertex moves of the tangential relaxation, over all sweeps
  double min_quality_before = 0.0;                  // worst triangle quality, 4√3·area/Σl²
  double min_quality_after = 0.0;
  std::size_t thickness_held_vertex_count = 0;     // vertices the thickness bound held back at least once
  std::size_t reverted_vertex_count = 0;            // vertices that gave back any displacement to stop a crossing
  std::size_t self_intersecting_pairs_after = 0;    // crossings left (only those of the input)
  double seconds = 0.0;
};

// Smooths the positions of `mesh` in place; topology and labels are untouched.
// Throws Error when the options are out of range (e.g. lambda <= 0 or mu >= -lambda).
SmoothingReport smooth_taubin(SurfaceMesh& mesh, const SmoothingOptions& options, const Logger& logger = null_logger());

// Signed volume enclosed by a closed, outward surface (divergence theorem), mm³.
double enclosed_volume(const SurfaceMesh& mesh);
// Root-mean-square angle between the normals of edge-adjacent triangles, degrees.
double mean_dihedral_deviation_deg(const SurfaceMesh& mesh);

}  // namespace anatomesh
