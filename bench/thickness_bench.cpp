// Times the independent check of the smoothing's thickness bound (measure_thickness_kept)
// between a surface and its smoothed copy (same vertices and triangles), and prints what it
// measured, so that a change to the check can be shown to give the same figures in less time.
// Usage: thickness_bench BEFORE AFTER [REPEATS]   (the bound's fraction is the default 0.5)
#include <cstdio>
#include <cstdlib>

#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/verification/thickness.h"

int main(int argc, char** argv) {
  using namespace anatomesh;
  if (argc < 3) {
    std::fprintf(stderr, "usage: thickness_bench BEFORE AFTER [REPEATS]\n");
    return 2;
  }
  try {
    const SurfaceMesh before = read_surface(argv[1]);
    const SurfaceMesh after = read_surface(argv[2]);
    const int repeats = argc > 3 ? std::atoi(argv[3]) : 1;
    std::printf("| run | thin vertices | max inward ratio | over bound | first percentile width ratio | thinnest before (mm) | thinnest after (mm) | time (s) |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    for (int run = 0; run < repeats; ++run) {
      const ThicknessReport report = measure_thickness_kept(before, after, {.fraction = 0.5});
      std::printf("| %d | %zu | %.12g | %zu | %.12g | %.12g | %.12g | %.3f |\n", run + 1, report.thin_vertex_count, report.max_inward_ratio,
                  report.vertices_over_bound, report.first_percentile_width_ratio, report.thinnest_before_mm, report.thinnest_after_mm,
                  report.seconds);
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "thickness_bench: %s\n", error.what());
    return 1;
  }
  return 0;
}
