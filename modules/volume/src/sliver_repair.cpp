// Sliver repair by local point relocation (in the spirit of Freitag and Ollivier-Gooch's
// optimisation-based smoothing, with a plain compass search instead of their gradient steps):
// TetGen's -q dihedral bound is a target it misses on a handful of tetrahedra, chiefly where
// the size field (-m) or the kept surface (-Y) refuses the split that would remove them.
#include "sliver_repair.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace anatomesh::volume_detail {
namespace {

constexpr std::array<std::array<int, 4>, 6> kEdges = {
    {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2}, {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}}};
// Rounds over the remaining slivers; each usually fixes most of them, later ones the
// neighbours a move made worse.
constexpr int kRounds = 4;
// Compass steps as fractions of the star's mean edge length, largest first.
constexpr std::array<double, 4> kSteps = {0.2, 0.08, 0.03, 0.01};
// Moves per step size: a sliver usually needs one or two; the bound keeps the cost per point
// fixed on meshes with thousands of slivers.
constexpr int kMovesPerStep = 4;

double min_dihedral_deg(const Vector3& p0, const Vector3& p1, const Vector3& p2, const Vector3& p3) {
  const std::array<Vector3, 4> p = {p0, p1, p2, p3};
  double smallest = 180.0;
  for (const auto& [a, b, c, d] : kEdges) {
    const Vector3 edge = p[b] - p[a];
    const Vector3 n1 = cross(edge, p[c] - p[a]);
    const Vector3 n2 = cross(edge, p[d] - p[a]);
    const double denominator = norm(n1) * norm(n2);
    if (!(denominator > 0.0)) return 0.0;
    const double cosine = std::clamp(dot(n1, n2) / denominator, -1.0, 1.0);
    smallest = std::min(smallest, std::acos(cosine) * 180.0 / std::numbers::pi);
  }
  return smallest;
}

double radius_edge_ratio(const Vector3& p0, const Vector3& p1, const Vector3& p2, const Vector3& p3) {
  const Vector3 a = p1 - p0, b = p2 - p0, c = p3 - p0;
  const double determinant = dot(a, cross(b, c));
  if (!(std::abs(determinant) > 0.0)) return std::numeric_limits<double>::infinity();
  const Vector3 centre = (squared_norm(a) * cross(b, c) + squared_norm(b) * cross(c, a) + squared_norm(c) * cross(a, b)) /
                         (2.0 * determinant);
  const double shortest = std::sqrt(std::min({squared_norm(a), squared_norm(b), squared_norm(c), squared_norm(p2 - p1),
                                              squared_norm(p3 - p1), squared_norm(p3 - p2)}));
  return norm(centre) / shortest;
}

struct StarQuality {
  bool valid = false;        // every tetrahedron positive
  double min_dihedral = 0.0;
  double max_radius_edge = 0.0;
  std::size_t below_target = 0;  // tetrahedra of the star below the target
};

}  // namespace

