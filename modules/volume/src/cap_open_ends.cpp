// Caps for the open ends of vessel surfaces: concentric rings from each boundary loop to its
// centroid, so that cap triangles have about the loop's edge length (a fan from the centre
// would make needles that no tetrahedron can rest on with a bounded radius-edge ratio).
#include "anatomesh/volume/cap_open_ends.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <map>
#include <string>

#include "anatomesh/core/error.h"

namespace anatomesh {
namespace {

struct Loop {
  std::vector<std::uint32_t> vertices;  // in the direction the surface's triangles run along it
  double perimeter = 0.0;
};

// The boundary loops of a compact mesh: an open edge a→b (as its triangle runs it) is
// followed by the open edge leaving b.
std::vector<Loop> find_loops(const SurfaceMesh& mesh) {
  std::map<std::uint32_t, std::uint32_t> next_vertex;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    for (int i = 0; i < 3; ++i) {
      const Corner c = SurfaceMesh::corner(TriangleId(t), i);
      if (mesh.opposite(c).valid()) continue;
      const std::uint32_t a = mesh.vertex(SurfaceMesh::next(c)).index();
      const std::uint32_t b = mesh.vertex(SurfaceMesh::prev(c)).index();
      if (!next_vertex.emplace(a, b).second) {
        throw Error("cap_open_ends: vertex " + std::to_string(a) +
                    " starts two open edges (a pinched boundary); its loops are ambiguous");
      }
    }
  }
  std::vector<Loop> loops;
  std::map<std::uint32_t, bool> used;
  for (const auto& [start, ignored] : next_vertex) {
    if (used[start]) continue;
    Loop loop;
    std::uint32_t v = start;
    do {
      used[v] = true;
      loop.vertices.push_back(v);
      const auto found = next_vertex.find(v);
      if (found == next_vertex.end()) throw Error("cap_open_ends: the open boundary at vertex " + std::to_string(v) + " does not close");
      loop.perimeter += distance(mesh.position(VertexId(v)), mesh.position(VertexId(found->second)));
      v = found->second;
    } while (v != start && loop.vertices.size() <= next_vertex.size());
    if (v != start) throw Error("cap_open_ends: the open boundary through vertex " + std::to_string(start) + " does not close");
    loops.push_back(std::move(loop));
  }
  // Largest opening first; equal perimeters keep the order of their smallest vertex.
  std::stable_sort(loops.begin(), loops.end(), [](const Loop& a, const Loop& b) { return a.perimeter > b.perimeter; });
  return loops;
}

double triangle_area(const Vector3& a, const Vector3& b, const Vector3& c) { return 0.5 * norm(cross(b - a, c - a)); }

}  // namespace

