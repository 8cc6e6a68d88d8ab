// The graded volume size field (Frey 2004 §4.4; Borouchaki et al.'s h-correction in its
// continuous form h(x) = h(s) + (G - 1)·|x - s|) and the per-depth edge statistics that
// show it in a finished mesh.
#include "size_field.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace anatomesh::volume_detail {
namespace {

// The unique edges of the tetrahedra as a compressed neighbour list.
struct PointGraph {
  std::vector<std::uint32_t> offsets;    // point p's neighbours are neighbours[offsets[p] .. offsets[p+1])
  std::vector<std::uint32_t> neighbours;
};

constexpr std::array<std::array<int, 2>, 6> kTetEdges = {{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};

PointGraph make_graph(const TetMesh& mesh) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(12 * mesh.tetrahedra.size());
  for (const auto& tet : mesh.tetrahedra) {
    for (const auto& [a, b] : kTetEdges) {
      edges.emplace_back(tet[a], tet[b]);
      edges.emplace_back(tet[b], tet[a]);
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  PointGraph graph;
  graph.offsets.assign(mesh.points.size() + 1, 0);
  for (const auto& edge : edges) ++graph.offsets[edge.first + 1];
  for (std::size_t p = 0; p < mesh.points.size(); ++p) graph.offsets[p + 1] += graph.offsets[p];
  graph.neighbours.reserve(edges.size());
  for (const auto& edge : edges) graph.neighbours.push_back(edge.second);
  return graph;
}

}  // namespace

SizeField grow_size_field(const TetMesh& mesh, const std::vector<double>& surface_sizes, double gradation) {
  const std::size_t point_count = mesh.points.size();
  const double growth = gradation - 1.0;
  constexpr double kUnreached = std::numeric_limits<double>::infinity();
  SizeField field;
  field.sizes.assign(point_count, kUnreached);
  field.depths.assign(point_count, 0.0);
  std::vector<std::uint32_t> seed(point_count, UINT32_MAX);
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  for (std::uint32_t s = 0; s < surface_sizes.size() && s < point_count; ++s) {
    field.sizes[s] = surface_sizes[s];
    seed[s] = s;
    queue.emplace(surface_sizes[s], s);
  }
  const PointGraph graph = make_graph(mesh);
  while (!queue.empty()) {
    const auto [size, p] = queue.top();
    queue.pop();
    if (size > field.sizes[p]) continue;  // a stale entry
    const std::uint32_t s = seed[p];
    for (std::uint32_t k = graph.offsets[p]; k < graph.offsets[p + 1]; ++k) {
      const std::uint32_t q = graph.neighbours[k];
      const double depth = distance(mesh.points[q], mesh.points[s]);
      const double candidate = surface_sizes[s] + growth * depth;
      if (candidate < field.sizes[q]) {
        field.sizes[q] = candidate;
        field.depths[q] = depth;
        seed[q] = s;
        queue.emplace(candidate, q);
      }
    }
  }
  // A point no edge leads to from the surface (an isolated point) keeps the largest size.
  double largest = 0.0;
  for (double size : field.sizes) {
    if (size != kUnreached) largest = std::max(largest, size);
  }
  for (double& size : field.sizes) {
    if (size == kUnreached) size = largest;
  }
  return field;
}

std::vector<SizeBand> measure_size_bands(const TetMesh& mesh, const SizeField& field, double band_width,
                                         std::size_t band_count) {
  std::vector<SizeBand> bands(band_count);
  for (std::size_t b = 0; b < band_count; ++b) {
    bands[b].depth_min_mm = band_width * static_cast<double>(b);
    bands[b].depth_max_mm = b + 1 == band_count ? std::numeric_limits<double>::infinity() : band_width * static_cast<double>(b + 1);
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(6 * mesh.tetrahedra.size());
  for (const auto& tet : mesh.tetrahedra) {
    for (const auto& [a, b] : kTetEdges) edges.emplace_back(std::min(tet[a], tet[b]), std::max(tet[a], tet[b]));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (const auto& [a, b] : edges) {
    const double depth = 0.5 * (field.depths[a] + field.depths[b]);
    const auto band = std::min(band_count - 1, static_cast<std::size_t>(depth / band_width));
    bands[band].edge_count += 1;
    bands[band].mean_edge_length_mm += distance(mesh.points[a], mesh.points[b]);
    bands[band].mean_target_size_mm += 0.5 * (field.sizes[a] + field.sizes[b]);
  }
  for (SizeBand& band : bands) {
    if (band.edge_count == 0) continue;
    band.mean_edge_length_mm /= static_cast<double>(band.edge_count);
    band.mean_target_size_mm /= static_cast<double>(band.edge_count);
  }
  // Trailing empty bands say nothing.
  while (!bands.empty() && bands.back().edge_count == 0) bands.pop_back();
  return bands;
}

}  // namespace anatomesh::volume_detail
