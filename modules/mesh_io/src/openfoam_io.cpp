// OpenFOAM polyMesh writer (the ASCII format of OpenFOAM's user guide, §5.1 "Mesh
// description"): every tetrahedron a cell, every triangle shared by two cells an internal face,
// every outer triangle a boundary face of the patch of its face id, plus one cellZone per region
// and one faceZone per face id on internal faces (a shell or interface inside the volume).
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <system_error>

#include "anatomesh/mesh_io/atomic_file.h"
#include "anatomesh/mesh_io/volume_io.h"
#include "temporary_registry.h"
#include "text_io.h"

namespace anatomesh {
namespace {

using namespace mesh_io_detail;

// The faces of a positively oriented tetrahedron (det[p1-p0, p2-p0, p3-p0] > 0) with their
// normals (right-hand rule) pointing out of it, face k opposite corner k: OpenFOAM wants a
// face's normal to point out of its owner cell.
constexpr std::array<std::array<int, 3>, 4> kOutwardFaces = {{{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}}};

struct TetFace {
  std::array<std::uint32_t, 3> key;  // sorted vertices
  std::uint32_t tetrahedron;
  std::uint8_t corner;  // the face is opposite this corner
};

struct PolyFace {
  std::array<std::uint32_t, 3> vertices;  // oriented out of the owner
  std::uint32_t owner;
  std::uint32_t neighbour;  // kNone on boundary faces
  std::size_t patch;        // index into the patches, boundary faces only
  std::int32_t face_id = 0;
  bool on_interface = false;  // an internal face that is a boundary triangle: in the faceZone of its face id
};

constexpr std::uint32_t kNone = UINT32_MAX;

// OpenFOAM words: no white space, quotes, braces, parentheses, semicolons or slashes.
void check_word(const std::string& name, const std::string& what, const std::filesystem::path& path) {
  const bool bad = name.empty() || std::any_of(name.begin(), name.end(), [](unsigned char c) {
                     return c <= ' ' || c == '"' || c == '\'' || c == '{' || c == '}' || c == '(' || c == ')' ||
                            c == ';' || c == '/' || c == '\\' || c >= 127;
                   });
  if (bad) fail(path, what + " name '" + name + "' is not an OpenFOAM word (letters, digits, '_', '-', '.'; no spaces)");
}

void append_header(std::string& out, const char* class_name, const char* object, const std::string& note = "") {
  out += "/*--------------------------------*- C++ -*----------------------------------*\\\n"
         "  Written by anatomesh. Coordinates in millimetres (scale with transformPoints).\n"
         "\\*---------------------------------------------------------------------------*/\n"
         "FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       ";
  out += class_name;
  out += ";\n";
  if (!note.empty()) out += "    note        \"" + note + "\";\n";
  out += "    location    \"constant/polyMesh\";\n    object      ";
  out += object;
  out += ";\n}\n\n";
}

std::filesystem::path unique_sibling(const std::filesystem::path& path, const std::string& tag) {
  static std::atomic<unsigned long> counter{0};
  const auto ticks = std::chrono::steady_clock::now().time_since_epoch().count();
  return path.parent_path() / ("." + path.filename().string() + "." + tag + "-" + std::to_string(::getpid()) + "-" +
                               std::to_string(counter++) + "-" + std::to_string(static_cast<unsigned long long>(ticks) % 1000003ULL));
}

std::string dictionary_header(const char* object) {
  return std::string("/*--------------------------------*- C++ -*----------------------------------*\\\n"
                     "  Written by anatomesh so that OpenFOAM's utilities (checkMesh ...) can open the case;\n"
                     "  replace it with your solver's settings.\n"
                     "\\*---------------------------------------------------------------------------*/\n"
                     "FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       dictionary;\n"
                     "    location    \"system\";\n    object      ") +
         object + ";\n}\n\n";
}

// The three system dictionaries every OpenFOAM utility reads when it opens a mesh.
const std::array<std::pair<const char*, const char*>, 3> kSystemDictionaries = {{
    {"controlDict",
     "application     simpleFoam;\nstartFrom       startTime;\nstartTime       0;\nstopAt          endTime;\n"
     "endTime         1;\ndeltaT          1;\nwriteControl    timeStep;\nwriteInterval   1;\n"
     "purgeWrite      0;\nwriteFormat     ascii;\nwritePrecision  12;\nwriteCompression off;\n"
     "timeFormat      general;\ntimePrecision   6;\nrunTimeModifiable false;\n"},
    {"fvSchemes",
     "ddtSchemes { default steadyState; }\ngradSchemes { default Gauss linear; }\n"
     "divSchemes { default none; }\nlaplacianSchemes { default Gauss linear corrected; }\n"
     "interpolationSchemes { default linear; }\nsnGradSchemes { default corrected; }\n"},
    {"fvSolution", "solvers {}\nSIMPLE { nNonOrthogonalCorrectors 0; }\n"},
}};

}  // namespace

OpenFoamReport write_openfoam(const TetMesh& mesh, const std::filesystem::path& case_directory,
                              const VolumeWriteOptions& options) {
  const std::filesystem::path poly_mesh = case_directory / "constant" / "polyMesh";
  const std::filesystem::path& where = poly_mesh;
  if (mesh.tetrahedra.empty()) fail(where, "no tetrahedra");
  if (mesh.region_labels.size() != mesh.tetrahedra.size() || mesh.boundary_labels.size() != mesh.boundary_triangles.size()) {
    fail(where, "label columns do not match the tetrahedra and boundary triangles");
  }
  for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
    const auto& v = mesh.tetrahedra[t];
    for (std::uint32_t p : v) {
      if (p >= mesh.points.size()) fail(where, "tetrahedron " + std::to_string(t) + " references point " + std::to_string(p));
    }
    if (!(tetrahedron_signed_volume(mesh.points[v[0]], mesh.points[v[1]], mesh.points[v[2]], mesh.points[v[3]]) > 0.0)) {
      fail(where, "tetrahedron " + std::to_string(t) + " is not positively oriented (OpenFOAM faces would point inwards)");
    }
  }

