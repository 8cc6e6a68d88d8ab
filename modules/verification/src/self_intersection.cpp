// Exact self-intersection detection: a Morton-ordered bounding volume hierarchy over the triangle
// boxes finds candidate pairs, exact predicates decide them, with shared vertices and edges handled
// topologically.
#include "anatomesh/verification/self_intersection.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "exact_predicates.h"
#include "mesh_arrays.h"

namespace anatomesh {
namespace {

struct Box {
  Vector3 low, high;
};

bool overlap(const Box& a, const Box& b) {
  return a.low.x <= b.high.x && b.low.x <= a.high.x && a.low.y <= b.high.y && b.low.y <= a.high.y &&
         a.low.z <= b.high.z && b.low.z <= a.high.z;
}

// Plain comparisons rather than std::fmin/fmax, which handle NaN and are not inlined;
// positions are finite here.
Vector3 low_corner(const Vector3& a, const Vector3& b) {
  return {a.x < b.x ? a.x : b.x, a.y < b.y ? a.y : b.y, a.z < b.z ? a.z : b.z};
}
Vector3 high_corner(const Vector3& a, const Vector3& b) {
  return {a.x > b.x ? a.x : b.x, a.y > b.y ? a.y : b.y, a.z > b.z ? a.z : b.z};
}

Box merge(const Box& a, const Box& b) { return {low_corner(a.low, b.low), high_corner(a.high, b.high)}; }

Box segment_box(const Vector3& a, const Vector3& b) { return {low_corner(a, b), high_corner(a, b)}; }

// Spreads the low 21 bits of x so that two zero bits follow each bit (for 63-bit Morton codes).
std::uint64_t spread_bits(std::uint64_t x) {
  x &= 0x1fffffULL;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

constexpr std::uint32_t kNoChild = 0xffffffffu;
// Leaves of a few triangles: the exact tests dominate, so deeper trees buy little.
constexpr std::uint32_t kLeafSize = 4;

struct Node {
  Box box;
  std::uint32_t begin, end;   // range of positions in Morton order
  std::uint32_t left, right;  // children, kNoChild for a leaf
};

// The hierarchy splits the Morton-ordered positions at their middle, so a node covers a
// contiguous range of positions; boxes are computed bottom-up.
class Hierarchy {
 public:
  explicit Hierarchy(const std::vector<Box>& boxes) : boxes_(boxes) {
    if (!boxes.empty()) {
      nodes_.reserve(2 * (boxes.size() / kLeafSize + 1));
      build(0, static_cast<std::uint32_t>(boxes.size()));
    }
  }

  // Calls visit(q) for every position q > p whose box overlaps the box at p.
  template <class Visit>
  void for_each_later_overlap(std::uint32_t p, Visit&& visit) const {
    if (nodes_.empty()) return;
    const Box& box = boxes_[p];
    std::uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (node.end <= p + 1 || !overlap(node.box, box)) continue;
      if (node.left == kNoChild) {
        for (std::uint32_t q = std::max(node.begin, p + 1); q < node.end; ++q) {
          if (overlap(boxes_[q], box)) visit(q);
        }
      } else {
        stack[top++] = node.left;
        stack[top++] = node.right;
      }
    }
  }

 private:
  std::uint32_t build(std::uint32_t begin, std::uint32_t end) {
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({boxes_[begin], begin, end, kNoChild, kNoChild});
    if (end - begin <= kLeafSize) {
      Box box = boxes_[begin];
      for (std::uint32_t q = begin + 1; q < end; ++q) box = merge(box, boxes_[q]);
      nodes_[index].box = box;
      return index;
    }
    const std::uint32_t middle = begin + (end - begin) / 2;
    const std::uint32_t left = build(begin, middle);
    const std::uint32_t right = build(middle, end);
    nodes_[index].left = left;
    nodes_[index].right = right;
    nodes_[index].box = merge(nodes_[left].box, nodes_[right].box);
    return index;
  }

  const std::vector<Box>& boxes_;
  std::vector<Node> nodes_;
};

// Decides one candidate pair.  Sharing vertex ids changes the question (see the header):
//  * one shared vertex a, triangles (a,b,c) and (a,d,e): they meet beyond a exactly when
//    segment bc meets (a,d,e) or segment de meets (a,b,c) (the ray from a through any
//    common point leaves each triangle through its opposite edge; the nearer exit lies in
//    both triangles);
//  * a shared edge ab, triangles (a,b,c) and (a,b,d): away from the common line the
//    planes differ, so they meet beyond ab exactly when they are coplanar and c and d
//    lie on the same side of ab.
class PairTest {
 public:
  PairTest(const SurfaceMesh& mesh, const std::vector<TriangleVertices>& triangles, const std::vector<char>& degenerate)
      : mesh_(mesh), triangles_(triangles), degenerate_(degenerate) {}

