// A uniform spatial hash of the current triangles' bounding boxes, kept up to date as the
// simplifier and the remesher change triangles, so that every changed triangle can be tested against every
// nearby triangle of the mesh — not only its rings — for self-intersection.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/core/triangle_geometry.h"
#include "anatomesh/core/vector3.h"

namespace anatomesh {

class TriangleGrid {
 public:
  TriangleGrid(double cell_size, std::uint32_t triangle_slots)
      : inverse_cell_(1.0 / cell_size), ranges_(triangle_slots) {}

  // Makes room for triangle slots up to `triangle_slots` (a mesh that splits edges grows).
  void grow(std::uint32_t triangle_slots) {
    if (triangle_slots <= ranges_.size()) return;
    ranges_.resize(triangle_slots);
  }

  void insert(std::uint32_t triangle, const Vector3& a, const Vector3& b, const Vector3& c) {
    Range& range = ranges_[triangle];
    const Box box = outward_box(component_min(component_min(a, b), c), component_max(component_max(a, b), c));
    // The cells from the stored (rounded) box, so that a query's deduplication below, which reads
    // the stored box, agrees with where the triangle was put.
    range = cells_of(box.low_point(), box.high_point());
    range.present = true;
    const Entry entry{triangle, range.low, box};
    for_each_cell(range, [&](std::uint64_t key, std::int32_t, std::int32_t, std::int32_t) { cell_for_insert(key).push_back(entry); });
  }

  void remove(std::uint32_t triangle) {
    Range& range = ranges_[triangle];
    if (!range.present) return;
    for_each_cell(range, [&](std::uint64_t key, std::int32_t, std::int32_t, std::int32_t) {
      std::vector<Entry>* found = find_cell(key);
      if (found == nullptr) return;
      auto& list = *found;
      for (std::size_t i = 0; i < list.size(); ++i) {
        if (list[i].triangle == triangle) {
          list[i] = list.back();
          list.pop_back();
          break;
        }
      }
    });
    range.present = false;
  }

  // Calls f(triangle) once for every triangle whose bounding box meets the box [low, high]; the
  // boxes are rounded outward to single precision, so a few triangles whose exact boxes miss by
  // a rounding are reported too (every caller tests the triangles it is given exactly).
  // Each cell's entries carry their boxes, so that the many that miss cost no read elsewhere; a
  // triangle in several cells is reported only in the cell that holds the low corner of its
  // box's intersection with the query (max of the two low cells, axis by axis), exactly one.
  //
  // The cells' slots, then their entry arrays, are requested from memory all at once before any is
  // read: a query's time went to the cache misses on them, taken one after another (perf
  // annotate of the simplifier's guard on the frog liver: 26% of its samples on the first read of
  // a cell's entries, 14% on the slot). A query over more than 64 cells takes them in turn.
  template <class Function>
  void for_each_near(const Vector3& low, const Vector3& high, Function&& f) {
    const Range range = cells_of(low, high);
    const std::int64_t cell_count = (static_cast<std::int64_t>(range.high[0]) - range.low[0] + 1) *
                                    (static_cast<std::int64_t>(range.high[1]) - range.low[1] + 1) *
                                    (static_cast<std::int64_t>(range.high[2]) - range.low[2] + 1);
    if (cell_count <= kFetchAhead && !cells_.empty()) {
      std::array<std::uint64_t, kFetchAhead> keys;
      std::array<std::array<std::int32_t, 3>, kFetchAhead> indices;
      std::array<const std::vector<Entry>*, kFetchAhead> lists;
      int count = 0;
      for_each_cell(range, [&](std::uint64_t key, std::int32_t i, std::int32_t j, std::int32_t k) {
        __builtin_prefetch(&cells_[slot_of(key)]);
        indices[count] = {i, j, k};
        keys[count++] = key;
      });
      for (int c = 0; c < count; ++c) {
        lists[c] = find_cell(keys[c]);
        if (lists[c] != nullptr && !lists[c]->empty()) __builtin_prefetch(lists[c]->data());
      }
      for (int c = 0; c < count; ++c) {
        if (lists[c] != nullptr) visit_cell(*lists[c], range, indices[c][0], indices[c][1], indices[c][2], low, high, f);
      }
      return;
    }
    for_each_cell(range, [&](std::uint64_t key, std::int32_t i, std::int32_t j, std::int32_t k) {
      const std::vector<Entry>* found = find_cell(key);
      if (found != nullptr) visit_cell(*found, range, i, j, k, low, high, f);
    });
  }

