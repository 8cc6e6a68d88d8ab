// Times the independent two-sided Hausdorff measurement (the check every simplify and remesh
// stage runs) between two surfaces, and prints what it measured, so that a change to the
// measurement can be shown to give the same figures in less time.
// Usage: hausdorff_bench FIRST SECOND TOLERANCE_MM [REPEATS]
//   SPACING=MM sets the sample spacing (default a quarter of the tolerance, coarsened to the
//   sample budget); BUDGET=N the samples per side (default the library's).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/verification/hausdorff.h"

int main(int argc, char** argv) {
  using namespace anatomesh;
  if (argc < 4) {
    std::fprintf(stderr, "usage: hausdorff_bench FIRST SECOND TOLERANCE_MM [REPEATS]\n");
    return 2;
  }
  try {
    const SurfaceMesh first = read_surface(argv[1]);
    const SurfaceMesh second = read_surface(argv[2]);
    HausdorffOptions options;
    options.tolerance_mm = std::atof(argv[3]);
    if (const char* spacing = std::getenv("SPACING")) options.sample_spacing_mm = std::atof(spacing);
    if (const char* budget = std::getenv("BUDGET")) options.max_samples_per_side = std::strtoull(budget, nullptr, 10);
    const int repeats = argc > 4 ? std::atoi(argv[4]) : 1;
    std::printf("| run | samples | spacing (mm) | first->second max (mm) | second->first max (mm) | mean (mm) | over tolerance | time (s) |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    for (int run = 0; run < repeats; ++run) {
      const HausdorffReport report = measure_hausdorff(first, second, options);
      std::printf("| %d | %zu | %.4f | %.12g | %.12g | %.12g | %zu | %.3f |\n", run + 1, report.sample_count, report.sample_spacing_mm,
                  report.from_first_max_mm, report.from_second_max_mm, report.mean_mm, report.samples_over_tolerance, report.seconds);
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "hausdorff_bench: %s\n", error.what());
    return 1;
  }
  return 0;
}
