// Prints the paper's Table I for given surfaces: np, ne of the input, npg, neg of the geometric
// mesh, ε, time, and the two-sided Hausdorff distance measured independently.
// Usage: simplify_table RELATIVE_EPSILON FILE...   (an image FILE is first turned into the
// surface of all its labels > 0 and smoothed with the project's defaults, as the pipeline does).
// MEASURE=0 in the environment skips the Hausdorff measurement (for profiling the simplifier);
// SAVE=DIR writes each result to DIR/<argument index>.ply; DIAGNOSE=1 prints crossing and sliver
// triangles; VERBOSE=1 prints the simplifier's log (its per-pass times among it); WORST=1 says where
// the result side's measured distance peaks (on an edge or inside a triangle).
#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>

#include "bench_input.h"
#include "anatomesh/core/triangle_geometry.h"
#include "anatomesh/extraction/extract_surface.h"
#include "anatomesh/image_io/image_io.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/smoothing/taubin_smoothing.h"
#include "anatomesh/simplification/simplify.h"
#include "anatomesh/verification/hausdorff.h"
#include "anatomesh/verification/quality.h"
#include "anatomesh/verification/self_intersection.h"

int main(int argc, char** argv) {
  using namespace anatomesh;
  if (argc < 3) {
    std::fprintf(stderr, "usage: simplify_table RELATIVE_EPSILON FILE...\n");
    return 2;
  }
  const double relative = std::atof(argv[1]);
  std::printf("| surface | np | ne | epsilon (mm) | npg | neg | time (s) | measured Hausdorff (mm) | min quality | min angle (deg) | self-intersections | refusals (top) |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int i = 2; i < argc; ++i) {
    try {
      const std::string name = argv[i];
      SurfaceMesh mesh = bench::read_bench_surface(name);
      const SurfaceMesh input = mesh;
      const auto np = mesh.vertex_count(), ne = mesh.triangle_count();
      const int passes = std::getenv("PASSES") ? std::atoi(std::getenv("PASSES")) : 4;
      const SimplifyReport report = simplify(mesh, {.hausdorff_relative = relative, .passes = passes}, bench::StderrLogger());
      std::size_t top = 0;
      for (std::size_t r = 1; r < report.refusal_counts.size(); ++r) {
        if (report.refusal_counts[r] > report.refusal_counts[top]) top = r;
      }
      if (std::getenv("VERBOSE")) {
        std::fprintf(stderr, "refusals:");
        for (std::size_t r = 0; r < report.refusal_counts.size(); ++r)
          std::fprintf(stderr, " %s %zu", std::string(simplify_refusal_name(static_cast<SimplifyRefusal>(r))).c_str(), report.refusal_counts[r]);
        std::fprintf(stderr, "; collapses %zu flips %zu relocations %zu\n", report.collapse_count, report.flip_count, report.relocation_count);
      }
      const bool measure = !(std::getenv("MEASURE") && std::string(std::getenv("MEASURE")) == "0");
      const HausdorffReport measured = measure ? measure_hausdorff(mesh, input, {.tolerance_mm = report.hausdorff_mm}) : HausdorffReport{};
      if (const char* save = std::getenv("SAVE")) write_surface(mesh, std::string(save) + "/" + std::to_string(i) + ".ply");
      const TriangleQualityReport quality = measure_triangle_quality(mesh);
      const SelfIntersectionReport crossing_report = measure ? find_self_intersections(mesh, 20) : SelfIntersectionReport{};
      const std::size_t crossings = crossing_report.intersecting_pair_count;
      if (std::getenv("WORST") && measure) {
        // Where the result's side peaks: the result triangle nearest the worst point found by the
        // dense measurement, and the point's barycentric weights in it (a zero: on an edge).
        const Vector3 worst = measured.from_first_worst_point;
        double nearest = std::numeric_limits<double>::infinity();
        std::uint32_t nearest_triangle = 0;
        for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
          if (!mesh.is_triangle_alive(TriangleId(t))) continue;
          const auto v = mesh.triangle(TriangleId(t));
          const double d = squared_distance_to_triangle(worst, mesh.position(VertexId(v[0])), mesh.position(VertexId(v[1])), mesh.position(VertexId(v[2])));
          if (d < nearest) {
            nearest = d;
            nearest_triangle = t;
          }
        }
        const auto v = mesh.triangle(TriangleId(nearest_triangle));
        const Vector3 a = mesh.position(VertexId(v[0])), b = mesh.position(VertexId(v[1])), c = mesh.position(VertexId(v[2]));
        const double twice_area = norm(cross(b - a, c - a));
        std::fprintf(stderr, "%s: result side's worst point %.3f eps, in triangle %u at weights %.3f %.3f %.3f, edges %.3g %.3g %.3g mm, vertex tags %d %d %d\n",
                     argv[i], measured.from_first_max_mm / report.hausdorff_mm, nearest_triangle, norm(cross(c - b, worst - b)) / twice_area,
                     norm(cross(a - c, worst - c)) / twice_area, norm(cross(b - a, worst - a)) / twice_area, distance(b, c), distance(c, a), distance(a, b),
                     mesh.vertex_tags(VertexId(v[0])), mesh.vertex_tags(VertexId(v[1])), mesh.vertex_tags(VertexId(v[2])));
      }
      if (std::getenv("DIAGNOSE")) {
        std::size_t bad = 0, bad_on_features = 0;
        for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
          if (!mesh.is_triangle_alive(TriangleId(t))) continue;
          const auto v = mesh.triangle(TriangleId(t));
          const Vector3 a = mesh.position(VertexId(v[0])), b = mesh.position(VertexId(v[1])), c = mesh.position(VertexId(v[2]));
          const double q = 4.0 * std::sqrt(3.0) * 0.5 * norm(cross(b - a, c - a)) / (squared_norm(b - a) + squared_norm(c - b) + squared_norm(a - c));
          if (q >= 0.1) continue;
          ++bad;
          {
            std::fprintf(stderr, "bad q=%.3f", q);
            for (int k = 0; k < 3; ++k) {
              const Vector3 p0 = mesh.position(VertexId(v[k])), p1 = mesh.position(VertexId(v[(k + 1) % 3])),
                            p2 = mesh.position(VertexId(v[(k + 2) % 3]));
              const double angle = std::acos(std::clamp(dot(normalized(p1 - p0), normalized(p2 - p0)), -1.0, 1.0)) * 180.0 / M_PI;
              std::fprintf(stderr, " | v%u tags %u angle %.2f edge-to-next %.3g tags %u", v[k], mesh.vertex_tags(VertexId(v[k])), angle,
                           norm(p1 - p0), mesh.edge_tags(SurfaceMesh::corner(TriangleId(t), (k + 2) % 3)));
            }
            std::fprintf(stderr, "\n");
          }
          int feature_vertices = 0;
          for (int k = 0; k < 3; ++k) feature_vertices += (mesh.vertex_tags(VertexId(v[k])) & (kVertexRidge | kVertexCorner | kVertexNonManifold | kVertexBoundary)) != 0;
          bad_on_features += feature_vertices >= 2;
        }
        std::fprintf(stderr, "triangles below quality 0.1: %zu, with two or more feature vertices: %zu\n", bad, bad_on_features);
        for (auto [first, second] : crossing_report.pairs) {
          for (std::uint32_t t : {first, second}) {
            const auto v = mesh.triangle(TriangleId(t));
            std::fprintf(stderr, "T %u", t);
            for (int k = 0; k < 3; ++k) {
              const Vector3 p = mesh.position(VertexId(v[k]));
              std::fprintf(stderr, " %u %.17g %.17g %.17g", v[k], p.x, p.y, p.z);
            }
            std::fprintf(stderr, "\n");
          }
        }
      }
      std::printf("| %s | %u | %u | %.4g | %zu | %zu | %.2f | %.4g (%.3f eps; out %.3f in %.3f) | %.3f | %.2f | %zu | %s %zu |\n", argv[i], np, ne,
                  report.hausdorff_mm, report.output_vertex_count, report.output_triangle_count, report.seconds, measured.max_mm,
                  measured.max_mm / report.hausdorff_mm, measured.from_first_max_mm / report.hausdorff_mm,
                  measured.from_second_max_mm / report.hausdorff_mm, quality.min_quality, quality.min_angle_deg, crossings,
                  std::string(simplify_refusal_name(static_cast<SimplifyRefusal>(top))).c_str(), report.refusal_counts[top]);
    } catch (const std::exception& error) {
      std::printf("| %s | failed: %s |\n", argv[i], error.what());
    }
  }
  return 0;
}