  // A stored box, handed to a query's f(triangle, box) when f takes it. Single precision halves
  // the entries; rounding outward keeps every box containing its triangle.
  struct Box {
    std::array<float, 3> low{}, high{};
    Vector3 low_point() const { return {low[0], low[1], low[2]}; }
    Vector3 high_point() const { return {high[0], high[1], high[2]}; }
    bool meets(const Vector3& query_low, const Vector3& query_high) const {
      return !(low[0] > query_high.x || low[1] > query_high.y || low[2] > query_high.z || high[0] < query_low.x ||
               high[1] < query_low.y || high[2] < query_low.z);
    }
  };

 private:
  static constexpr std::int64_t kFetchAhead = 64;
  struct Range {
    std::array<std::int32_t, 3> low{}, high{};
    bool present = false;
  };
  struct Entry {
    std::uint32_t triangle;
    std::array<std::int32_t, 3> low_cell;
    Box box;
  };

  template <class Function>
  static void visit_cell(const std::vector<Entry>& entries, const Range& range, std::int32_t i, std::int32_t j, std::int32_t k,
                         const Vector3& low, const Vector3& high, Function& f) {
    for (const Entry& entry : entries) {
      if (!entry.box.meets(low, high)) continue;
      if (std::max(entry.low_cell[0], range.low[0]) != i || std::max(entry.low_cell[1], range.low[1]) != j ||
          std::max(entry.low_cell[2], range.low[2]) != k) {
        continue;
      }
      if constexpr (std::is_invocable_v<Function, std::uint32_t, const Box&>) {
        f(entry.triangle, entry.box);
      } else {
        f(entry.triangle);
      }
    }
  }

  static Box outward_box(const Vector3& low, const Vector3& high) {
    Box box;
    for (int axis = 0; axis < 3; ++axis) {
      float l = static_cast<float>(low[axis]), h = static_cast<float>(high[axis]);
      if (static_cast<double>(l) > low[axis]) l = std::nextafter(l, -std::numeric_limits<float>::infinity());
      if (static_cast<double>(h) < high[axis]) h = std::nextafter(h, std::numeric_limits<float>::infinity());
      box.low[axis] = l;
      box.high[axis] = h;
    }
    return box;
  }

  Range cells_of(const Vector3& low, const Vector3& high) const {
    Range range;
    for (int axis = 0; axis < 3; ++axis) {
      range.low[axis] = static_cast<std::int32_t>(std::floor(low[axis] * inverse_cell_));
      range.high[axis] = static_cast<std::int32_t>(std::floor(high[axis] * inverse_cell_));
    }
    return range;
  }

  static std::uint64_t key_of(std::int32_t i, std::int32_t j, std::int32_t k) {
    // 21 bits per axis: cells of a mesh are far fewer than 2^21 per axis.
    const auto part = [](std::int32_t v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1fffffu; };
    return part(i) | (part(j) << 21) | (part(k) << 42);
  }

  template <class Function>
  static void for_each_cell(const Range& range, Function&& f) {
    for (std::int32_t k = range.low[2]; k <= range.high[2]; ++k) {
      for (std::int32_t j = range.low[1]; j <= range.high[1]; ++j) {
        for (std::int32_t i = range.low[0]; i <= range.high[0]; ++i) f(key_of(i, j, k), i, j, k);
      }
    }
  }

  // The cells: open addressing with linear probing in a power-of-two table at most half full.
  // Every insertion, removal and query looks cells up, and std::unordered_map's one node per
  // cell cost a cache miss per lookup. Cells are never removed (an emptied cell keeps its slot),
  // as the mesh revisits its regions.
  struct Cell {
    std::uint64_t key = kNoKey;
    std::vector<Entry> entries;
  };
  static constexpr std::uint64_t kNoKey = ~std::uint64_t{0};  // key_of uses 63 bits

  std::size_t slot_of(std::uint64_t key) const { return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_); }

  std::vector<Entry>* find_cell(std::uint64_t key) {
    if (cells_.empty()) return nullptr;
    const std::size_t mask = cells_.size() - 1;
    for (std::size_t slot = slot_of(key);; slot = (slot + 1) & mask) {
      Cell& cell = cells_[slot];
      if (cell.key == key) return &cell.entries;
      if (cell.key == kNoKey) return nullptr;
    }
  }

  std::vector<Entry>& cell_for_insert(std::uint64_t key) {
    if (2 * (used_cells_ + 1) > cells_.size()) grow_cells();
    const std::size_t mask = cells_.size() - 1;
    for (std::size_t slot = slot_of(key);; slot = (slot + 1) & mask) {
      Cell& cell = cells_[slot];
      if (cell.key == key) return cell.entries;
      if (cell.key == kNoKey) {
        cell.key = key;
        ++used_cells_;
        return cell.entries;
      }
    }
  }

