// Tetrahedralizes a closed labelled surface: option checks, the surface pre-flight check,
// TetGen in a child process, the adoption of its output (the promise that the surface is
// kept, orientation, boundary labels) and the region labels.
#include "anatomesh/volume/tetrahedralize.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "anatomesh/core/error.h"
#include "anatomesh/core/tet_mesh.h"
#include "anatomesh/core/timer.h"
#include "anatomesh/verification/self_intersection.h"
#include "anatomesh/verification/surface_check.h"
#include "region_labels.h"
#include "size_field.h"
#include "sliver_repair.h"
#include "tetgen_process.h"

namespace anatomesh {
namespace {

using volume_detail::TetGenInput;

// The crossing pairs named in a refusal's message; the offending-triangle list holds up to
// kListedPairs of them (enough for any surface a user would repair by looking at it).
constexpr std::size_t kReportedPairs = 10;
constexpr std::size_t kListedPairs = 100000;
// Depth bands of the size report: one mean surface size wide, this many at most.
constexpr std::size_t kSizeBandCount = 12;
// Sizes capped by a volume bound are this fraction of the regular tetrahedron's edge: Delaunay
// tetrahedra of mean edge h are far from regular, and TetGen's -a must still hold.
constexpr double kVolumeCapMargin = 0.7;

std::string number_text(double value) {
  char text[64];
  std::snprintf(text, sizeof(text), "%g", value);
  return text;
}

// At least this many tetrahedra asked for by the volume bound is refused before TetGen runs
// (a quality mesh has several times more; 20 million at that bound is over 10 GB).
constexpr double kMostTetrahedra = 2.0e7;

void check_options(const VolumeOptions& options) {
  auto refuse = [](const std::string& field, double value, const std::string& range) {
    throw Error("VolumeOptions." + field + " = " + number_text(value) + " is out of range: " + range);
  };
  if (!std::isfinite(options.quality) || (options.quality != 0.0 && options.quality < 1.0)) {
    refuse("quality", options.quality, "0 (no refinement) or a radius-edge ratio >= 1.0");
  }
  if (!(options.min_dihedral_deg >= 0.0 && options.min_dihedral_deg <= 18.0)) {
    refuse("min_dihedral_deg", options.min_dihedral_deg, "[0, 18] degrees (larger bounds may keep TetGen from finishing)");
  }
  if (!std::isfinite(options.max_volume_mm3) || options.max_volume_mm3 < 0.0) {
    refuse("max_volume_mm3", options.max_volume_mm3, "0 (no bound) or a positive volume in mm³");
  }
  if (!std::isfinite(options.timeout_seconds) || !(options.timeout_seconds > 0.0)) {
    refuse("timeout_seconds", options.timeout_seconds, "a positive number of seconds");
  }
  if (!(options.gradation == 0.0 || (options.gradation >= 1.0 && options.gradation <= 10.0))) {
    refuse("gradation", options.gradation, "0 (off) or a growth factor in [1, 10]");
  }
  if (options.optimization_level < 0 || options.optimization_level > 10) {
    refuse("optimization_level", options.optimization_level, "an integer in [0, 10]");
  }
}

void check_surface_sizes(const SurfaceMesh& surface, const std::vector<double>& sizes) {
  if (sizes.size() != surface.vertex_slot_count()) {
    throw Error("VolumeOptions.surface_sizes has " + std::to_string(sizes.size()) + " values for a surface of " +
                std::to_string(surface.vertex_slot_count()) + " vertex slots");
  }
  for (std::uint32_t v = 0; v < sizes.size(); ++v) {
    if (surface.is_vertex_alive(VertexId(v)) && !(std::isfinite(sizes[v]) && sizes[v] > 0.0)) {
      throw Error("VolumeOptions.surface_sizes: the size at vertex " + std::to_string(v) + " is " + number_text(sizes[v]) +
                  "; sizes must be positive millimetres");
    }
  }
}

// Raises each size below a quarter of its vertex's shortest incident edge to that; returns how
// many. The surface triangles are kept (-Y), so the tetrahedra next to them cannot be much finer
// than they are: a smaller size only makes TetGen refine the interior toward it without end.
std::size_t raise_sizes_to_the_surface(const SurfaceMesh& surface, std::vector<double>& sizes) {
  std::vector<double> shortest(surface.vertex_slot_count(), std::numeric_limits<double>::infinity());
  for (std::uint32_t t = 0; t < surface.triangle_slot_count(); ++t) {
    if (!surface.is_triangle_alive(TriangleId(t))) continue;
    const auto v = surface.triangle(TriangleId(t));
    for (int i = 0; i < 3; ++i) {
      const double length = distance(surface.position(VertexId(v[i])), surface.position(VertexId(v[(i + 1) % 3])));
      shortest[v[i]] = std::min(shortest[v[i]], length);
      shortest[v[(i + 1) % 3]] = std::min(shortest[v[(i + 1) % 3]], length);
    }
  }
  std::size_t raised = 0;
  for (std::uint32_t v = 0; v < sizes.size(); ++v) {
    const double floor = 0.25 * shortest[v];
    if (std::isfinite(floor) && sizes[v] < floor) {
      sizes[v] = floor;
      ++raised;
    }
  }
  return raised;
}

// A number as TetGen's switch parser reads it: it accepts only digits and '.' after -q
// (no exponent), so fixed notation with the trailing zeros removed.
std::string switch_number(double value) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.6f", value);
  std::string number = text;
  while (number.back() == '0') number.pop_back();
  if (number.back() == '.') number.pop_back();
  return number;
}

// p: the input is a piecewise linear complex; Y: no Steiner points on it (the surface is
// kept exactly); q<ratio>/<dihedral>: quality refinement; a<volume>: volume bound (-a
// also accepts an exponent); A: number the enclosed subdomains; Q: quiet.
// m: refine to the sizes of the background mesh (second run of a graded mesh); O<level>:
// TetGen's optimisation level, written only when it is not TetGen's default 2.
std::string make_switches(const VolumeOptions& options, bool sized) {
  std::string switches = "pY";
  if (options.quality > 0.0) {
    switches += "q" + switch_number(options.quality) + "/" + switch_number(options.min_dihedral_deg);
  }
  if (sized) switches += "m";
  if (options.optimization_level != 2) switches += "O" + std::to_string(options.optimization_level);
  if (options.max_volume_mm3 > 0.0) {
    char text[64];
    std::snprintf(text, sizeof(text), "a%.9g", options.max_volume_mm3);
    switches += text;
  }
  return switches + "AQ";
}

std::string edge_list(const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges) {
  std::string text;
  for (const auto& [a, b] : edges) text += (text.empty() ? "" : ", ") + std::to_string(a) + "-" + std::to_string(b);
  return text;
}

std::string id_list(const std::vector<std::uint32_t>& ids) {
  std::string text;
  for (std::uint32_t id : ids) text += (text.empty() ? "" : ", ") + std::to_string(id);
  return text;
}

// Refuses a surface TetGen cannot mesh safely, naming the offending elements.  All
// problems are listed together, so one round of repair can address them all.
void preflight(const SurfaceMesh& surface, const Logger& logger) {
  const SurfaceCheckReport check = check_surface(surface);
  std::vector<std::uint32_t> problems_of(surface.triangle_slot_count(), 0);
  auto mark = [&](std::uint32_t t, std::uint32_t problem) {
    if (t < problems_of.size()) problems_of[t] |= problem;
  };
  for (std::uint32_t t = 0; t < surface.triangle_slot_count(); ++t) {
    if (!surface.is_triangle_alive(TriangleId(t))) continue;
    for (int i = 0; i < 3; ++i) {
      if (!surface.opposite(SurfaceMesh::corner(TriangleId(t), i)).valid()) mark(t, kProblemOpenEdge);
    }
  }
  if (!check.non_manifold_vertex_examples.empty()) {
    for (std::uint32_t t = 0; t < surface.triangle_slot_count(); ++t) {
      if (!surface.is_triangle_alive(TriangleId(t))) continue;
      for (std::uint32_t v : surface.triangle(TriangleId(t))) {
        if (std::find(check.non_manifold_vertex_examples.begin(), check.non_manifold_vertex_examples.end(), v) !=
            check.non_manifold_vertex_examples.end()) {
          mark(t, kProblemNonManifoldVertex);
        }
      }
    }
  }
  for (std::uint32_t t : check.degenerate_triangle_examples) mark(t, kProblemDegenerate);
  for (std::uint32_t t : check.duplicate_triangle_examples) mark(t, kProblemDuplicate);
  std::vector<std::string> problems;
  if (check.boundary_edge_count > 0) {
    problems.push_back("it is not closed: " + std::to_string(check.boundary_edge_count) +
                       " open edges (of one triangle only), e.g. between vertices " +
                       edge_list(check.boundary_edge_examples));
  }
  if (check.non_manifold_edge_count > 0) {
    problems.push_back(std::to_string(check.non_manifold_edge_count) +
                       " non-manifold edges (of three or more triangles), e.g. between vertices " +
                       edge_list(check.non_manifold_edge_examples));
  }
  if (check.non_manifold_vertex_count > 0) {
    problems.push_back(std::to_string(check.non_manifold_vertex_count) +
                       " non-manifold vertices (where separate fans of triangles meet), e.g. vertices " +
                       id_list(check.non_manifold_vertex_examples));
  }
  if (!check.consistently_oriented) problems.push_back("its triangles are not consistently oriented");
  if (check.degenerate_triangle_count > 0) {
    problems.push_back(std::to_string(check.degenerate_triangle_count) + " degenerate (zero-area) triangles, e.g. triangles " +
                       id_list(check.degenerate_triangle_examples));
  }
  if (check.duplicate_triangle_count > 0) {
    problems.push_back(std::to_string(check.duplicate_triangle_count) +
                       " duplicate triangles (the same three vertices as another), e.g. triangles " +
                       id_list(check.duplicate_triangle_examples));
  }
  const SelfIntersectionReport crossings = find_self_intersections(surface, kListedPairs);
  for (const auto& [a, b] : crossings.pairs) {
    mark(a, kProblemSelfIntersection);
    mark(b, kProblemSelfIntersection);
  }
  if (crossings.intersecting_pair_count > 0) {
    std::string pairs;
    for (std::size_t i = 0; i < crossings.pairs.size() && i < kReportedPairs; ++i) {
      pairs += (pairs.empty() ? "" : ", ") + std::to_string(crossings.pairs[i].first) + " and " +
               std::to_string(crossings.pairs[i].second);
    }
    problems.push_back(std::to_string(crossings.intersecting_pair_count) +
                       " pairs of intersecting triangles, e.g. triangles " + pairs);
  }
  if (!problems.empty()) {
    std::string message = "surface cannot be tetrahedralized: ";
    for (std::size_t i = 0; i < problems.size(); ++i) message += (i ? "; " : "") + problems[i];
    std::vector<SurfaceRejectedError::Triangle> offending;
    for (std::uint32_t t = 0; t < problems_of.size(); ++t) {
      if (problems_of[t] != 0) offending.push_back({t, problems_of[t]});
    }
    throw SurfaceRejectedError(message, std::move(offending));
  }
  if (!check.outward) {
    logger.warning("surface is not oriented outwards (a closed component has negative volume); meshing anyway");
  }
}

// The live triangles with the referenced vertices renumbered densely in slot order.
TetGenInput make_input(const SurfaceMesh& surface, std::vector<std::uint32_t>& input_triangle_ids,
                       const std::vector<double>& surface_sizes) {
  TetGenInput input;
  std::vector<std::uint32_t> renumbered(surface.vertex_slot_count(), SurfaceMesh::kNoVertex);
  for (std::uint32_t t = 0; t < surface.triangle_slot_count(); ++t) {
    if (!surface.is_triangle_alive(TriangleId(t))) continue;
    for (std::uint32_t v : surface.triangle(TriangleId(t))) renumbered[v] = 0;
  }
  for (std::uint32_t v = 0; v < surface.vertex_slot_count(); ++v) {
    if (renumbered[v] == SurfaceMesh::kNoVertex) continue;
    renumbered[v] = static_cast<std::uint32_t>(input.points.size());
    input.points.push_back(surface.position(VertexId(v)));
    if (!surface_sizes.empty()) input.point_sizes.push_back(surface_sizes[v]);
  }
  for (std::uint32_t t = 0; t < surface.triangle_slot_count(); ++t) {
    if (!surface.is_triangle_alive(TriangleId(t))) continue;
    const auto v = surface.triangle(TriangleId(t));
    input.triangles.push_back({renumbered[v[0]], renumbered[v[1]], renumbered[v[2]]});
    input.triangle_labels.push_back(surface.label(TriangleId(t)));
    input_triangle_ids.push_back(t);
  }
  return input;
}

// Checks that TetGen kept the surface and gives its output our conventions: the surface
// points first and unchanged, the boundary triangles as the input triangles (their
// order, orientation and labels), positive tetrahedra.  Region labels stay TetGen's
// subdomain numbers (see label_regions).
TetMesh adopt_tetgen_output(TetMesh raw, const TetGenInput& input, const std::vector<std::uint32_t>& triangle_ids,
                            const std::string& switches, const Logger& logger) {
  auto slot = [&](std::uint32_t t) { return std::to_string(triangle_ids[t]); };
  const std::string who = "TetGen (switches \"" + switches + "\")";
  const std::size_t surface_points = input.points.size();
  if (raw.tetrahedra.empty()) {
    throw Error(who + " returned no tetrahedra: the surface encloses no volume TetGen could find (is it closed?)");
  }
  if (raw.points.size() < surface_points) {
    throw Error(who + " returned " + std::to_string(raw.points.size()) + " points for a surface of " +
                std::to_string(surface_points));
  }
  for (std::size_t i = 0; i < surface_points; ++i) {
    if (!(raw.points[i] == input.points[i])) {
      throw Error(who + " moved or renumbered surface point " + std::to_string(i));
    }
  }

  // Every TetGen boundary face must be one input triangle, and every input triangle must
  // come back once: then -Y held and no Steiner point landed on the surface.
  std::vector<std::pair<std::array<std::uint32_t, 3>, std::uint32_t>> by_vertices(input.triangles.size());
  for (std::uint32_t t = 0; t < input.triangles.size(); ++t) {
    by_vertices[t] = {input.triangles[t], t};
    std::sort(by_vertices[t].first.begin(), by_vertices[t].first.end());
  }
  std::sort(by_vertices.begin(), by_vertices.end());
  std::vector<char> returned(input.triangles.size(), 0);
  for (std::size_t f = 0; f < raw.boundary_triangles.size(); ++f) {
    std::array<std::uint32_t, 3> key = raw.boundary_triangles[f];
    std::sort(key.begin(), key.end());
    const auto found = std::lower_bound(by_vertices.begin(), by_vertices.end(), std::make_pair(key, 0u));
    if (found == by_vertices.end() || found->first != key) {
      throw Error(who + " changed the surface: its boundary face (" + std::to_string(key[0]) + ", " +
                  std::to_string(key[1]) + ", " + std::to_string(key[2]) + ") is not a surface triangle");
    }
    const std::uint32_t t = found->second;
    if (returned[t]++) throw Error(who + " returned surface triangle " + slot(t) + " twice");
    if (raw.boundary_labels[f] != input.triangle_labels[t]) {
      throw Error(who + " returned surface triangle " + slot(t) + " with marker " +
                  std::to_string(raw.boundary_labels[f]) + " instead of its label " + std::to_string(input.triangle_labels[t]));
    }
  }
  const auto missing = std::find(returned.begin(), returned.end(), 0);
  if (missing != returned.end()) {
    throw Error(who + " lost surface triangle " + slot(static_cast<std::uint32_t>(missing - returned.begin())) +
                " (it is not a boundary face of the volume)");
  }
  raw.boundary_triangles = input.triangles;
  raw.boundary_labels = input.triangle_labels;

  // TetGen 1.5 lists tetrahedra with det[p1-p0, p2-p0, p3-p0] > 0, our convention; the
  // check is per tetrahedron so that a rounding-level sliver is oriented by the same
  // floating-point volume that validate() and the solvers compute.
  std::size_t flipped = 0;
  for (auto& tet : raw.tetrahedra) {
    if (tetrahedron_signed_volume(raw.points[tet[0]], raw.points[tet[1]], raw.points[tet[2]], raw.points[tet[3]]) < 0.0) {
      std::swap(tet[2], tet[3]);
      ++flipped;
    }
  }
  if (flipped > 0) logger.debug("turned " + std::to_string(flipped) + " negatively oriented TetGen tetrahedra around");

  return raw;
}

// TetGen cannot refine next to the kept surface (see VolumeOptions); say so when it shows.
void warn_about_unmet_bounds(const TetQualityReport& quality, const VolumeOptions& options, const Logger& logger) {
  if (options.quality > 0.0 && quality.max_radius_edge_ratio > options.quality) {
    logger.warning("the largest radius-edge ratio is " + number_text(quality.max_radius_edge_ratio) +
                   ", above the bound " + number_text(options.quality) +
                   " (TetGen may not split tetrahedra that rest on coarse surface triangles)");
  }
  if (options.quality > 0.0 && options.min_dihedral_deg > 0.0 && quality.min_dihedral_deg < options.min_dihedral_deg) {
    logger.info("the smallest dihedral angle is " + number_text(quality.min_dihedral_deg) + " degrees, below the target " +
                number_text(options.min_dihedral_deg));
  }
  if (options.max_volume_mm3 > 0.0 && quality.max_volume_mm3 > options.max_volume_mm3) {
    logger.warning("the largest tetrahedron has " + number_text(quality.max_volume_mm3) + " mm³, above the bound " +
                   number_text(options.max_volume_mm3) +
                   " mm³ (TetGen may not split tetrahedra that rest on coarse surface triangles)");
  }
}

}  // namespace

