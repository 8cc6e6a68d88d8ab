// Labels TetGen's subdomains by the surface patches that face into them, and removes enclosed
// cavities; the faces of the tetrahedra tell which side of a patch a subdomain lies on.
#include "region_labels.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <string>
#include <tuple>
#include <vector>

#include "anatomesh/verification/winding_number.h"

namespace anatomesh::volume_detail {
namespace {

using Face = std::array<std::uint32_t, 3>;

// |winding number| below this at a point of a subdomain: outside the domain (it is ~0
// there, ~1 or more inside).
constexpr double kInsideWinding = 0.5;

Face sorted_face(Face face) {
  std::sort(face.begin(), face.end());
  return face;
}

struct Patch {
  std::int32_t label = 0;
  double area = 0.0;
  std::uint32_t probe = 0;  // its largest triangle, whose two sides are looked up
  double probe_area = -1.0;
};

// Patches: triangles with equal labels joined through shared edges.
std::vector<Patch> labelled_patches(const TetGenInput& input) {
  const auto count = static_cast<std::uint32_t>(input.triangles.size());
  std::vector<std::uint32_t> parent(count);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  // Sides keyed by (label, smaller vertex, larger vertex): sorting brings the two sides of
  // every edge inside a patch together.
  std::vector<std::tuple<std::int32_t, std::uint32_t, std::uint32_t, std::uint32_t>> sides;
  sides.reserve(3 * count);
  for (std::uint32_t t = 0; t < count; ++t) {
    const auto& v = input.triangles[t];
    for (int k = 0; k < 3; ++k) {
      sides.emplace_back(input.triangle_labels[t], std::min(v[k], v[(k + 1) % 3]), std::max(v[k], v[(k + 1) % 3]), t);
    }
  }
  std::sort(sides.begin(), sides.end());
  for (std::size_t k = 1; k < sides.size(); ++k) {
    const auto& [label_a, low_a, high_a, triangle_a] = sides[k - 1];
    const auto& [label_b, low_b, high_b, triangle_b] = sides[k];
    if (label_a == label_b && low_a == low_b && high_a == high_b) parent[find(triangle_b)] = find(triangle_a);
  }
  std::vector<Patch> patches;
  std::map<std::uint32_t, std::size_t> patch_of_root;
  for (std::uint32_t t = 0; t < count; ++t) {
    const auto [entry, inserted] = patch_of_root.emplace(find(t), patches.size());
    if (inserted) patches.push_back({input.triangle_labels[t]});
    Patch& patch = patches[entry->second];
    const auto& v = input.triangles[t];
    const double area = 0.5 * norm(cross(input.points[v[1]] - input.points[v[0]], input.points[v[2]] - input.points[v[0]]));
    patch.area += area;
    if (area > patch.probe_area) {
      patch.probe_area = area;
      patch.probe = t;
    }
  }
  return patches;
}

// The label with the largest summed area; ties go to the smaller label (map order).
std::int32_t winning_label(const std::map<std::int32_t, double>& votes) {
  std::int32_t best = votes.begin()->first;
  for (const auto& [label, area] : votes) {
    if (area > votes.at(best)) best = label;
  }
  return best;
}

std::string label_list(const std::map<std::int32_t, double>& votes) {
  std::string text;
  for (const auto& [label, area] : votes) text += (text.empty() ? "" : ", ") + std::to_string(label);
  return text;
}

}  // namespace

void label_regions(TetMesh& mesh, const TetGenInput& input, const SurfaceMesh& surface, const Logger& logger) {
  const std::vector<Patch> patches = labelled_patches(input);

  // Which subdomain lies on the inner (against the normal) and outer side of each probe.
  std::vector<std::pair<Face, std::size_t>> probes;
  probes.reserve(patches.size());
  for (std::size_t p = 0; p < patches.size(); ++p) probes.emplace_back(sorted_face(input.triangles[patches[p].probe]), p);
  std::sort(probes.begin(), probes.end());
  std::map<std::int32_t, std::map<std::int32_t, double>> inner_votes, outer_votes;
  std::map<std::int32_t, std::size_t> largest_tetrahedron;  // per subdomain, for the cavity test
  std::vector<double> volumes(mesh.tetrahedra.size());
  for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
    const auto& tet = mesh.tetrahedra[t];
    const std::int32_t region = mesh.region_labels[t];
    volumes[t] = tetrahedron_signed_volume(mesh.points[tet[0]], mesh.points[tet[1]], mesh.points[tet[2]], mesh.points[tet[3]]);
    const auto [entry, inserted] = largest_tetrahedron.emplace(region, t);
    if (!inserted && volumes[t] > volumes[entry->second]) entry->second = t;
    for (int opposite = 0; opposite < 4; ++opposite) {
      const Face face = sorted_face({tet[(opposite + 1) % 4], tet[(opposite + 2) % 4], tet[(opposite + 3) % 4]});
      const auto found = std::lower_bound(probes.begin(), probes.end(), std::make_pair(face, std::size_t{0}));
      if (found == probes.end() || found->first != face) continue;
      const Patch& patch = patches[found->second];
      const Face& oriented = input.triangles[patch.probe];
      // (a, b, c, d) has negative volume when d lies against the normal of (a, b, c).
      const double side = tetrahedron_signed_volume(mesh.points[oriented[0]], mesh.points[oriented[1]],
                                                    mesh.points[oriented[2]], mesh.points[tet[opposite]]);
      auto& votes = side < 0.0 ? inner_votes : outer_votes;
      votes[region][patch.label] += patch.area;
    }
  }