  void grow_cells() {
    std::vector<Cell> old = std::move(cells_);
    const std::size_t capacity = old.empty() ? 1024 : 2 * old.size();
    cells_.assign(capacity, Cell{});
    shift_ = 64;
    for (std::size_t c = capacity; c > 1; c >>= 1) --shift_;
    const std::size_t mask = capacity - 1;
    for (Cell& cell : old) {
      if (cell.key == kNoKey) continue;
      std::size_t slot = slot_of(cell.key);
      while (cells_[slot].key != kNoKey) slot = (slot + 1) & mask;
      cells_[slot] = std::move(cell);
    }
  }

  double inverse_cell_;
  std::vector<Range> ranges_;
  std::vector<Cell> cells_;
  std::size_t used_cells_ = 0;
  int shift_ = 64;
};

// Whether a set of triangles about to replace some of `mesh`'s would cross anything: one another
// (a fan folding over itself) or a nearby triangle of the mesh other than the `excluded` ones
// (those they replace), contact at shared vertices and edges allowed (overlap_beyond_contact).
// Candidate has `points` (array of 3 Vector3) and `vertices` (array of 3 vertex slots). The
// simplifier's and the remesher's guard.
template <class Candidate>
bool crosses_nearby(const std::vector<Candidate>& changed, TriangleGrid& grid, const SurfaceMesh& mesh,
                    const std::vector<std::uint32_t>& excluded) {
  for (std::size_t index = 0; index < changed.size(); ++index) {
    const Candidate& k = changed[index];
    for (std::size_t other = index + 1; other < changed.size(); ++other) {
      if (overlap_beyond_contact(k.points, k.vertices, changed[other].points.data(), changed[other].vertices.data())) return true;
    }
  }
  // A change replaces a fan of triangles that share most of their cells: one query over the box
  // of the whole fan reads each cell once (a query per triangle read each cell up to six times),
  // and each triangle found there is then tested against the changed triangles whose boxes it
  // meets, the same pairs as per-triangle queries would test. A fan of more than 32 triangles
  // (the bits of one mask) is taken 32 at a time.
  constexpr std::size_t kChunk = 32;
  std::array<Vector3, kChunk> lows, highs;
  for (std::size_t first = 0; first < changed.size(); first += kChunk) {
    const std::size_t count = std::min(changed.size() - first, kChunk);
    Vector3 fan_low = changed[first].points[0], fan_high = changed[first].points[0];
    for (std::size_t index = 0; index < count; ++index) {
      const Candidate& k = changed[first + index];
      lows[index] = component_min(component_min(k.points[0], k.points[1]), k.points[2]);
      highs[index] = component_max(component_max(k.points[0], k.points[1]), k.points[2]);
      fan_low = component_min(fan_low, lows[index]);
      fan_high = component_max(fan_high, highs[index]);
    }
    bool crossing = false;
    // The triangles found are read from the mesh in batches: their vertices, then their
    // positions, are asked for ahead of the tests (those reads were a tenth of the guard's time,
    // cache misses taken one after another).
    constexpr std::size_t kBatch = 32;
    std::array<std::uint32_t, kBatch> batch, batch_meets;
    std::array<TriangleVertices, kBatch> batch_vertices;
    std::size_t batch_size = 0;
    const auto test_batch = [&] {
      for (std::size_t b = 0; b < batch_size; ++b) {
        batch_vertices[b] = mesh.triangle(TriangleId(batch[b]));
        for (std::uint32_t w : batch_vertices[b]) mesh.prefetch_position(VertexId(w));
      }
      for (std::size_t b = 0; b < batch_size && !crossing; ++b) {
        const auto& v = batch_vertices[b];
        const Vector3 points[3] = {mesh.position(VertexId(v[0])), mesh.position(VertexId(v[1])), mesh.position(VertexId(v[2]))};
        for (std::size_t index = 0; index < count && !crossing; ++index) {
          const Candidate& k = changed[first + index];
          if (batch_meets[b] & (1u << index)) crossing = overlap_beyond_contact(k.points, k.vertices, points, v.data());
        }
      }
      batch_size = 0;
    };
    grid.for_each_near(fan_low, fan_high, [&](std::uint32_t u, const TriangleGrid::Box& box) {
      if (crossing) return;
      // Most triangles of the fan's box meet no changed triangle's box: those cost no read of the mesh.
      std::uint32_t meets = 0;
      for (std::size_t index = 0; index < count; ++index) {
        if (box.meets(lows[index], highs[index])) meets |= 1u << index;
      }
      if (meets == 0 || std::find(excluded.begin(), excluded.end(), u) != excluded.end()) return;
      mesh.prefetch_triangle(TriangleId(u));
      batch[batch_size] = u;
      batch_meets[batch_size++] = meets;
      if (batch_size == kBatch) test_batch();
    });
    test_batch();
    if (crossing) return true;
  }
  return false;
}

}  // namespace anatomesh