SurfaceMesh cap_open_ends(const SurfaceMesh& surface, std::int32_t first_face_id, CapReport* report) {
  SurfaceMesh mesh = surface;
  mesh.compact();
  const std::vector<Loop> loops = find_loops(mesh);
  if (report != nullptr) report->caps.clear();
  if (loops.empty()) return mesh;
  if (first_face_id > INT32_MAX - static_cast<std::int32_t>(loops.size())) {
    throw Error("cap_open_ends: face ids from " + std::to_string(first_face_id) + " for " + std::to_string(loops.size()) +
                " caps overflow");
  }

  std::vector<Vector3> positions(mesh.positions().begin(), mesh.positions().end());
  std::vector<TriangleVertices> triangles = mesh.triangle_list();
  std::vector<std::int32_t> labels;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) labels.push_back(mesh.label(TriangleId(t)));

  for (std::size_t l = 0; l < loops.size(); ++l) {
    const Loop& loop = loops[l];
    const std::int32_t face_id = first_face_id + static_cast<std::int32_t>(l);
    const std::size_t n = loop.vertices.size();
    auto at = [&](std::size_t i) { return positions[loop.vertices[i % n]]; };
    // Arc-length parameter of every loop vertex and the length-weighted centroid.
    std::vector<double> parameter(n + 1, 0.0);
    Vector3 centre;
    for (std::size_t i = 0; i < n; ++i) {
      const double length = distance(at(i), at(i + 1));
      parameter[i + 1] = parameter[i] + length;
      centre += (0.5 * length) * (at(i) + at(i + 1));
    }
    centre = centre / loop.perimeter;
    for (double& t : parameter) t /= loop.perimeter;
    // The loop at parameter t in [0, 1), linearly between its vertices.
    auto loop_point = [&](double t) {
      const auto i = static_cast<std::size_t>(std::upper_bound(parameter.begin(), parameter.end(), t) - parameter.begin()) - 1;
      const std::size_t k = std::min(i, n - 1);
      const double span = parameter[k + 1] - parameter[k];
      const double w = span > 0.0 ? (t - parameter[k]) / span : 0.0;
      return at(k) + w * (at(k + 1) - at(k));
    };
    double radius = 0.0;
    for (std::size_t i = 0; i < n; ++i) radius += distance(at(i), centre) / static_cast<double>(n);
    const double edge = loop.perimeter / static_cast<double>(n);
    const int ring_count = std::max(0, static_cast<int>(std::lround(radius / edge)) - 1);

    const std::size_t first_triangle = triangles.size();
    // Outer ring: the loop itself.
    std::vector<std::uint32_t> outer = loop.vertices;
    std::vector<double> outer_parameter(parameter.begin(), parameter.end() - 1);
    for (int k = 1; k <= ring_count; ++k) {
      const double scale = 1.0 - static_cast<double>(k) / (ring_count + 1);
      const std::size_t count = std::max<std::size_t>(3, static_cast<std::size_t>(std::lround(static_cast<double>(n) * scale)));
      std::vector<std::uint32_t> inner;
      std::vector<double> inner_parameter;
      for (std::size_t j = 0; j < count; ++j) {
        const double t = static_cast<double>(j) / static_cast<double>(count);
        inner.push_back(static_cast<std::uint32_t>(positions.size()));
        inner_parameter.push_back(t);
        positions.push_back(centre + scale * (loop_point(t) - centre));
      }
      // Zip: advance on whichever ring's next point comes first along the loop.  Triangles
      // run the outer ring backwards, as the wall's triangles run it forwards.
      const std::size_t m = outer.size(), p = inner.size();
      std::size_t i = 0, j = 0;
      while (i < m || j < p) {
        const double next_outer = i + 1 < m ? outer_parameter[i + 1] : 1.0;
        const double next_inner = j + 1 < p ? inner_parameter[j + 1] : 1.0;
        if (j == p || (i < m && next_outer <= next_inner)) {
          triangles.push_back({outer[(i + 1) % m], outer[i], inner[j % p]});
          ++i;
        } else {
          triangles.push_back({outer[i % m], inner[j], inner[(j + 1) % p]});
          ++j;
        }
      }
      outer = std::move(inner);
      outer_parameter = std::move(inner_parameter);
    }
    const auto centre_vertex = static_cast<std::uint32_t>(positions.size());
    positions.push_back(centre);
    for (std::size_t i = 0; i < outer.size(); ++i) triangles.push_back({outer[(i + 1) % outer.size()], outer[i], centre_vertex});
    labels.resize(triangles.size(), face_id);

    if (report != nullptr) {
      CapReport::Cap cap;
      cap.face_id = face_id;
      cap.boundary_edge_count = n;
      cap.perimeter_mm = loop.perimeter;
      cap.centre = centre;
      cap.triangle_count = triangles.size() - first_triangle;
      for (std::size_t t = first_triangle; t < triangles.size(); ++t) {
        cap.area_mm2 += triangle_area(positions[triangles[t][0]], positions[triangles[t][1]], positions[triangles[t][2]]);
      }
      report->caps.push_back(cap);
    }
  }
  return SurfaceMesh::from_triangles(std::move(positions), triangles, std::move(labels), "capped surface");
}

}  // namespace anatomesh
