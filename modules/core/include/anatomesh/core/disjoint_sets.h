// Union-find over dense indices (vertices, corners, triangles), used to group elements into
// components or sectors.
#pragma once

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

namespace anatomesh {

// Path halving; the smaller index of two sets becomes the root, so a set's root is its smallest
// member and results do not depend on the order of the unions.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t count) : parent_(count) { std::iota(parent_.begin(), parent_.end(), std::uint32_t{0}); }

  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }

  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<std::uint32_t> parent_;
};

}  // namespace anatomesh