  // ----- faces ---------------------------------------------------------------------------
  std::vector<TetFace> tet_faces;
  tet_faces.reserve(4 * mesh.tetrahedra.size());
  for (std::uint32_t t = 0; t < mesh.tetrahedra.size(); ++t) {
    for (std::uint8_t k = 0; k < 4; ++k) {
      const auto& f = kOutwardFaces[k];
      std::array<std::uint32_t, 3> key = {mesh.tetrahedra[t][f[0]], mesh.tetrahedra[t][f[1]], mesh.tetrahedra[t][f[2]]};
      std::sort(key.begin(), key.end());
      tet_faces.push_back({key, t, k});
    }
  }
  std::sort(tet_faces.begin(), tet_faces.end(), [](const TetFace& a, const TetFace& b) {
    return a.key != b.key ? a.key < b.key : a.tetrahedron < b.tetrahedron;
  });
  std::vector<std::pair<std::array<std::uint32_t, 3>, std::int32_t>> boundary;
  boundary.reserve(mesh.boundary_triangles.size());
  for (std::size_t b = 0; b < mesh.boundary_triangles.size(); ++b) {
    auto key = mesh.boundary_triangles[b];
    std::sort(key.begin(), key.end());
    boundary.emplace_back(key, mesh.boundary_labels[b]);
  }
  std::sort(boundary.begin(), boundary.end());