SliverRepairReport repair_slivers(TetMesh& mesh, std::size_t fixed_point_count, double target_deg, double radius_edge_bound) {
  SliverRepairReport report;
  const std::size_t point_count = mesh.points.size();
  // Tetrahedra around every point.
  std::vector<std::uint32_t> offsets(point_count + 1, 0);
  for (const auto& tet : mesh.tetrahedra) {
    for (std::uint32_t v : tet) ++offsets[v + 1];
  }
  for (std::size_t p = 0; p < point_count; ++p) offsets[p + 1] += offsets[p];
  std::vector<std::uint32_t> star(offsets.back());
  {
    std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
    for (std::uint32_t t = 0; t < mesh.tetrahedra.size(); ++t) {
      for (std::uint32_t v : mesh.tetrahedra[t]) star[fill[v]++] = t;
    }
  }
  auto tet_min_dihedral = [&](std::uint32_t t) {
    const auto& v = mesh.tetrahedra[t];
    return min_dihedral_deg(mesh.points[v[0]], mesh.points[v[1]], mesh.points[v[2]], mesh.points[v[3]]);
  };
  // The star's quality; with `floor`, gives up (invalid) as soon as a tetrahedron's smallest
  // angle is at or below it, which rejects most compass candidates after a tetrahedron or two.
  // The radius-edge ratios, the costlier part, are measured only for a star that passed.
  auto star_quality = [&](std::uint32_t p, double floor) {
    StarQuality quality{true, 180.0, 0.0, 0};
    for (std::uint32_t k = offsets[p]; k < offsets[p + 1]; ++k) {
      const auto& v = mesh.tetrahedra[star[k]];
      const Vector3 &a = mesh.points[v[0]], &b = mesh.points[v[1]], &c = mesh.points[v[2]], &d = mesh.points[v[3]];
      if (!(tetrahedron_signed_volume(a, b, c, d) > 0.0)) return StarQuality{};
      const double smallest = min_dihedral_deg(a, b, c, d);
      if (smallest <= floor) return StarQuality{};
      quality.min_dihedral = std::min(quality.min_dihedral, smallest);
      quality.below_target += smallest < target_deg;
    }
    for (std::uint32_t k = offsets[p]; k < offsets[p + 1]; ++k) {
      const auto& v = mesh.tetrahedra[star[k]];
      quality.max_radius_edge =
          std::max(quality.max_radius_edge, radius_edge_ratio(mesh.points[v[0]], mesh.points[v[1]], mesh.points[v[2]], mesh.points[v[3]]));
    }
    return quality;
  };
  auto count_below = [&] {
    std::size_t count = 0;
    for (std::uint32_t t = 0; t < mesh.tetrahedra.size(); ++t) count += tet_min_dihedral(t) < target_deg;
    return count;
  };

  std::vector<Vector3> directions;
  for (int x = -1; x <= 1; ++x) {
    for (int y = -1; y <= 1; ++y) {
      for (int z = -1; z <= 1; ++z) {
        if (x != 0 || y != 0 || z != 0) directions.push_back(normalized(Vector3{double(x), double(y), double(z)}));
      }
    }
  }
  std::vector<char> moved(point_count, 0);
  std::vector<int> visited_in_round(point_count, -1);
  report.below_target_before = count_below();
  report.below_target_after = report.below_target_before;
  for (int round = 0; round < kRounds && report.below_target_after > 0; ++round) {
    for (std::uint32_t t = 0; t < mesh.tetrahedra.size(); ++t) {
      if (tet_min_dihedral(t) >= target_deg) continue;
      for (std::uint32_t p : mesh.tetrahedra[t]) {
        if (p < fixed_point_count || visited_in_round[p] == round) continue;
        visited_in_round[p] = round;
        StarQuality best = star_quality(p, -1.0);
        if (!best.valid) continue;
        const double radius_edge_limit = std::max(radius_edge_bound, best.max_radius_edge);
        double edge_sum = 0.0;
        std::size_t edge_count = 0;
        for (std::uint32_t k = offsets[p]; k < offsets[p + 1]; ++k) {
          for (std::uint32_t q : mesh.tetrahedra[star[k]]) {
            if (q == p) continue;
            edge_sum += distance(mesh.points[p], mesh.points[q]);
            ++edge_count;
          }
        }
        const double scale = edge_count > 0 ? edge_sum / static_cast<double>(edge_count) : 0.0;
        for (double step : kSteps) {
          bool improved = true;
          for (int move = 0; improved && move < kMovesPerStep; ++move) {
            improved = false;
            const Vector3 origin = mesh.points[p];
            Vector3 best_position = origin;
            for (const Vector3& direction : directions) {
              mesh.points[p] = origin + (step * scale) * direction;
              const StarQuality candidate = star_quality(p, best.min_dihedral + 1e-9);
              // Better smallest angle without more slivers in the star: a move may not trade one
              // sliver for two.
              if (candidate.valid && candidate.min_dihedral > best.min_dihedral + 1e-9 &&
                  candidate.below_target <= best.below_target && candidate.max_radius_edge <= radius_edge_limit) {
                best = candidate;
                best_position = mesh.points[p];
                improved = true;
              }
            }
            mesh.points[p] = best_position;
            if (improved) moved[p] = 1;
          }
        }
      }
    }
    const std::size_t below = count_below();
    const bool progress = below < report.below_target_after;
    report.below_target_after = below;
    if (!progress) break;
  }
  report.moved_point_count = static_cast<std::size_t>(std::count(moved.begin(), moved.end(), 1));
  return report;
}

}  // namespace anatomesh::volume_detail
