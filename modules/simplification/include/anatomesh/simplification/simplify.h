// Geometric mesh by Hausdorff-bounded simplification (Frey 2004 §3.1-3.3; METHOD.md §2): edge
// collapses, flips and vertex relocation, each accepted only while every triangle stays within ε
// of the input surface and the input stays within ε of the result (two-sided), the normal cone
// P1 holds, shapes do not degrade below a floor, topology, features and labels are kept.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "anatomesh/core/logger.h"
#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/features/detect_features.h"

namespace anatomesh {

struct SimplifyOptions {
  std::optional<double> hausdorff;           // ε in mm; give exactly one of the two
  std::optional<double> hausdorff_relative;  // ε as a fraction of the bounding-box diagonal (0.001 = 0.1%)
  // θ of P1: ⟨ν_k, ν(K)⟩ ≥ cos θ at every vertex k of K; (0, 90]. The closing repair of triangles
  // below quality 0.1 works at max(θ, 60°).
  double normal_angle_deg = 30.0;
  double ridge_angle_deg = 45.0;             // feature detection, see FeatureOptions; (0, 180)
  // A new triangle must reach this quality (4√3·area/Σl², 1 = equilateral) unless it is no worse
  // than the worst triangle it replaces: the result's minimum never drops below
  // min(min_quality, the input's minimum). (0, 1)
  double min_quality = 0.2;
  int passes = 4;  // rounds of collapse → flip → relocation; [1, 100]
};

// Why a candidate operation was refused, counted in the report.
enum class SimplifyRefusal : std::uint8_t {
  kTopology,          // link condition, valence, boundary pinch (see TopologyRefusal)
  kFeature,           // would remove a corner or move a feature line off itself
  kNormalCone,        // P1 violated, or a triangle would flip or flatten
  kQuality,           // shape below the floor
  kSurfaceEnvelope,   // a point of a new triangle farther than ε from the input
  kInputEnvelope,     // a point of the input farther than ε from the new triangles
  kSelfIntersection,  // a new triangle would cross a nearby one
  kCount
};
std::string_view simplify_refusal_name(SimplifyRefusal refusal);

struct SimplifyReport {
  std::size_t input_vertex_count = 0, input_triangle_count = 0;
  std::size_t output_vertex_count = 0, output_triangle_count = 0;
  double hausdorff_mm = 0.0;  // the ε used
  std::size_t collapse_count = 0, flip_count = 0, relocation_count = 0;
  // Collapses of the closing repair pass that merged two ridge lines around a sliver between them
  // (collapse_merges_ridge_lines); counted in collapse_count too.
  std::size_t ridge_merge_count = 0;
  std::array<std::size_t, static_cast<std::size_t>(SimplifyRefusal::kCount)> refusal_counts{};
  FeatureReport features;
  double seconds = 0.0;
};

// Simplifies `mesh` in place (it is compacted first and at the end). Throws Error on invalid
// options (neither or both of hausdorff / hausdorff_relative, out-of-range values).
SimplifyReport simplify(SurfaceMesh& mesh, const SimplifyOptions& options, const Logger& logger = null_logger());

// ε in mm for the options and a mesh (resolving hausdorff_relative against its bounding box).
double resolve_hausdorff(const SurfaceMesh& mesh, const SimplifyOptions& options);

}  // namespace anatomesh
