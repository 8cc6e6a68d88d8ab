// A uniform spatial hash of the current triangles' bounding boxes, kept up to date as the
// simplifier and the remesher change triangles, so that every changed triangle can be tested against every
// nearby triangle of the mesh — not only its rings — for self-intersection.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/core/triangle_geometry.h"
#include "anatomesh/core/vector3.h"

namespace anatomesh {

class TriangleGrid {
 public:
  TriangleGrid(double cell_size, std::uint32_t triangle_slots)
      : inverse_cell_(1.0 / cell_size), ranges_(triangle_slots), boxes_(triangle_slots), stamp_(triangle_slots, 0) {}

  // Makes room for triangle slots up to `triangle_slots` (a mesh that splits edges grows).
  void grow(std::uint32_t triangle_slots) {
    if (triangle_slots <= ranges_.size()) return;
    ranges_.resize(triangle_slots);
    boxes_.resize(triangle_slots);
    stamp_.resize(triangle_slots, 0);
  }

  void insert(std::uint32_t triangle, const Vector3& a, const Vector3& b, const Vector3& c) {
    Range& range = ranges_[triangle];
    Box& box = boxes_[triangle];
    box.low = component_min(component_min(a, b), c);
    box.high = component_max(component_max(a, b), c);
    range = cells_of(box.low, box.high);
    range.present = true;
    for_each_cell(range, [&](std::uint64_t key) { cells_[key].push_back(triangle); });
  }

  void remove(std::uint32_t triangle) {
    Range& range = ranges_[triangle];
    if (!range.present) return;
    for_each_cell(range, [&](std::uint64_t key) {
      auto found = cells_.find(key);
      if (found == cells_.end()) return;
      auto& list = found->second;
      for (std::size_t i = 0; i < list.size(); ++i) {
        if (list[i] == triangle) {
          list[i] = list.back();
          list.pop_back();
          break;
        }
      }
    });
    range.present = false;
  }

  // Calls f(triangle) once for every triangle whose bounding box meets the box [low, high]
  // (the boxes are stored here, so the caller reads no positions for the many that do not).
  template <class Function>
  void for_each_near(const Vector3& low, const Vector3& high, Function&& f) {
    ++generation_;
    const Range range = cells_of(low, high);
    for_each_cell(range, [&](std::uint64_t key) {
      const auto found = cells_.find(key);
      if (found == cells_.end()) return;
      for (std::uint32_t triangle : found->second) {
        if (stamp_[triangle] == generation_) continue;
        stamp_[triangle] = generation_;
        const Box& box = boxes_[triangle];
        if (box.low.x > high.x || box.low.y > high.y || box.low.z > high.z || box.high.x < low.x || box.high.y < low.y ||
            box.high.z < low.z) {
          continue;
        }
        f(triangle);
      }
    });
  }

 private:
  struct Box {
    Vector3 low, high;
  };
  struct Range {
    std::array<std::int32_t, 3> low{}, high{};
    bool present = false;
  };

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
        for (std::int32_t i = range.low[0]; i <= range.high[0]; ++i) f(key_of(i, j, k));
      }
    }
  }

  double inverse_cell_;
  std::vector<Range> ranges_;
  std::vector<Box> boxes_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t generation_ = 0;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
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
    const Vector3 low = component_min(component_min(k.points[0], k.points[1]), k.points[2]);
    const Vector3 high = component_max(component_max(k.points[0], k.points[1]), k.points[2]);
    bool crossing = false;
    grid.for_each_near(low, high, [&](std::uint32_t u) {
      if (crossing || std::find(excluded.begin(), excluded.end(), u) != excluded.end()) return;
      const auto v = mesh.triangle(TriangleId(u));
      const Vector3 points[3] = {mesh.position(VertexId(v[0])), mesh.position(VertexId(v[1])), mesh.position(VertexId(v[2]))};
      crossing = overlap_beyond_contact(k.points, k.vertices, points, v.data());
    });
    if (crossing) return true;
  }
  return false;
}

}  // namespace anatomesh
