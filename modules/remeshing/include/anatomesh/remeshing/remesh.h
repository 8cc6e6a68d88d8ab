// The computational mesh (Frey 2004 §5; METHOD.md §5): from the geometric mesh, its G1 support and
// a metric, a surface whose edges have length close to 1 in the metric and whose triangles are
// well shaped in it. The driver is a list of passes — split long edges at points of the support,
// collapse short ones, flip for quality, relocate vertices on the support — repeated until nothing
// changes or the iteration cap is reached. Every change is a check that says why it refuses plus a
// commit: it keeps the result within ε of the geometric mesh (both ways), respects the normal
// cone, never creates an inverted, flat or self-intersecting triangle, moves feature vertices
// along their lines only, and carries labels.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>
#include <vector>

#include "anatomesh/core/logger.h"
#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/features/detect_features.h"
#include "anatomesh/metric/geometric_metric.h"

namespace anatomesh {

struct RemeshOptions {
  // ε: the result stays within it of the input surface, two-sided. Give exactly one: mm, or a
  // fraction of the input's bounding-box diagonal (0.001 = 0.1%).
  std::optional<double> hausdorff;
  std::optional<double> hausdorff_relative;
  // θ of the normal cone: every new triangle's normal within θ of the support's normal at each of
  // its smooth vertices (at its centre when it has none), or no farther than the triangles it
  // replaces; degrees, (0, 90]. 45, not the simplifier's 30: a unit mesh of a tight curvature
  // (radius ρ, size √(8ρε)) has triangles about √(2ε/ρ) rad off their vertex normals, and 30° refused
  // the collapses that sizes need (femur at 0.5%: 92% unit edges at 30°, 98% at 45°).
  double normal_angle_deg = 45.0;
  // Feature detection on the input (degrees, (0, 180)); see FeatureOptions.
  double ridge_angle_deg = 45.0;
  // Rounds of split → collapse → flip → relocate; the driver stops earlier when a round changes
  // nothing. [1, 100].
  int iterations = 10;
  // A collapse, flip or relocation may not leave a triangle below this quality in the metric
  // unless the triangles it replaces were already worse; a closing pass works on the triangles
  // still below it. (0, 1).
  double min_quality = 0.3;
  // The most triangles the metric may ask for: its area (summed over the input's triangles) over
  // that of a unit equilateral triangle, estimated before any work. Above it the call is refused:
  // a 10 x 10 x 0.001 mm slab, its corners held to h_min, grew past a million triangles and ran
  // on without end. [1000, 1e9].
  std::size_t max_triangles = 5'000'000;
};

// Why a candidate operation was refused, counted in the report.
enum class RemeshRefusal : std::uint8_t {
  kTopology,          // link condition, valence, boundary pinch, flip of an existing edge
  kFeature,           // would remove a corner or move a vertex off its feature line
  kNormalCone,        // a new triangle leaves the cone, flips or flattens
  kQuality,           // a new triangle below the quality floor, or a collapse making a long edge
  kSurfaceEnvelope,   // a point of a new triangle farther than ε from the input
  kInputEnvelope,     // a point of the input farther than ε from the new triangles
  kSelfIntersection,  // a new triangle would cross a nearby one
  kCount
};
std::string_view remesh_refusal_name(RemeshRefusal refusal);

// Edge lengths and qualities of a surface in a metric (one tensor per vertex slot), measured
// independently of the remesher: lengths by Gauss quadrature of the size-linear interpolated metric
// (the remesher uses the closed form), qualities as the minimum over the three vertex metrics.
struct UnitMeshReport {
  std::size_t edge_count = 0;
  std::size_t triangle_count = 0;
  double mean_edge_length = 0.0;        // l_M, averaged over the edges
  double min_edge_length = 0.0;
  double max_edge_length = 0.0;
  double fraction_unit_edges = 0.0;     // share of edges with length in [1/√2, √2]
  double mean_quality = 0.0;            // Q_H(M), averaged over the triangles
  double min_quality = 0.0;
  // Measured size gradation along the edges: c(AB) = max(h_A/h_B, h_B/h_A)^(1/l_M(AB)) with the
  // sizes of the end metrics along AB (METHOD.md §3); the largest and the mean over the edges.
  double max_gradation = 0.0;
  double mean_gradation = 0.0;
  // MMG's bins of edge lengths: [0, 0.3), [0.3, 0.6), [0.6, 1/√2), [1/√2, 0.9), [0.9, 1.3),
  // [1.3, √2), [√2, 2), [2, 5), [5, ∞).
  static constexpr std::array<double, 8> kLengthBinEdges = {0.3, 0.6, 0.70710678118654752, 0.9, 1.3, 1.41421356237309505, 2.0, 5.0};
  std::array<std::size_t, 9> length_histogram{};
  std::array<std::size_t, 10> quality_histogram{};  // [0, 0.1), ..., [0.9, 1]
};
UnitMeshReport measure_unit_mesh(const SurfaceMesh& mesh, const MetricField& metric);

struct RemeshReport {
  std::size_t input_vertex_count = 0, input_triangle_count = 0;
  std::size_t output_vertex_count = 0, output_triangle_count = 0;
  double hausdorff_mm = 0.0;
  bool anisotropic = false;
  int iterations_run = 0;
  std::size_t estimated_triangle_count = 0;  // what the metric asks for (RemeshOptions::max_triangles)
  std::size_t split_count = 0, collapse_count = 0, flip_count = 0, relocation_count = 0;
  // Repair-pass collapses that merged two ridge lines around a sliver (collapse_merges_ridge_lines);
  // counted in collapse_count too.
  std::size_t ridge_merge_count = 0;
  // Of those, the merges made after flipping away an edge that made the link condition refuse
  // them (a thin fin of the geometric mesh folded back within ε).
  std::size_t unlinked_merge_count = 0;
  // Repair-pass caps whose long ridge edge was flipped away, their obtuse vertex moved onto the
  // ridge's curve (counted in flip_count too).
  std::size_t cap_fold_count = 0;
  // Repair-pass pairs of caps on both sides of a ridge edge whose two smooth apexes went to one
  // point of the ridge's curve (the edge flipped, the new edge collapsed; counted in
  // collapse_count too).
  std::size_t double_cap_fold_count = 0;
  // Collapses of an edge between two smooth vertices onto the point of the support between them,
  // where neither end could take the other: a short edge in the collapse pass, an edge of a
  // triangle below the floor in the repair pass (counted in collapse_count too).
  std::size_t middle_collapse_count = 0;
  // Repair-pass splits of an edge at a point of its chord, not of the support or the line's curve:
  // the last resort where the surface folds across the edge or a line bends (counted in
  // split_count too).
  std::size_t chord_split_count = 0;
  std::array<std::size_t, static_cast<std::size_t>(RemeshRefusal::kCount)> refusal_counts{};
  FeatureReport features;
  UnitMeshReport input_unit_mesh;   // the input in its metric
  UnitMeshReport output_unit_mesh;  // the result in its metric
  double support_seconds = 0.0;
  double seconds = 0.0;             // total, support included
};

// Remeshes `mesh` in place into a unit mesh for `metric` (one tensor per vertex slot of `mesh`;
// isotropic fields are remeshed with scalar sizes). The support is built from `mesh` as given
// (after feature detection); the returned field is the metric at the result's vertices (compact
// numbering). Throws Error on invalid options, a metric of the wrong size or not positive
// definite, and whatever GeometricSupport::build rejects.
MetricField remesh(SurfaceMesh& mesh, const MetricField& metric, const RemeshOptions& options, RemeshReport* report = nullptr,
                   const Logger& logger = null_logger());

// ε in mm for the options and a mesh (resolving hausdorff_relative against its bounding box).
double resolve_remesh_hausdorff(const SurfaceMesh& mesh, const RemeshOptions& options);

}  // namespace anatomesh