  bool intersect(std::uint32_t first, std::uint32_t second) const {
    const TriangleVertices& s = triangles_[first];
    const TriangleVertices& t = triangles_[second];
    int shared = 0;
    int s_shared[3] = {0, 0, 0}, t_shared[3] = {0, 0, 0};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        if (s[i] == t[j]) {
          s_shared[i] = t_shared[j] = 1;
          ++shared;
        }
      }
    }
    if (shared == 0) {
      return exact::triangles_intersect(p(s[0]), p(s[1]), p(s[2]), p(t[0]), p(t[1]), p(t[2]));
    }
    if (degenerate_[first] || degenerate_[second]) return false;
    if (shared >= 3) return true;  // the same triangle twice
    if (shared == 2) {
      const std::uint32_t c = s[free_slot(s_shared)], d = t[free_slot(t_shared)];
      const std::uint32_t a = s[(free_slot(s_shared) + 1) % 3], b = s[(free_slot(s_shared) + 2) % 3];
      return exact::coplanar(p(a), p(b), p(c), p(d)) && exact::coplanar_side(p(a), p(b), p(c), p(d)) > 0;
    }
    // One shared vertex: the opposite edges are the slots after the shared one.
    const int s_apex = shared_slot(s_shared), t_apex = shared_slot(t_shared);
    const Vector3& b = p(s[(s_apex + 1) % 3]);
    const Vector3& c = p(s[(s_apex + 2) % 3]);
    const Vector3& d = p(t[(t_apex + 1) % 3]);
    const Vector3& e = p(t[(t_apex + 2) % 3]);
    const Box s_box = merge(segment_box(p(s[s_apex]), b), segment_box(c, c));
    const Box t_box = merge(segment_box(p(t[t_apex]), d), segment_box(e, e));
    if (overlap(segment_box(b, c), t_box) && exact::segment_intersects_triangle(b, c, p(t[0]), p(t[1]), p(t[2]))) {
      return true;
    }
    return overlap(segment_box(d, e), s_box) && exact::segment_intersects_triangle(d, e, p(s[0]), p(s[1]), p(s[2]));
  }

 private:
  const Vector3& p(std::uint32_t v) const { return mesh_.position(VertexId(v)); }
  static int free_slot(const int* shared) { return !shared[0] ? 0 : (!shared[1] ? 1 : 2); }
  static int shared_slot(const int* shared) { return shared[0] ? 0 : (shared[1] ? 1 : 2); }

  const SurfaceMesh& mesh_;
  const std::vector<TriangleVertices>& triangles_;
  const std::vector<char>& degenerate_;
};

}  // namespace

SelfIntersectionReport find_self_intersections(const SurfaceMesh& mesh, std::size_t max_reported) {
  SelfIntersectionReport report;
  const auto live = verification_detail::live_triangles(mesh);
  const std::size_t count = live.ids.size();
  if (count < 2) return report;
  auto position = [&](std::uint32_t v) -> const Vector3& { return mesh.position(VertexId(v)); };

  // Boxes, degeneracy and Morton codes of the centroids.
  std::vector<Box> boxes(count);
  std::vector<char> degenerate(count, 0);
  Box all{position(live.vertices[0][0]), position(live.vertices[0][0])};
  for (std::size_t f = 0; f < count; ++f) {
    const auto& t = live.vertices[f];
    boxes[f] = merge(segment_box(position(t[0]), position(t[1])), segment_box(position(t[2]), position(t[2])));
    all = merge(all, boxes[f]);
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 4096), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t f = range.begin(); f < range.end(); ++f) {
      const auto& t = live.vertices[f];
      degenerate[f] = t[0] == t[1] || t[1] == t[2] || t[0] == t[2] ||
                      exact::collinear(position(t[0]), position(t[1]), position(t[2]));
    }
  });
  const Vector3 extent = all.high - all.low;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> order(count);
  for (std::size_t f = 0; f < count; ++f) {
    const Vector3 centre = 0.5 * (boxes[f].low + boxes[f].high) - all.low;
    std::uint64_t code = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const double scaled = extent[axis] > 0.0 ? centre[axis] / extent[axis] * 2097151.0 : 0.0;
      code |= spread_bits(static_cast<std::uint64_t>(std::clamp(scaled, 0.0, 2097151.0))) << axis;
    }
    order[f] = {code, static_cast<std::uint32_t>(f)};
  }
  tbb::parallel_sort(order.begin(), order.end());

  std::vector<Box> sorted_boxes(count);
  for (std::size_t q = 0; q < count; ++q) sorted_boxes[q] = boxes[order[q].second];
  const Hierarchy hierarchy(sorted_boxes);
  const PairTest test(mesh, live.vertices, degenerate);

  tbb::enumerable_thread_specific<std::vector<std::pair<std::uint32_t, std::uint32_t>>> found;
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, static_cast<std::uint32_t>(count), 1024),
                    [&](const tbb::blocked_range<std::uint32_t>& range) {
                      auto& local = found.local();
                      for (std::uint32_t position_p = range.begin(); position_p < range.end(); ++position_p) {
                        const std::uint32_t first = order[position_p].second;
                        hierarchy.for_each_later_overlap(position_p, [&](std::uint32_t position_q) {
                          const std::uint32_t second = order[position_q].second;
                          if (test.intersect(first, second)) {
                            const std::uint32_t a = live.ids[first], b = live.ids[second];
                            local.emplace_back(std::min(a, b), std::max(a, b));
                          }
                        });
                      }
                    });
  for (auto& local : found) {
    report.intersecting_pair_count += local.size();
    report.pairs.insert(report.pairs.end(), local.begin(), local.end());
  }
  std::sort(report.pairs.begin(), report.pairs.end());
  if (report.pairs.size() > max_reported) report.pairs.resize(max_reported);
  return report;
}

}  // namespace anatomesh