  // Patches: one per face id found on the outside, in face-id order.
  std::map<std::int32_t, std::size_t> patch_of_label;
  std::vector<PolyFace> internal_faces, boundary_faces;
  auto oriented = [&](const TetFace& face) {
    const auto& f = kOutwardFaces[face.corner];
    const auto& tet = mesh.tetrahedra[face.tetrahedron];
    return std::array<std::uint32_t, 3>{tet[f[0]], tet[f[1]], tet[f[2]]};
  };
  for (std::size_t i = 0; i < tet_faces.size();) {
    std::size_t j = i + 1;
    while (j < tet_faces.size() && tet_faces[j].key == tet_faces[i].key) ++j;
    const TetFace& face = tet_faces[i];
    auto name_face = [&] {
      return "(" + std::to_string(face.key[0]) + ", " + std::to_string(face.key[1]) + ", " + std::to_string(face.key[2]) + ")";
    };
    if (j - i > 2) fail(where, "the triangle " + name_face() + " is a face of " + std::to_string(j - i) + " tetrahedra");
    const auto found = std::lower_bound(boundary.begin(), boundary.end(), std::make_pair(face.key, INT32_MIN));
    const bool is_boundary_triangle = found != boundary.end() && found->first == face.key;
    if (j - i == 2) {
      internal_faces.push_back({oriented(face), face.tetrahedron, tet_faces[i + 1].tetrahedron, 0});
      // A triangle of the surface inside the volume (between two regions, or a shell within a
      // region) keeps its face id as a faceZone.
      if (is_boundary_triangle) {
        internal_faces.back().face_id = found->second;
        internal_faces.back().on_interface = true;
      }
    } else {
      if (!is_boundary_triangle) {
        fail(where, "tetrahedron " + std::to_string(face.tetrahedron) + " has the outer face " + name_face() +
                        ", which is not a boundary triangle (it has no face id)");
      }
      patch_of_label.emplace(found->second, 0);
      boundary_faces.push_back({oriented(face), face.tetrahedron, kNone, static_cast<std::size_t>(found->second)});
    }
    i = j;
  }

  OpenFoamReport report;
  std::map<std::string, std::int32_t> label_of_name;
  for (auto& [label, index] : patch_of_label) {
    index = report.patches.size();
    OpenFoamPatch patch;
    patch.face_id = label;
    const auto named = options.face_names.find(label);
    patch.name = named != options.face_names.end() ? named->second : "face_" + std::to_string(label);
    check_word(patch.name, "patch (face id " + std::to_string(label) + ")", where);
    if (const auto [other, inserted] = label_of_name.emplace(patch.name, label); !inserted) {
      fail(where, "face ids " + std::to_string(other->second) + " and " + std::to_string(label) + " are both named '" +
                      patch.name + "'; OpenFOAM patch names must be unique");
    }
    patch.type = patch.name.find("wall") != std::string::npos ? "wall" : "patch";
    report.patches.push_back(patch);
  }
  for (PolyFace& face : boundary_faces) face.patch = patch_of_label.at(static_cast<std::int32_t>(face.patch));
  // OpenFOAM's upper-triangular order: internal faces by owner, then neighbour; boundary
  // faces patch by patch.
  std::sort(internal_faces.begin(), internal_faces.end(), [](const PolyFace& a, const PolyFace& b) {
    return a.owner != b.owner ? a.owner < b.owner : a.neighbour < b.neighbour;
  });
  std::stable_sort(boundary_faces.begin(), boundary_faces.end(), [](const PolyFace& a, const PolyFace& b) {
    return a.patch != b.patch ? a.patch < b.patch : a.owner < b.owner;
  });
  std::size_t start = internal_faces.size();
  for (OpenFoamPatch& patch : report.patches) {
    patch.start_face = start;
    for (const PolyFace& face : boundary_faces) {
      if (&report.patches[face.patch] != &patch) continue;
      ++patch.face_count;
      patch.area_mm2 += 0.5 * norm(cross(mesh.points[face.vertices[1]] - mesh.points[face.vertices[0]],
                                         mesh.points[face.vertices[2]] - mesh.points[face.vertices[0]]));
    }
    start += patch.face_count;
  }
  report.point_count = mesh.points.size();
  report.cell_count = mesh.tetrahedra.size();
  report.internal_face_count = internal_faces.size();
  report.face_count = internal_faces.size() + boundary_faces.size();

