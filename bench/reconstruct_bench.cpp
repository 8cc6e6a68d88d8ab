// Prints a table of point-cloud reconstructions: for each method and grid cell, the points used,
// triangles, holes, time and the two-sided Hausdorff distance to a reference surface.
//   reconstruct_bench POINTS REFERENCE [GRID_CELL...]
// e.g. reconstruct_bench ../shared/data/pointclouds/bunny_scans_merged_points.ply
//                        ../shared/data/surfaces/stanford_bunny_zipper.ply 0 0.0005 0.001 0.002
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include "anatomesh/core/error.h"
#include "anatomesh/core/timer.h"
#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/reconstruction/reconstruct.h"
#include "anatomesh/verification/hausdorff.h"
#include "anatomesh/verification/surface_check.h"

int main(int argc, char** argv) {
  using namespace anatomesh;
  if (argc < 3) {
    std::cerr << "usage: reconstruct_bench POINTS REFERENCE [GRID_CELL...]\n";
    return 2;
  }
  try {
    const PointCloud cloud = read_point_cloud(argv[1]);
    const SurfaceMesh reference = read_surface(argv[2]);
    const double diagonal = reference.bounding_box_diagonal();
    std::vector<double> cells;
    for (int i = 3; i < argc; ++i) cells.push_back(std::stod(argv[i]));
    if (cells.empty()) cells = {0.0};
    std::cout << "| method | grid cell | points used | triangles | holes (filled) | closed | time (s) | Hausdorff | % of diagonal | "
                 "mean | samples over 1% |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto method : {ReconstructionMethod::kAdvancingFront, ReconstructionMethod::kScaleSpace, ReconstructionMethod::kPoisson}) {
      for (const double cell : cells) {
        for (const bool fill : {false, true}) {
          if (method == ReconstructionMethod::kPoisson && fill) continue;  // closed already
          ReconstructionReport report;
          const Stopwatch time;
          const SurfaceMesh mesh = reconstruct_surface(cloud, {.method = method, .grid_cell_mm = cell, .fill_holes = fill}, &report);
          const double seconds = time.seconds();
          const HausdorffReport distance = measure_hausdorff(mesh, reference, {.tolerance_mm = 0.01 * diagonal});
          std::cout << "| " << reconstruction_method_name(method) << " | " << cell << " | " << report.points_used << " | "
                    << report.triangles << " | " << report.holes.size() << " (" << report.holes_filled << ") | "
                    << (check_surface(mesh).closed ? "yes" : "no") << " | " << std::setprecision(3) << seconds << " | "
                    << distance.max_mm << " | " << 100.0 * distance.max_mm / diagonal << " | " << distance.mean_mm << " | "
                    << 100.0 * distance.fraction_over_tolerance << "% |" << std::setprecision(6) << std::endl;
        }
      }
    }
  } catch (const Error& error) {
    std::cerr << "reconstruct_bench: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
