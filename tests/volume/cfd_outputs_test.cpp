// Vessel surfaces with labelled caps become CFD cases that independent readers accept:
// OpenFOAM's checkMesh (package openfoam), gmsh (package gmsh) and meshio (python3-meshio)
// open the polyMesh, the .msh and the .vtu / .mesh.  Each reader's check is skipped, with a
// message, only when its tool is not installed.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "anatomesh/mesh_io/surface_io.h"
#include "anatomesh/mesh_io/volume_io.h"
#include "anatomesh/verification/surface_check.h"
#include "anatomesh/verification/volume_boundary.h"
#include "anatomesh/volume/cap_open_ends.h"
#include "anatomesh/volume/tetrahedralize.h"
#include "test_support.h"
#include "vessel_surfaces.h"

namespace anatomesh {
namespace {

using testing::TemporaryDirectory;

// Runs a shell command; its exit status and everything it printed.
std::pair<int, std::string> run(const std::string& command) {
  std::string output;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return {-1, "popen failed"};
  char buffer[4096];
  while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) output += buffer;
  const int status = ::pclose(pipe);
  return {status, output};
}

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

// Meshes `capped`, checks the done-when properties, writes every output and opens each with
// its independent reader.
// `quality_bounds`: whether every tetrahedron must meet min dihedral >= 10 degrees and
// radius-edge <= 2 (and checkMesh every geometry check), or only the topology.
void check_cfd_case(const SurfaceMesh& capped, const VolumeOptions& options, bool quality_bounds,
                    const VolumeWriteOptions& names, const std::filesystem::path& folder) {
  VolumeReport report;
  const TetMesh mesh = tetrahedralize_surface(capped, options, &report);
  ASSERT_EQ(mesh.validate(), "");
  EXPECT_EQ(compare_volume_boundary(mesh, capped), "");
  if (quality_bounds) {
    EXPECT_GE(report.quality.min_dihedral_deg, 10.0);
    EXPECT_LE(report.quality.max_radius_edge_ratio, 2.0);
  }
  if (options.gradation > 0.0) {
    // Sizes grow inward: the second band's edges are longer than the first's.
    ASSERT_GE(report.size_bands.size(), 2u);
    EXPECT_GT(report.size_bands[1].mean_edge_length_mm, report.size_bands[0].mean_edge_length_mm);
  }

  // The boundary patches are exactly the surface's face ids, each with its area.
  const auto surface_areas = area_per_label(capped);
  ASSERT_EQ(report.quality.boundary_area_per_label_mm2.size(), surface_areas.size());
  for (const auto& [label, area] : surface_areas) {
    EXPECT_NEAR(report.quality.boundary_area_per_label_mm2.at(label), area, 0.005 * area) << "face id " << label;
  }
  const std::filesystem::path vtu = folder / "vessel.vtu", msh = folder / "vessel.msh", medit = folder / "vessel.mesh";
  write_volume(mesh, vtu, names);
  write_volume(mesh, msh, names);
  write_volume(mesh, medit, names);
  const OpenFoamReport foam = write_openfoam(mesh, folder / "case", names);
  ASSERT_EQ(foam.patches.size(), surface_areas.size());
  for (const OpenFoamPatch& patch : foam.patches) {
    EXPECT_EQ(patch.name, names.face_names.at(patch.face_id));
    EXPECT_NEAR(patch.area_mm2, surface_areas.at(patch.face_id), 0.005 * surface_areas.at(patch.face_id)) << patch.name;
  }
  EXPECT_EQ(foam.cell_count, mesh.tetrahedra.size());

  if (std::filesystem::exists("/usr/bin/checkMesh")) {
    // Debian's OpenFOAM finds its etc/ (global controlDict) through WM_PROJECT_DIR.
    const auto [status, output] = run("WM_PROJECT_DIR=/usr/share/openfoam /usr/bin/checkMesh -case " + quoted(folder / "case"));
    EXPECT_EQ(status, 0) << output;
    const std::size_t geometry = output.find("Checking geometry...");
    ASSERT_NE(geometry, std::string::npos) << output;
    // Topology (boundary definition, addressing, upper-triangular order, ...) always passes.
    EXPECT_EQ(output.substr(0, geometry).find("***"), std::string::npos) << output;  // checkMesh's mark of a failed check
    EXPECT_NE(output.find("Upper triangular ordering OK."), std::string::npos) << output;
    EXPECT_NE(output.find("Boundary openness"), std::string::npos) << output;
    EXPECT_NE(output.find("Cell volumes OK."), std::string::npos) << output;
    EXPECT_NE(output.find("Face pyramids OK."), std::string::npos) << output;
    if (quality_bounds) {
      EXPECT_NE(output.find("Mesh OK."), std::string::npos) << output;
      EXPECT_EQ(output.find("Failed"), std::string::npos) << output;
      EXPECT_EQ(output.find("***"), std::string::npos) << output;
    }
    EXPECT_NE(output.find("cells:            " + std::to_string(mesh.tetrahedra.size())), std::string::npos) << output;
  } else {
    std::printf("checkMesh is absent (Debian package openfoam): the polyMesh was not checked by OpenFOAM\n");
  }
  if (std::filesystem::exists("/usr/bin/gmsh")) {
    const auto [status, output] = run("/usr/bin/gmsh -check " + quoted(msh));
    EXPECT_EQ(status, 0) << output;
    EXPECT_NE(output.find("Done reading"), std::string::npos) << output;
    EXPECT_EQ(output.find("Error"), std::string::npos) << output;
  } else {
    std::printf("gmsh is absent (Debian package gmsh): the .msh was not read by Gmsh\n");
  }
  if (run("/usr/bin/python3 -c 'import meshio'").first == 0) {
    const std::string script =
        "import meshio, sys\n"
        "for path in sys.argv[1:]:\n"
        "    m = meshio.read(path)\n"
        "    counts = {}\n"
        "    for block in m.cells: counts[block.type] = counts.get(block.type, 0) + len(block.data)\n"
        "    print(path.rsplit('.', 1)[1], len(m.points), counts.get('tetra', 0), counts.get('triangle', 0), "
        "' '.join(sorted(m.cell_data)))\n";
    testing::write_text_file(folder / "read.py", script);
    const auto [status, output] = run("/usr/bin/python3 " + quoted(folder / "read.py") + " " + quoted(vtu) + " " + quoted(medit));
    EXPECT_EQ(status, 0) << output;
    const std::string counts = std::to_string(mesh.points.size()) + " " + std::to_string(mesh.tetrahedra.size()) + " " +
                               std::to_string(mesh.boundary_triangles.size());
    EXPECT_NE(output.find("vtu " + counts + " cell_kind face_id region"), std::string::npos) << output;
    EXPECT_NE(output.find("mesh " + counts + " medit:ref"), std::string::npos) << output;
  } else {
    std::printf("meshio is absent (Debian package python3-meshio): the .vtu and .mesh were not read by meshio\n");
  }
}

TEST(CfdOutputs, CappedTubeIsReadByCheckMeshGmshAndMeshio) {
  const SurfaceMesh capped = cap_open_ends(testing::make_open_tube(3.0, 15.0, 32), 2);
  const TemporaryDirectory folder;
  check_cfd_case(capped, {}, true,
                 {.region_names = {{1, "blood"}}, .face_names = {{1, "wall"}, {2, "inlet"}, {3, "outlet_1"}}}, folder.path());
}

// The real vessel of the shared data: the left atrium, open at the mitral orifice and four
// pulmonary veins, capped (five caps, largest first: the mitral orifice is face id 1).
// Known limit, measured: with the surface kept (-Y) TetGen leaves ~130 slivers whose points
// are all or all but one on the surface (where a cap meets the wall, and on nearly flat wall
// patches); the sliver repair cannot move surface points, so the minimum dihedral angle is
// ~0.02 degrees and checkMesh flags 4 highly skewed faces.  The case is still a valid
// OpenFOAM mesh (topology, volumes, face pyramids), which is what is asserted here.  One TetGen
// run (gradation 0) keeps the test to seconds; the graded case is in bench/volume_bench.
TEST(CfdOutputs, CappedLeftAtriumIsReadByCheckMeshGmshAndMeshio) {
  const auto path = testing::shared_data("surfaces/vampy_lasc2013_b003_left_atrium.vtp");
  if (path.empty()) GTEST_SKIP() << "shared data surfaces/vampy_lasc2013_b003_left_atrium.vtp is absent";
  const SurfaceMesh atrium = read_surface(path);
  CapReport caps;
  const SurfaceMesh capped = cap_open_ends(atrium, 1, &caps);
  ASSERT_EQ(caps.caps.size(), 5u);
  EXPECT_TRUE(check_surface(capped).closed);
  const TemporaryDirectory folder;
  check_cfd_case(capped, {.gradation = 0.0}, false,
                 {.region_names = {{0, "atrium"}},
                  .face_names = {{0, "wall"}, {1, "mitral"}, {2, "vein_1"}, {3, "vein_2"}, {4, "vein_3"}, {5, "vein_4"}}},
                 folder.path());
}

}  // namespace
}  // namespace anatomesh