  // ----- file texts ------------------------------------------------------------------------
  std::map<std::string, std::string> files;
  {
    std::string& out = files["points"];
    append_header(out, "vectorField", "points");
    append_integer(out, static_cast<std::int64_t>(mesh.points.size()));
    out += "\n(\n";
    for (const Vector3& p : mesh.points) {
      out += '(';
      append_point(out, p);
      out += ")\n";
    }
    out += ")\n";
  }
  {
    std::string& faces = files["faces"];
    std::string& owner = files["owner"];
    std::string& neighbour = files["neighbour"];
    const std::string note = "nPoints:" + std::to_string(report.point_count) + "  nCells:" + std::to_string(report.cell_count) +
                             "  nFaces:" + std::to_string(report.face_count) +
                             "  nInternalFaces:" + std::to_string(report.internal_face_count);
    append_header(faces, "faceList", "faces");
    append_header(owner, "labelList", "owner", note);
    append_header(neighbour, "labelList", "neighbour", note);
    for (std::string* text : {&faces, &owner}) {
      append_integer(*text, static_cast<std::int64_t>(report.face_count));
      *text += "\n(\n";
    }
    append_integer(neighbour, static_cast<std::int64_t>(report.internal_face_count));
    neighbour += "\n(\n";
    for (const auto* list : {&internal_faces, &boundary_faces}) {
      for (const PolyFace& face : *list) {
        faces += "3(";
        for (int k = 0; k < 3; ++k) {
          if (k) faces += ' ';
          append_integer(faces, face.vertices[k]);
        }
        faces += ")\n";
        append_integer(owner, face.owner);
        owner += '\n';
        if (face.neighbour != kNone) {
          append_integer(neighbour, face.neighbour);
          neighbour += '\n';
        }
      }
    }
    for (std::string* text : {&faces, &owner, &neighbour}) *text += ")\n";
  }
  {
    std::string& out = files["boundary"];
    append_header(out, "polyBoundaryMesh", "boundary");
    append_integer(out, static_cast<std::int64_t>(report.patches.size()));
    out += "\n(\n";
    for (const OpenFoamPatch& patch : report.patches) {
      out += "    " + patch.name + "\n    {\n        type            " + patch.type + ";\n";
      if (patch.type == "wall") out += "        inGroups        1(wall);\n";
      out += "        nFaces          " + std::to_string(patch.face_count) + ";\n        startFace       " +
             std::to_string(patch.start_face) + ";\n    }\n";
    }
    out += ")\n";
  }
  {
    std::map<std::int32_t, std::vector<std::uint32_t>> cells_of_region;
    for (std::uint32_t t = 0; t < mesh.tetrahedra.size(); ++t) cells_of_region[mesh.region_labels[t]].push_back(t);
    std::string& out = files["cellZones"];
    append_header(out, "regIOobject", "cellZones");
    append_integer(out, static_cast<std::int64_t>(cells_of_region.size()));
    out += "\n(\n";
    std::map<std::string, std::int32_t> region_of_name;
    for (const auto& [region, cells] : cells_of_region) {
      const auto named = options.region_names.find(region);
      const std::string name = named != options.region_names.end() ? named->second : "region_" + std::to_string(region);
      check_word(name, "cell zone (region " + std::to_string(region) + ")", where);
      if (const auto [other, inserted] = region_of_name.emplace(name, region); !inserted) {
        fail(where, "regions " + std::to_string(other->second) + " and " + std::to_string(region) + " are both named '" + name + "'");
      }
      report.cell_zones.emplace_back(name, cells.size());
      out += name + "\n{\n    type cellZone;\ncellLabels      List<label> ";
      append_integer(out, static_cast<std::int64_t>(cells.size()));
      out += "\n(\n";
      for (std::uint32_t cell : cells) {
        append_integer(out, cell);
        out += '\n';
      }
      out += ")\n;\n}\n";
    }
    out += ")\n";
  }