std::vector<double> mean_incident_edge_lengths(const SurfaceMesh& surface) {
  std::vector<double> length_sum(surface.vertex_slot_count(), 0.0);
  std::vector<std::uint32_t> edge_count(surface.vertex_slot_count(), 0);
  for (std::uint32_t t = 0; t < surface.triangle_slot_count(); ++t) {
    if (!surface.is_triangle_alive(TriangleId(t))) continue;
    const auto v = surface.triangle(TriangleId(t));
    for (int i = 0; i < 3; ++i) {
      // Each interior edge is seen from both of its triangles, a boundary edge once: both ends
      // count it the same number of times, so the mean is still over the vertex's edges.
      const double length = distance(surface.position(VertexId(v[i])), surface.position(VertexId(v[(i + 1) % 3])));
      for (std::uint32_t end : {v[i], v[(i + 1) % 3]}) {
        length_sum[end] += length;
        edge_count[end] += 1;
      }
    }
  }
  for (std::uint32_t v = 0; v < length_sum.size(); ++v) {
    length_sum[v] = edge_count[v] > 0 ? length_sum[v] / edge_count[v] : 0.0;
  }
  return length_sum;
}

TetMesh tetrahedralize_surface(const SurfaceMesh& surface, const VolumeOptions& options, VolumeReport* report,
                               const Logger& logger) {
  const Stopwatch stopwatch;
  check_options(options);
  if (surface.triangle_count() < 4) {
    throw Error("surface cannot be tetrahedralized: it has " + std::to_string(surface.triangle_count()) +
                " triangles (a closed surface needs at least 4)");
  }
  if (!options.surface_sizes.empty()) check_surface_sizes(surface, options.surface_sizes);
  if (options.preflight) preflight(surface, logger);
  // A volume bound far below the mesh's size asks for more tetrahedra than memory holds: TetGen
  // grew by about 47 MB/s until the timeout (a probe's max_volume of 1e-9 mm³). The enclosed
  // volume over the bound is a lower bound of the count; refused above kMostTetrahedra.
  if (options.max_volume_mm3 > 0.0) {
    double enclosed = 0.0;
    for (std::uint32_t t = 0; t < surface.triangle_slot_count(); ++t) {
      if (!surface.is_triangle_alive(TriangleId(t))) continue;
      const auto v = surface.triangle(TriangleId(t));
      enclosed += tetrahedron_signed_volume(Vector3{}, surface.position(VertexId(v[0])), surface.position(VertexId(v[1])),
                                            surface.position(VertexId(v[2])));
    }
    const double at_least = std::fabs(enclosed) / options.max_volume_mm3;
    if (at_least > kMostTetrahedra) {
      throw Error("a tetrahedron volume bound (max_volume) of " + number_text(options.max_volume_mm3) + " mm³ asks for at least " +
                  number_text(at_least) + " tetrahedra in the " + number_text(std::fabs(enclosed)) + " mm³ enclosed, more than the " +
                  number_text(kMostTetrahedra) + " this stage makes; give a larger bound");
    }
  }

  // The size field needs interior points to carry it, which only quality refinement makes.
  const bool graded = options.gradation > 0.0 && options.quality > 0.0;
  if (options.gradation > 0.0 && !graded) logger.info("volume gradation ignored: quality refinement is off (quality 0)");
  std::vector<double> slot_sizes =
      graded ? (options.surface_sizes.empty() ? mean_incident_edge_lengths(surface) : options.surface_sizes) : std::vector<double>{};
  std::size_t sizes_raised = 0;
  if (graded && !options.surface_sizes.empty()) {
    sizes_raised = raise_sizes_to_the_surface(surface, slot_sizes);
    if (sizes_raised > 0) {
      logger.warning("volume: " + std::to_string(sizes_raised) +
                     " surface sizes were below a quarter of their vertex's shortest edge; raised to it (the surface is kept as it is)");
    }
  }

  std::vector<std::uint32_t> triangle_ids;
  TetGenInput input = make_input(surface, triangle_ids, slot_sizes);
  std::string switches = make_switches(options, graded);
  std::string graded_abandoned;
  double tetgen_seconds = 0.0;
  double first_pass_seconds = 0.0;
  std::size_t background_point_count = 0;
  TetMesh raw;
  if (graded) {
    // First run: TetGen's own quality mesh, whose points carry the grown size field.
    VolumeOptions first = options;
    first.min_dihedral_deg = 0.0;
    first.optimization_level = 2;
    first.max_volume_mm3 = 0.0;
    const std::string first_switches = make_switches(first, false);
    logger.info("tetrahedralizing " + std::to_string(input.triangles.size()) + " triangles with TetGen -" + first_switches +
                " for the background of the size field");
    TetGenInput unsized = input;
    unsized.point_sizes.clear();
    const Stopwatch first_stopwatch;
    const TetMesh background = adopt_tetgen_output(
        volume_detail::run_tetgen(unsized, first_switches, options.timeout_seconds), input, triangle_ids, first_switches, logger);
    first_pass_seconds = first_stopwatch.seconds();
    volume_detail::SizeField field = volume_detail::grow_size_field(background, input.point_sizes, options.gradation);
    if (options.max_volume_mm3 > 0.0) {
      // -m refuses splits closer to a point than its size, so sizes larger than the volume
      // bound allows would keep TetGen from meeting it: cap them at the edge of the regular
      // tetrahedron of that volume (V = h³ / (6·sqrt 2)), with a margin for irregular shapes.
      const double largest = kVolumeCapMargin * std::cbrt(6.0 * std::sqrt(2.0) * options.max_volume_mm3);
      for (double& size : field.sizes) size = std::min(size, largest);
      for (double& size : input.point_sizes) size = std::min(size, largest);
    }
    background_point_count = background.points.size();
    logger.info("size field grown with gradation " + number_text(options.gradation) + " over " +
                std::to_string(background.points.size()) + " points; tetrahedralizing again with TetGen -" + switches);
    const Stopwatch second_stopwatch;
    try {
      raw = volume_detail::run_tetgen(input, switches, options.timeout_seconds, {&background, &field.sizes});
    } catch (const volume_detail::TetGenAborted& aborted) {
      // TetGen 1.5's point location asserts on some exactly coplanar configurations that only
      // the sized run's Steiner points reach (measured: the MNI brain's computational mesh at
      // 0.1%, "scoutpoint: ori4 != 0"). The same quality bounds without the size field is a valid
      // mesh; the grading is what is lost, and the report and the log say so.
      graded_abandoned = aborted.what();
      switches = make_switches(options, false);
      logger.warning(std::string("the graded TetGen run aborted; meshing again without the size field (-") + switches +
                  "): the tetrahedra keep the quality bounds but are not graded. " + aborted.what());
      raw = volume_detail::run_tetgen(input, switches, options.timeout_seconds);
    }
    tetgen_seconds = first_pass_seconds + second_stopwatch.seconds();
  } else {
    logger.info("tetrahedralizing " + std::to_string(input.triangles.size()) + " triangles with TetGen -" + switches);
    const Stopwatch tetgen_stopwatch;
    raw = volume_detail::run_tetgen(input, switches, options.timeout_seconds);
    tetgen_seconds = tetgen_stopwatch.seconds();
  }
  TetMesh mesh = adopt_tetgen_output(std::move(raw), input, triangle_ids, switches, logger);
  volume_detail::label_regions(mesh, input, surface, logger);
  volume_detail::SliverRepairReport slivers;
  if (options.repair_slivers && options.quality > 0.0 && options.min_dihedral_deg > 0.0) {
    slivers = volume_detail::repair_slivers(mesh, input.points.size(), options.min_dihedral_deg, options.quality);
    if (slivers.below_target_before > 0) {
      logger.info("sliver repair: " + std::to_string(slivers.below_target_before) + " -> " +
                  std::to_string(slivers.below_target_after) + " tetrahedra below " + number_text(options.min_dihedral_deg) +
                  " degrees, " + std::to_string(slivers.moved_point_count) + " interior points moved");
    }
  }
  if (const std::string problem = mesh.validate(); !problem.empty()) {
    throw Error("TetGen (switches \"" + switches + "\") produced an invalid mesh: " + problem);
  }
  const TetQualityReport quality = measure_tet_quality(mesh);
  warn_about_unmet_bounds(quality, options, logger);
  if (report != nullptr) {
    report->tetgen_switches = switches;
    report->surface_sizes_raised = sizes_raised;
    report->quality = quality;
    report->tetgen_seconds = tetgen_seconds;
    report->first_pass_seconds = first_pass_seconds;
    report->surface_triangle_count = input.triangles.size();
    report->steiner_point_count = mesh.points.size() - input.points.size();
    report->background_point_count = background_point_count;
    report->below_dihedral_target_before = slivers.below_target_before;
    report->below_dihedral_target_after = slivers.below_target_after;
    report->sliver_points_moved = slivers.moved_point_count;
    report->gradation = graded && graded_abandoned.empty() ? options.gradation : 0.0;
    report->graded_run_abort = graded_abandoned;
    report->size_bands.clear();
    if (graded && graded_abandoned.empty() && !input.point_sizes.empty()) {
      const auto [smallest, largest] = std::minmax_element(input.point_sizes.begin(), input.point_sizes.end());
      double sum = 0.0;
      for (double size : input.point_sizes) sum += size;
      report->surface_size_min_mm = *smallest;
      report->surface_size_max_mm = *largest;
      report->surface_size_mean_mm = sum / static_cast<double>(input.point_sizes.size());
      // The finished mesh's own depths and targets, from the same propagation.
      const volume_detail::SizeField field = volume_detail::grow_size_field(mesh, input.point_sizes, options.gradation);
      report->size_bands = volume_detail::measure_size_bands(mesh, field, report->surface_size_mean_mm, kSizeBandCount);
    }
    report->seconds = stopwatch.seconds();
  }
  logger.info("TetGen made " + std::to_string(mesh.tetrahedra.size()) + " tetrahedra on " +
              std::to_string(mesh.points.size()) + " points");
  return mesh;
}

}  // namespace anatomesh
