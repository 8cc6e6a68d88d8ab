// Prints the paper's Table I for given surfaces: np, ne of the input, npg, neg of the geometric
// mesh, ε, time, and the two-sided Hausdorff distance measured independently.
// Usage: simplify_table RELATIVE_EPSILON FILE...   (an image FILE is first turned into the
// surface of all its labels > 0 and smoothed with the project's defaults, as the pipeline does).
// MEASURE=0 in the environment skips the Hausdorff measurement (for profiling the simplifier).
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "anatomesh/extraction/extract_surface.h"
#include "anatomesh/image_io/image_io.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/smoothing/taubin_smoothing.h"
#include "anatomesh/simplification/simplify.h"
#include "anatomesh/verification/hausdorff.h"

int main(int argc, char** argv) {
  using namespace anatomesh;
  if (argc < 3) {
    std::fprintf(stderr, "usage: simplify_table RELATIVE_EPSILON FILE...\n");
    return 2;
  }
  const double relative = std::atof(argv[1]);
  std::printf("| surface | np | ne | epsilon (mm) | npg | neg | time (s) | measured Hausdorff (mm) | refusals (top) |\n|---|---|---|---|---|---|---|---|---|\n");
  for (int i = 2; i < argc; ++i) {
    try {
      const std::string name = argv[i];
      const bool image = name.ends_with(".mhd") || name.ends_with(".mha") || name.ends_with(".nii") || name.ends_with(".nii.gz") ||
                         name.ends_with(".nrrd") || name.ends_with(".nhdr");
      SurfaceMesh mesh;
      if (image) {
        const Image volume = read_image(name);
        ExtractionOptions extraction;
        for (std::int32_t label = 1; label < 256; ++label) extraction.labels.push_back(label);
        mesh = extract_surface(volume, extraction);
        smooth_taubin(mesh, {});
      } else {
        mesh = read_surface(name);
      }
      const SurfaceMesh input = mesh;
      const auto np = mesh.vertex_count(), ne = mesh.triangle_count();
      const int passes = std::getenv("PASSES") ? std::atoi(std::getenv("PASSES")) : 4;
      const SimplifyReport report = simplify(mesh, {.hausdorff_relative = relative, .passes = passes});
      std::size_t top = 0;
      for (std::size_t r = 1; r < report.refusal_counts.size(); ++r) {
        if (report.refusal_counts[r] > report.refusal_counts[top]) top = r;
      }
      const bool measure = !(std::getenv("MEASURE") && std::string(std::getenv("MEASURE")) == "0");
      const HausdorffReport measured = measure ? measure_hausdorff(mesh, input, {.tolerance_mm = report.hausdorff_mm}) : HausdorffReport{};
      std::printf("| %s | %u | %u | %.4g | %zu | %zu | %.2f | %.4g (%.3f eps; out %.3f in %.3f) | %s %zu |\n", argv[i], np, ne,
                  report.hausdorff_mm, report.output_vertex_count, report.output_triangle_count, report.seconds, measured.max_mm,
                  measured.max_mm / report.hausdorff_mm, measured.from_first_max_mm / report.hausdorff_mm,
                  measured.from_second_max_mm / report.hausdorff_mm,
                  std::string(simplify_refusal_name(static_cast<SimplifyRefusal>(top))).c_str(), report.refusal_counts[top]);
    } catch (const std::exception& error) {
      std::printf("| %s | failed: %s |\n", argv[i], error.what());
    }
  }
  return 0;
}
