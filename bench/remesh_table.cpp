// Prints the paper's Table II for given surfaces: the geometric mesh (simplified at ε) becomes a
// computational mesh for its geometric metric at the same ε. np, ne in and out, mean quality in
// the metric, mean edge length in the metric, share of unit edges, gradation, time, and the
// checks measured apart from the remesher: two-sided Hausdorff to the geometric mesh, minimum
// quality, self-intersections, per-label area change.
// Usage: remesh_table RELATIVE_EPSILON FILE...   (images become surfaces as in simplify_table)
// ANISOTROPIC=1 remeshes in the anisotropic metric; CORNER_PROXIMITY=1 bounds corner sizes (remesh.corner_proximity); GEOMETRIC=0 remeshes the input as it is;
// SAVE=DIR writes DIR/<argument index>.mesh and .sol, and the geometric mesh as DIR/<argument index>.geometric.mesh. DIAGNOSE_LENGTHS=1 counts the edges shorter
// than 1/√2 or longer than √2 in the output metric by the tags of their ends (s smooth, l on a
// feature line, c corner, j corner where three or more feature lines meet) and the edge's own
// kind (plain, ridge, label interface, boundary). DIAGNOSE_QUALITY=1 lists the triangles below
// 0.3 in the output metric (the table's Q min; the plain shape when isotropic): their quality,
// vertex and edge tags, edge lengths in mm and in the output metric, and centres.
// NORMAL_ANGLE=A sets the remesher's normal cone (default 45°), MIN_QUALITY=Q its quality floor (0.3).
// SIMPLIFY_NORMAL_ANGLE=A, SIMPLIFY_MIN_QUALITY=Q and SIMPLIFY_RIDGE_ANGLE=A set the geometric mesh's θ, quality floor and ridge angle.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <algorithm>
#include <array>
#include <map>
#include <string>

#include "bench_input.h"
#include "anatomesh/core/timer.h"
#include "anatomesh/core/triangle_geometry.h"
#include "anatomesh/metric/metric_operations.h"
#include <cmath>
#include "anatomesh/mesh_io/solution_io.h"
#include "anatomesh/metric/geometric_metric.h"
#include "anatomesh/remeshing/remesh.h"
#include "anatomesh/features/detect_features.h"
#include "anatomesh/simplification/simplify.h"
#include "anatomesh/verification/hausdorff.h"
#include "anatomesh/verification/quality.h"
#include "anatomesh/verification/self_intersection.h"
#include "anatomesh/verification/surface_check.h"

