// Times the metric stage on real surfaces: curvature (jet fits, one per side), sizes, gradation,
// and the total per million vertices, with the size and anisotropy figures of the result.
// Usage: metric_bench [--anisotropic] RELATIVE_EPSILON FILE...   (an image FILE is first turned
// into the surface of all its labels > 0 and smoothed with the project's defaults, as the
// pipeline does). Gradation 1.3, h_min/h_max at their bounding-box defaults.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "bench_input.h"
#include "anatomesh/core/timer.h"
#include "anatomesh/extraction/extract_surface.h"
#include "anatomesh/features/detect_features.h"
#include "anatomesh/image_io/image_io.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/metric/curvature.h"
#include "anatomesh/metric/geometric_metric.h"
#include "anatomesh/metric/metric_operations.h"
#include "anatomesh/smoothing/taubin_smoothing.h"

int main(int argc, char** argv) {
  using namespace anatomesh;
  int first = 1;
  bool anisotropic = false;
  if (argc > 1 && std::strcmp(argv[1], "--anisotropic") == 0) {
    anisotropic = true;
    ++first;
  }
  if (argc < first + 2) {
    std::fprintf(stderr, "usage: metric_bench [--anisotropic] RELATIVE_EPSILON FILE...\n");
    return 2;
  }
  const double relative = std::atof(argv[first]);
  std::printf("| surface | vertices | curvature (s) | metric (s) | gradation (s) | total (s) | s per million vertices | "
              "sizes min-mean-max (mm) | anisotropy mean / max | ridge vertices with sides |\n"
              "|---|---|---|---|---|---|---|---|---|---|\n");
  for (int i = first + 1; i < argc; ++i) {
    try {
      const std::string name = argv[i];
      SurfaceMesh mesh = bench::read_bench_surface(name);
      // The stage's own steps, timed one by one (compute_metric runs the same sequence).
      const double diagonal = mesh.bounding_box_diagonal();
      const Stopwatch total;
      detect_features(mesh, {.ridge_angle_deg = 45.0});
      const Stopwatch curvature_time;
      CurvatureReport curvature_report;
      const CurvatureField curvature = estimate_curvature(mesh, {}, &curvature_report);
      const double curvature_seconds = curvature_time.seconds();
      const Stopwatch metric_time;
      MetricField field = geometric_metric(mesh, curvature, {.hausdorff = relative * diagonal, .h_min = 1e-3 * diagonal,
                                                             .h_max = 0.1 * diagonal, .anisotropic = anisotropic});
      const double metric_seconds = metric_time.seconds();
      const GradationReport gradation = grade_metric(mesh, field, 1.3);
      const double total_seconds = total.seconds();
      double size_min = 1e300, size_max = 0.0, size_sum = 0.0, anisotropy_sum = 0.0, anisotropy_max = 0.0;
      for (std::uint32_t v = 0; v < mesh.vertex_slot_count(); ++v) {
        if (!mesh.is_vertex_alive(VertexId(v))) continue;
        const auto range = size_range(field.metrics[v]);
        size_min = std::min(size_min, range[0]);
        size_max = std::max(size_max, range[1]);
        size_sum += range[0];
        anisotropy_sum += range[1] / range[0];
        anisotropy_max = std::max(anisotropy_max, range[1] / range[0]);
      }
      const double n = mesh.vertex_count();
      std::printf("| %s | %u | %.3f | %.3f | %.3f | %.3f | %.2f | %.3g-%.3g-%.3g | %.2f / %.1f | %zu |\n", argv[i], mesh.vertex_count(),
                  curvature_seconds, metric_seconds, gradation.seconds, total_seconds, total_seconds / n * 1e6, size_min,
                  size_sum / n, size_max, anisotropy_sum / n, anisotropy_max, curvature_report.multi_side_vertex_count);
    } catch (const std::exception& error) {
      std::printf("| %s | failed: %s |\n", argv[i], error.what());
    }
  }
  return 0;
}