  std::map<std::int32_t, std::int32_t> label_of_region;
  std::vector<std::int32_t> holes;
  for (const auto& [region, representative] : largest_tetrahedron) {
    if (const auto votes = inner_votes.find(region); votes != inner_votes.end()) {
      label_of_region[region] = winning_label(votes->second);
      if (votes->second.size() > 1) {
        logger.info("a subdomain bounded from inside by labels " + label_list(votes->second) + " takes label " +
                    std::to_string(label_of_region[region]) + ", the largest by area");
      }
      continue;
    }
    const auto& tet = mesh.tetrahedra[representative];
    const Vector3 centroid = 0.25 * (mesh.points[tet[0]] + mesh.points[tet[1]] + mesh.points[tet[2]] + mesh.points[tet[3]]);
    if (std::fabs(winding_number(surface, centroid)) < kInsideWinding) {
      holes.push_back(region);
      continue;
    }
    const auto votes = outer_votes.find(region);
    label_of_region[region] = votes != outer_votes.end() ? winning_label(votes->second) : 0;
    logger.warning("a subdomain inside the surface has no labelled patch facing into it (is a shell inside out?); "
                   "it takes label " + std::to_string(label_of_region[region]));
  }

  // Remove the cavities, and the interior points that only their tetrahedra used.
  std::size_t kept = 0;
  for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
    const std::int32_t region = mesh.region_labels[t];
    if (std::find(holes.begin(), holes.end(), region) != holes.end()) continue;
    mesh.tetrahedra[kept] = mesh.tetrahedra[t];
    mesh.region_labels[kept] = label_of_region.at(region);
    ++kept;
  }
  const std::size_t removed = mesh.tetrahedra.size() - kept;
  mesh.tetrahedra.resize(kept);
  mesh.region_labels.resize(kept);
  if (removed == 0) return;
  logger.info("removed " + std::to_string(removed) + " tetrahedra of " + std::to_string(holes.size()) +
              " enclosed cavities (winding number 0)");
  std::vector<char> used(mesh.points.size(), 0);
  std::fill(used.begin(), used.begin() + static_cast<std::ptrdiff_t>(input.points.size()), 1);  // surface points stay
  for (const auto& tet : mesh.tetrahedra) {
    for (std::uint32_t v : tet) used[v] = 1;
  }
  std::vector<std::uint32_t> renumbered(mesh.points.size(), 0);
  std::uint32_t next = 0;
  for (std::size_t v = 0; v < mesh.points.size(); ++v) {
    if (!used[v]) continue;
    renumbered[v] = next;
    mesh.points[next++] = mesh.points[v];
  }
  mesh.points.resize(next);
  for (auto& tet : mesh.tetrahedra) {
    for (auto& v : tet) v = renumbered[v];
  }
  for (auto& triangle : mesh.boundary_triangles) {
    for (auto& v : triangle) v = renumbered[v];
  }
}

}  // namespace anatomesh::volume_detail