int main(int argc, char** argv) {
  using namespace anatomesh;
  if (argc < 3) {
    std::fprintf(stderr, "usage: remesh_table RELATIVE_EPSILON FILE...\n");
    return 2;
  }
  const double relative = std::atof(argv[1]);
  const bool anisotropic = std::getenv("ANISOTROPIC") && std::string(std::getenv("ANISOTROPIC")) == "1";
  const bool geometric = !(std::getenv("GEOMETRIC") && std::string(std::getenv("GEOMETRIC")) == "0");
  std::printf("| surface | np | ne | epsilon (mm) | np out | ne out | Q mean | Q min | l_M mean | unit edges | gradation (max) | metric+remesh (s) | "
              "Hausdorff (mm) | crossings | label area change | refusals (top) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int i = 2; i < argc; ++i) {
    try {
      SurfaceMesh mesh = bench::read_bench_surface(argv[i]);
      // SIMPLIFY_NORMAL_ANGLE, SIMPLIFY_MIN_QUALITY: the geometric mesh's θ and floor (default the simplifier's).
      SimplifyOptions simplify_options{.hausdorff_relative = relative};
      if (const char* angle = std::getenv("SIMPLIFY_NORMAL_ANGLE")) simplify_options.normal_angle_deg = std::atof(angle);
      if (const char* floor = std::getenv("SIMPLIFY_MIN_QUALITY")) simplify_options.min_quality = std::atof(floor);
      if (const char* ridge = std::getenv("SIMPLIFY_RIDGE_ANGLE")) simplify_options.ridge_angle_deg = std::atof(ridge);
      if (geometric) simplify(mesh, simplify_options);
      if (const char* save = std::getenv("SAVE")) write_surface(mesh, std::string(save) + "/" + std::to_string(i) + ".geometric.mesh");
      mesh.compact();
      const SurfaceMesh input = mesh;
      const SurfaceCheckReport input_check = check_surface(input);
      const auto np = mesh.vertex_count(), ne = mesh.triangle_count();
      const Stopwatch watch;
      MetricOptions metric_options;
      const double metric_factor = std::getenv("METRIC_FACTOR") ? std::atof(std::getenv("METRIC_FACTOR")) : 1.0;
      metric_options.hausdorff_relative = relative * metric_factor;
      // As the remesh stage does: feature lines at remesh.line_tolerance (0.25) x epsilon.
      metric_options.line_hausdorff = 0.25 * relative * mesh.bounding_box_diagonal();
      metric_options.corner_proximity = std::getenv("CORNER_PROXIMITY") && std::string(std::getenv("CORNER_PROXIMITY")) == "1";
      metric_options.anisotropic = anisotropic;
      MetricReport metric_report;
      const MetricField metric = compute_metric(mesh, metric_options, &metric_report);
      RemeshReport report;
      RemeshOptions remesh_options{.hausdorff_relative = relative};
      if (const char* angle = std::getenv("NORMAL_ANGLE")) remesh_options.normal_angle_deg = std::atof(angle);
      if (const char* floor = std::getenv("MIN_QUALITY")) remesh_options.min_quality = std::atof(floor);
      const MetricField result = remesh(mesh, metric, remesh_options, &report, bench::StderrLogger());
      const double seconds = watch.seconds();
      const HausdorffReport distance = measure_hausdorff(mesh, input, {.tolerance_mm = report.hausdorff_mm});
      const SelfIntersectionReport crossings = find_self_intersections(mesh, 10);
      const std::size_t input_crossings = find_self_intersections(input, 10).intersecting_pair_count;
      const SurfaceCheckReport check = check_surface(mesh);
      const auto before = area_per_label(input), after = area_per_label(mesh);
      double worst_area_change = 0.0;
      std::int32_t worst_label = 0;
      for (const auto& [label, area] : before) {
        const double change = std::abs(after.count(label) ? after.at(label) / area - 1.0 : 1.0);
        if (change > worst_area_change) {
          worst_area_change = change;
          worst_label = label;
        }
      }
      if (!before.empty()) std::fprintf(stderr, "%s: worst label %d: area %.4g -> %.4g mm2\n", argv[i], worst_label, before.at(worst_label), after.count(worst_label) ? after.at(worst_label) : 0.0);
      std::size_t top = 0;
      for (std::size_t r = 1; r < report.refusal_counts.size(); ++r) {
        if (report.refusal_counts[r] > report.refusal_counts[top]) top = r;
      }
      const UnitMeshReport& unit = report.output_unit_mesh;
      std::printf("| %s | %u | %u | %.4g | %zu | %zu | %.3f | %.3f | %.3f | %.1f%% | %.2f | %.2f | %.4g (%.2f eps) | %zu (input %zu) | %.3f%% | %s %zu |%s\n", argv[i], np, ne,
                  report.hausdorff_mm, report.output_vertex_count, report.output_triangle_count, unit.mean_quality, unit.min_quality,
                  unit.mean_edge_length, 100.0 * unit.fraction_unit_edges, unit.max_gradation, seconds, distance.max_mm,
                  distance.max_mm / report.hausdorff_mm, crossings.intersecting_pair_count, input_crossings, 100.0 * worst_area_change,
                  std::string(remesh_refusal_name(static_cast<RemeshRefusal>(top))).c_str(), report.refusal_counts[top],
                  (check.euler_characteristic != input_check.euler_characteristic || !check.manifold) ? " TOPOLOGY CHANGED" : "");
      std::fprintf(stderr, "%s: Hausdorff result->input %.4g at (%.4g %.4g %.4g), input->result %.4g mm at (%.4g %.4g %.4g)\n", argv[i],
                   distance.from_first_max_mm, distance.from_first_worst_point.x, distance.from_first_worst_point.y,
                   distance.from_first_worst_point.z, distance.from_second_max_mm, distance.from_second_worst_point.x,
                   distance.from_second_worst_point.y, distance.from_second_worst_point.z);
      std::fprintf(stderr, "%s: remesh %.2f s (support %.2f s), metric %.2f s\n", argv[i], report.seconds, report.support_seconds, metric_report.seconds);
      std::fprintf(stderr, "%s: %d iterations, %zu splits %zu collapses %zu flips %zu relocations; input unit edges %.1f%%, support %.2f s, metric %.2f s\n",
                   argv[i], report.iterations_run, report.split_count, report.collapse_count, report.flip_count, report.relocation_count,
                   100.0 * report.input_unit_mesh.fraction_unit_edges, report.support_seconds, metric_report.seconds);
      std::fprintf(stderr, "%s: repairs: %zu ridge merges (%zu after unlinking flips), %zu caps folded, %zu double cap folds, %zu middle collapses, %zu chord splits\n", argv[i],
                   report.ridge_merge_count, report.unlinked_merge_count, report.cap_fold_count, report.double_cap_fold_count, report.middle_collapse_count,
                   report.chord_split_count);
      std::fprintf(stderr, "  lengths:");
      for (std::size_t b = 0; b < unit.length_histogram.size(); ++b) std::fprintf(stderr, " %zu", unit.length_histogram[b]);
      std::fprintf(stderr, "\n  qualities:");
      for (std::size_t b = 0; b < unit.quality_histogram.size(); ++b) std::fprintf(stderr, " %zu", unit.quality_histogram[b]);
      std::fprintf(stderr, "\n");
      for (std::size_t r = 0; r < report.refusal_counts.size(); ++r)
        std::fprintf(stderr, "  %s %zu", std::string(remesh_refusal_name(static_cast<RemeshRefusal>(r))).c_str(), report.refusal_counts[r]);
      std::fprintf(stderr, "\n");
      if (std::getenv("DIAGNOSE_INPUT")) {
        // Brute force: the input points farthest from the result.
        SurfaceMesh tagged = input;
        detect_features(tagged, {});
        int shown = 0;
        for (std::uint32_t t = 0; t < input.triangle_slot_count() && shown < 15; ++t) {
          const auto v = input.triangle(TriangleId(t));
          const Vector3 p[3] = {input.position(VertexId(v[0])), input.position(VertexId(v[1])), input.position(VertexId(v[2]))};
          double worst = 0.0;
          int wi = 0, wj = 0;
          const int n = 16;
          for (int a = 0; a <= n; ++a) {
            for (int b = 0; a + b <= n; ++b) {
              const Vector3 q = p[0] + (double(a) / n) * (p[1] - p[0]) + (double(b) / n) * (p[2] - p[0]);
              double best = 1e300;
              for (std::uint32_t u = 0; u < mesh.triangle_slot_count(); ++u) {
                const auto w = mesh.triangle(TriangleId(u));
                best = std::min(best, squared_distance_to_triangle(q, mesh.position(VertexId(w[0])), mesh.position(VertexId(w[1])), mesh.position(VertexId(w[2]))));
              }
              if (best > worst) { worst = best; wi = a; wj = b; }
            }
          }
          worst = std::sqrt(worst);
          if (worst > 1.01 * report.hausdorff_mm) {
            std::fprintf(stderr, "  input triangle %u worst %.3f eps at (%d,%d)/16, vertex tags %d %d %d, edge tags %d %d %d, longest edge %.3g mm\n", t, worst / report.hausdorff_mm, wi, wj,
                         tagged.vertex_tags(VertexId(v[0])), tagged.vertex_tags(VertexId(v[1])), tagged.vertex_tags(VertexId(v[2])),
                         tagged.edge_tags(SurfaceMesh::corner(TriangleId(t), 0)), tagged.edge_tags(SurfaceMesh::corner(TriangleId(t), 1)), tagged.edge_tags(SurfaceMesh::corner(TriangleId(t), 2)),
                         std::max({anatomesh::distance(p[0], p[1]), anatomesh::distance(p[1], p[2]), anatomesh::distance(p[2], p[0])}));
            ++shown;
          }
        }
      }
      if (std::getenv("DIAGNOSE_LENGTHS")) {
        // A corner is 'j' where three or more feature edges meet (a junction), else 'c' (a line
        // turning sharply, or ending).
        const auto kind = [&](VertexId v) {
          const std::uint8_t tags = mesh.vertex_tags(v);
          if (!(tags & kVertexCorner)) return (tags & (kVertexRidge | kVertexBoundary)) ? 'l' : 's';
          int feature_edges = 0;
          mesh.for_each_corner_around(v, [&](Corner around) {
            feature_edges += (mesh.edge_tags(SurfaceMesh::prev(around)) & kFeatureEdgeTags) != 0;
            if (!mesh.opposite(SurfaceMesh::next(around)).valid()) feature_edges += 1;
          });
          return feature_edges >= 3 ? 'j' : 'c';
        };
        std::map<std::string, std::array<std::size_t, 2>> counts;  // short, long
        for (std::uint32_t c = 0; c < 3 * mesh.triangle_slot_count(); ++c) {
          const Corner corner(c);
          if (!mesh.is_triangle_alive(SurfaceMesh::triangle_of(corner))) continue;
          const Corner opposite = mesh.opposite(corner);
          if (opposite.valid() && opposite.index() < c) continue;
          const VertexId a = mesh.vertex(SurfaceMesh::next(corner)), b = mesh.vertex(SurfaceMesh::prev(corner));
          const double length = edge_length(mesh.position(a), mesh.position(b), result.metrics[a.index()], result.metrics[b.index()]);
          if (length >= std::sqrt(0.5) && length <= std::sqrt(2.0)) continue;
          const char kind_a = kind(a), kind_b = kind(b);
          std::string key{std::min(kind_a, kind_b), std::max(kind_a, kind_b)};
          const std::uint8_t edge_tags = mesh.edge_tags(corner);
          key += !(edge_tags & kFeatureEdgeTags) ? " plain" : (edge_tags & kEdgeLabelInterface) ? " interface" : (edge_tags & kEdgeBoundary) ? " boundary" : " ridge";
          ++counts[key][length > 1.0 ? 1 : 0];
        }
        for (const auto& [key, count] : counts) std::fprintf(stderr, "  edges %s: %zu short, %zu long\n", key.c_str(), count[0], count[1]);
      }
      if (std::getenv("DIAGNOSE_QUALITY")) {
        for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
          const auto v = mesh.triangle(TriangleId(t));
          const Vector3 p[3] = {mesh.position(VertexId(v[0])), mesh.position(VertexId(v[1])), mesh.position(VertexId(v[2]))};
          // In the output metric, the quality issue 5 asks for (the plain shape when isotropic).
          const double q = triangle_quality(p[0], p[1], p[2], result.metrics[v[0]], result.metrics[v[1]], result.metrics[v[2]]);
          if (q >= 0.3) continue;
          std::fprintf(stderr, "  bad %u q %.3f tags %d %d %d edges %d %d %d lengths %.4g %.4g %.4g mm, in the metric %.3g %.3g %.3g, at (%.4g %.4g %.4g)\n",
                       t, q, mesh.vertex_tags(VertexId(v[0])),
                       mesh.vertex_tags(VertexId(v[1])), mesh.vertex_tags(VertexId(v[2])), mesh.edge_tags(SurfaceMesh::corner(TriangleId(t), 0)),
                       mesh.edge_tags(SurfaceMesh::corner(TriangleId(t), 1)), mesh.edge_tags(SurfaceMesh::corner(TriangleId(t), 2)),
                       anatomesh::distance(p[1], p[2]), anatomesh::distance(p[2], p[0]), anatomesh::distance(p[0], p[1]),
                       edge_length(p[1], p[2], result.metrics[v[1]], result.metrics[v[2]]),
                       edge_length(p[2], p[0], result.metrics[v[2]], result.metrics[v[0]]),
                       edge_length(p[0], p[1], result.metrics[v[0]], result.metrics[v[1]]), (p[0].x + p[1].x + p[2].x) / 3,
                       (p[0].y + p[1].y + p[2].y) / 3, (p[0].z + p[1].z + p[2].z) / 3);
        }
      }
      if (std::getenv("DIAGNOSE")) {
        // Brute force: the output points (vertices, centres, edge midpoints) farthest from the input.
        const auto distance_to_input = [&](const Vector3& p) {
          double best = 1e300;
          for (std::uint32_t t = 0; t < input.triangle_slot_count(); ++t) {
            const auto v = input.triangle(TriangleId(t));
            best = std::min(best, squared_distance_to_triangle(p, input.position(VertexId(v[0])), input.position(VertexId(v[1])), input.position(VertexId(v[2]))));
          }
          return std::sqrt(best);
        };
        int shown = 0;
        for (std::uint32_t t = 0; t < mesh.triangle_slot_count() && shown < 12; ++t) {
          const auto v = mesh.triangle(TriangleId(t));
          const Vector3 p[3] = {mesh.position(VertexId(v[0])), mesh.position(VertexId(v[1])), mesh.position(VertexId(v[2]))};
          double worst = 0.0;
          int wi = 0, wj = 0;
          const int n = 8;
          for (int a = 0; a <= n; ++a) {
            for (int b = 0; a + b <= n; ++b) {
              const Vector3 q = p[0] + (double(a) / n) * (p[1] - p[0]) + (double(b) / n) * (p[2] - p[0]);
              const double d = distance_to_input(q);
              if (d > worst) { worst = d; wi = a; wj = b; }
            }
          }
          if (worst > 1.01 * report.hausdorff_mm) {
            std::fprintf(stderr, "  triangle %u worst %.3f eps at (%d,%d)/8, vertex tags %d %d %d, longest edge %.3g mm, vertex distances %.2f %.2f %.2f eps\n", t, worst / report.hausdorff_mm, wi, wj,
                         mesh.vertex_tags(VertexId(v[0])), mesh.vertex_tags(VertexId(v[1])), mesh.vertex_tags(VertexId(v[2])),
                         std::max({anatomesh::distance(p[0], p[1]), anatomesh::distance(p[1], p[2]), anatomesh::distance(p[2], p[0])}),
                         distance_to_input(p[0]) / report.hausdorff_mm, distance_to_input(p[1]) / report.hausdorff_mm, distance_to_input(p[2]) / report.hausdorff_mm);
            ++shown;
          }
        }
      }
      if (const char* save = std::getenv("SAVE")) {
        write_surface(mesh, std::string(save) + "/" + std::to_string(i) + ".mesh");
      }
    } catch (const std::exception& error) {
      std::printf("| %s | failed: %s |\n", argv[i], error.what());
    }
  }
  return 0;
}
