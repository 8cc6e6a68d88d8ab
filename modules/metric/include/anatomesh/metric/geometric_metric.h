// The geometric metric of a surface (Frey 2004 §3.1, §4.1; METHOD.md §3): sizes that keep every
// chord within the Hausdorff tolerance ε of the surface in each principal direction, clamped to
// [h_min, h_max], intersected with user sizes, then graded so that sizes vary by at most the
// gradation β along every edge. What the remesher (METHOD.md §5) makes a unit mesh for.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "anatomesh/core/logger.h"
#include "anatomesh/core/metric.h"
#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/mesh_io/solution_io.h"
#include "anatomesh/metric/curvature.h"

namespace anatomesh {

// A metric per vertex slot. Isotropic fields hold isotropic tensors (and are written as sizes).
struct MetricField {
  std::vector<SymmetricMatrix3> metrics;
  bool anisotropic = false;
};

// The chord size for a principal radius ρ = 1/|κ| and tolerance ε: 2·sqrt(ε(2ρ − ε)), from
// ρ − sqrt(ρ² − h²/4) = ε. For ρ < ε every chord up to the diameter stays within ε, so the size is
// the diameter 2ρ (the formula's own value at ρ = ε, so the size is continuous); a flat direction
// (κ = 0) gets h_max. The result is clamped to [h_min, h_max].
double geometric_size(double curvature, double hausdorff, double h_min, double h_max);

struct GeometricMetricParameters {
  double hausdorff = 0.0;  // ε, mm, > 0
  double h_min = 0.0;      // mm, > 0
  double h_max = 0.0;      // mm, >= h_min
  bool anisotropic = false;
};

// Per estimate: M = R diag(1/h1², 1/h2², 1/hn²) Rᵀ in the frame (direction_min, direction_max,
// normal), with hn = min(h1, h2) — the surface's own size across it, so that the tensor also reads
// as a size near the wall for the volume mesher; edges on the surface are nearly tangent and
// barely see hn. Isotropic: h = min(h1, h2). A ridge vertex takes the intersection of its sides'
// metrics (each side bounds the chords on its own sheet; the vertex must satisfy both).
MetricField geometric_metric(const SurfaceMesh& mesh, const CurvatureField& curvature, const GeometricMetricParameters& parameters);

struct GradationReport {
  std::size_t edge_checks = 0;         // edge visits of the work list until the fixed point
  std::size_t corrected_vertices = 0;  // vertices whose metric was reduced at least once
  std::size_t corrections = 0;         // reductions (a vertex may be reduced several times)
  // Anisotropic: vertices whose graded metric asked for a size below the field's smallest before
  // grading, raised to it (the drift of intersections of crossing metrics; grade_metric).
  std::size_t floored_vertices = 0;
  double seconds = 0.0;
};

// Gradation control (Borouchaki et al.'s H-correction; METHOD.md §3): along every edge AB the
// size variation c(AB) = max(h_A/h_B, h_B/h_A)^(1/l_M(AB)) ≤ β, with the directional sizes along
// AB and l_M for sizes varying linearly along the edge. That bound is h_B ≤ h_A + |AB|·ln β, so
// A's metric spread to B is M_A / (1 + l_{M_A}(AB)·ln β)², and B's metric is intersected with it
// when B is larger along AB (anisotropic: intersection keeps B's shape wherever it already fits;
// isotropic: the scalar minimum). A work list iterates to the fixed point. β >= 1 (1: uniform).
GradationReport grade_metric(const SurfaceMesh& mesh, MetricField& field, double gradation);

struct MetricOptions {
  // Hausdorff tolerance ε in mm (> 0); 0: use hausdorff_relative.
  double hausdorff = 0.0;
  // ε as a fraction of the bounding-box diagonal, when hausdorff is 0 (0.001 = 0.1%, the paper's).
  double hausdorff_relative = 0.001;
  // Size bounds in mm; 0 derives them from the bounding-box diagonal D: h_min = D/1000 (MMG's
  // hmin coefficient, 0.001 of the box, so a size never drops below a thousandth of the object)
  // and h_max = D/10 (no triangle spans more than a tenth of the object, so flat parts still carry
  // enough vertices for the remesher to place sizes between curved ones).
  double h_min = 0.0;
  double h_max = 0.0;
  // Constant user size in mm intersected with the geometric metric (MMG's hsiz); 0: none.
  double h_size = 0.0;
  // Gradation β (>= 1): sizes grow by at most a factor β per unit length in the metric.
  double gradation = 1.3;
  bool anisotropic = false;
  // Ridge detection before curvature (degrees, (0, 180)), so no estimate crosses a ridge.
  double ridge_angle_deg = 45.0;
  // Tolerance for the feature lines themselves (ridges, boundaries, label interfaces), mm; 0: none.
  // At each vertex inside a line the line's own curvature κ (turning angle over the mean length of
  // its two line edges) gives the chord size geometric_size(κ, line_hausdorff), intersected in
  // isotropically. The surface metric bounds chords on each side, but a line's chords also cut
  // the labels or caps the line bounds: a cap of radius r loses about (4/3)·s/r of its area to a
  // chord sagitta s, so keeping small labels' areas within 1% needs a tighter line tolerance.
  double line_hausdorff = 0.0;
  // A corner's size is at most its distance to the nearest other corner (never below h_min). The
  // remesher keeps corners, so two corners closer than the curvature size leave a short edge
  // between them and needles around it; sized to their distance, with the gradation spreading the
  // size, the triangles there are made to their scale. Measured (bench/remesh_table, isotropic):
  // unit edges at 0.1% on Nefertiti 94.0% -> 97.3%, the bunny 95.8% -> 96.5%, the MNI brain
  // 95.9% -> 96.4%; at 0.5% Nefertiti 90.0% -> 97.6% and the bunny 93.5% -> 98.0%; with up to
  // 2.7 times the triangles (Nefertiti at 0.5%; the femur and atrium unchanged). Corners on a label interface are left out: sized so at the frog's label
  // junctions, its label 17 (14 mm²) gained 4.9% of area on the support, over the remesh stage's
  // bound; without them the frog goes from 84.7% to 92.1% unit edges with every label kept at 0.1%.
  // Off here, on in the config and the CLI: the points it adds lie on the support, whose area is
  // the smooth surface's, not the coarser geometric mesh's, and at 0.5% the frog's label 4
  // (12,434 mm²) then grew 1.6%, over the remesh stage's 1% bound on label areas, which is
  // measured against the geometric mesh; the stage (run_remesh_stage) then meshes again without it.
  bool corner_proximity = false;
  // A user metric per vertex slot (empty: none), intersected with the geometric metric; its
  // sizes are held to h_min, as MMG truncates a given metric (a size file of 1e-6 mm made the
  // remesher run without end); see user_metric_from_solution.
  std::vector<SymmetricMatrix3> user_metric;
  CurvatureOptions curvature;
};

struct MetricReport {
  std::size_t vertex_count = 0;
  double hausdorff_mm = 0.0;
  double h_min_mm = 0.0;
  double h_max_mm = 0.0;
  double gradation = 0.0;
  bool anisotropic = false;
  std::size_t ridge_edge_count = 0;
  std::size_t multi_side_vertex_count = 0;   // ridge vertices with one estimate per side
  std::size_t fallback_estimate_count = 0;   // sides with too few points for the full jet
  std::size_t line_sized_vertex_count = 0;   // line vertices whose size the line's curvature reduced
  std::size_t proximity_sized_vertex_count = 0;  // corners whose size the nearest corner reduced
  std::size_t h_min_raised_vertex_count = 0;     // vertices whose user or h_size metric went below h_min, raised to it
  // Measured on the final (graded) metric, from the eigenvalues of each vertex's tensor: the
  // smallest and largest size over all vertices (mm), the mean of each vertex's smallest size,
  // and the anisotropy ratio largest/smallest size of a vertex (1 for isotropic fields).
  double size_min_mm = 0.0;
  double size_max_mm = 0.0;
  double size_mean_mm = 0.0;
  double anisotropy_min = 0.0;
  double anisotropy_mean = 0.0;
  double anisotropy_max = 0.0;
  GradationReport gradation_report;
  double curvature_seconds = 0.0;
  double metric_seconds = 0.0;   // sizes, user intersection
  double seconds = 0.0;          // total, including feature detection
};

// The stage: detects features (retagging ridges and corners on `mesh`), estimates curvature,
// builds the geometric metric, intersects it with h_size and the user metric, and grades it.
// Throws Error on bad options (ε <= 0, h_min > h_max, a user metric of the wrong size or not
// positive definite) naming the option.
MetricField compute_metric(SurfaceMesh& mesh, const MetricOptions& options, MetricReport* report = nullptr,
                           const Logger& logger = null_logger());

// A .sol field as a metric per vertex: sizes (type 1, > 0) become isotropic metrics, tensors
// (type 3) are taken as they are and must be positive definite. Throws Error naming `source` when
// the count differs from vertex_count or a value is invalid.
std::vector<SymmetricMatrix3> user_metric_from_solution(const VertexSolution& solution, std::size_t vertex_count,
                                                        const std::string& source);
// The field as a .sol solution: sizes (type 1) when isotropic, tensors (type 3) otherwise.
// The mesh must be compact (vertex i of the .mesh is slot i).
VertexSolution to_solution(const MetricField& field);

}  // namespace anatomesh
