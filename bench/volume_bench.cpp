// Tets per second of the volume stage on real surfaces: TetGen alone (one run, gradation 0)
// against the graded CFD mesh (two runs, size field, sliver repair), with the quality figures.
// Open surfaces (the left atrium) are capped first, as volume.cap_open_ends does.
// Usage: volume_bench [GRADATION] FILE...   (GRADATION defaults to 1.3)
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "anatomesh/core/timer.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/verification/surface_check.h"
#include "anatomesh/volume/cap_open_ends.h"
#include "anatomesh/volume/tetrahedralize.h"

int main(int argc, char** argv) {
  using namespace anatomesh;
  int first = 1;
  double gradation = 1.3;
  if (argc > 1) {
    char* end = nullptr;
    const double value = std::strtod(argv[1], &end);
    if (end != argv[1] && *end == '\0') {
      gradation = value;
      ++first;
    }
  }
  if (argc <= first) {
    std::fprintf(stderr, "usage: volume_bench [GRADATION] FILE...\n");
    return 2;
  }
  std::printf("| surface | triangles | caps | run | tetrahedra | points | TetGen (s) | total (s) | tets/s | "
              "min dihedral (deg) | max radius-edge | slivers repaired |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int i = first; i < argc; ++i) {
    const std::string name = argv[i];
    const std::string base = name.substr(name.find_last_of('/') + 1);
    try {
      SurfaceMesh surface = read_surface(name);
      CapReport caps;
      if (!check_surface(surface).closed) surface = cap_open_ends(surface, 1, &caps);
      for (const double run_gradation : {0.0, gradation}) {
        VolumeReport report;
        const Stopwatch stopwatch;
        VolumeOptions options;
        options.gradation = run_gradation;
        try {
          tetrahedralize_surface(surface, options, &report);
        } catch (const std::exception& error) {
          std::printf("| %s | %u | %zu | %s | refused: %.120s |\n", base.c_str(), surface.triangle_count(), caps.caps.size(),
                      run_gradation > 0 ? "graded" : "TetGen alone", error.what());
          break;
        }
        const double seconds = stopwatch.seconds();
        char run[64];
        std::snprintf(run, sizeof(run), run_gradation > 0 ? "graded G=%g" : "TetGen alone", run_gradation);
        std::printf("| %s | %u | %zu | %s | %zu | %zu | %.2f | %.2f | %.0f | %.2f | %.3f | %zu -> %zu |\n", base.c_str(),
                    surface.triangle_count(), caps.caps.size(), run, report.quality.tetrahedron_count,
                    report.quality.point_count, report.tetgen_seconds, seconds,
                    static_cast<double>(report.quality.tetrahedron_count) / seconds, report.quality.min_dihedral_deg,
                    report.quality.max_radius_edge_ratio, report.below_dihedral_target_before,
                    report.below_dihedral_target_after);
        std::fflush(stdout);
      }
    } catch (const std::exception& error) {
      std::printf("| %s | error: %.160s |\n", base.c_str(), error.what());
    }
  }
  return 0;
}