  {
    // One faceZone per face id on the internal faces, named as its patch would be; flipMap false:
    // each face keeps the orientation of its owner (the lower cell number).
    std::map<std::int32_t, std::vector<std::size_t>> faces_of_id;
    for (std::size_t f = 0; f < internal_faces.size(); ++f) {
      if (internal_faces[f].on_interface) faces_of_id[internal_faces[f].face_id].push_back(f);
    }
    if (!faces_of_id.empty()) {
      std::string& out = files["faceZones"];
      append_header(out, "regIOobject", "faceZones");
      append_integer(out, static_cast<std::int64_t>(faces_of_id.size()));
      out += "\n(\n";
      for (const auto& [face_id, faces] : faces_of_id) {
        const auto named = options.face_names.find(face_id);
        const std::string name = named != options.face_names.end() ? named->second : "face_" + std::to_string(face_id);
        check_word(name, "face zone (face id " + std::to_string(face_id) + ")", where);
        report.face_zones.emplace_back(name, faces.size());
        out += name + "\n{\n    type faceZone;\nfaceLabels      List<label> ";
        append_integer(out, static_cast<std::int64_t>(faces.size()));
        out += "\n(\n";
        for (const std::size_t face : faces) {
          append_integer(out, static_cast<std::int64_t>(face));
          out += '\n';
        }
        out += ")\n;\nflipMap         List<bool> ";
        append_integer(out, static_cast<std::int64_t>(faces.size()));
        out += "{0};\n}\n";
      }
      out += ")\n";
    }
  }

  // ----- writing: a complete polyMesh folder or none ----------------------------------------
  const std::filesystem::path constant = case_directory / "constant";
  std::vector<std::filesystem::path> created;  // folders this call made, removed on failure
  std::error_code error;
  for (const std::filesystem::path& folder : {case_directory, constant}) {
    if (std::filesystem::is_directory(folder, error)) continue;
    if (!std::filesystem::create_directory(folder, error) || error) {
      for (auto it = created.rbegin(); it != created.rend(); ++it) std::filesystem::remove(*it, error);
      fail(folder, "cannot create the folder: " + error.message());
    }
    created.push_back(folder);
  }
  const std::filesystem::path temporary = unique_sibling(poly_mesh, "tmp");
  const std::filesystem::path previous = unique_sibling(poly_mesh, "old");
  auto clean_up = [&] {
    std::error_code ignored;
    std::filesystem::remove_all(temporary, ignored);
    for (auto it = created.rbegin(); it != created.rend(); ++it) std::filesystem::remove_all(*it, ignored);
  };
  // Remembered for the CLI's signal handler: stopped while writing, the run leaves no temporary
  // polyMesh behind (its files removed, then the empty folder).
  const mesh_io_detail::RememberedTemporary remembered_folder(temporary, true);
  std::vector<std::unique_ptr<mesh_io_detail::RememberedTemporary>> remembered_files;
  for (const auto& entry : files) remembered_files.push_back(std::make_unique<mesh_io_detail::RememberedTemporary>(temporary / entry.first, false));
  // The folders this call made, innermost first (the handler removes folders in that order, and
  // only while empty).
  std::vector<std::unique_ptr<mesh_io_detail::RememberedTemporary>> remembered_folders;
  for (auto it = created.rbegin(); it != created.rend(); ++it) {
    remembered_folders.push_back(std::make_unique<mesh_io_detail::RememberedTemporary>(*it, true));
  }
  try {
    if (!std::filesystem::create_directory(temporary, error) || error) fail(temporary, "cannot create the folder: " + error.message());
    for (const auto& [name, text] : files) write_whole_file(temporary / name, text);
    const bool replacing = std::filesystem::exists(poly_mesh, error);
    if (replacing) {
      std::filesystem::rename(poly_mesh, previous, error);
      if (error) fail(poly_mesh, "cannot move the previous polyMesh aside: " + error.message());
    }
    std::filesystem::rename(temporary, poly_mesh, error);
    if (error) {
      std::error_code ignored;
      if (replacing) std::filesystem::rename(previous, poly_mesh, ignored);
      fail(poly_mesh, "cannot move the finished polyMesh into place: " + error.message());
    }
    if (replacing) std::filesystem::remove_all(previous, error);
  } catch (...) {
    clean_up();
    throw;
  }
  // OpenFOAM's utilities refuse a case without these; the user's own are kept.
  const std::filesystem::path system = case_directory / "system";
  for (const auto& [name, body] : kSystemDictionaries) {
    if (std::filesystem::exists(system / name, error)) continue;
    std::filesystem::create_directories(system, error);
    const std::string text = dictionary_header(name) + body;
    write_file_atomically(system / name, [&](const std::filesystem::path& path) { write_whole_file(path, text); });
  }
  return report;
}

}  // namespace anatomesh
