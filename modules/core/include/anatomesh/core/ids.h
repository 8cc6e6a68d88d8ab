// Strong 0-based indices for mesh elements, so a vertex index cannot be passed where a triangle is meant.
#pragma once

#include <compare>
#include <cstdint>
#include <limits>

namespace anatomesh {

template <class Tag>
class Id {
 public:
  static constexpr std::uint32_t kInvalidValue = std::numeric_limits<std::uint32_t>::max();

  constexpr Id() = default;
  constexpr explicit Id(std::uint32_t value) : value_(value) {}

  constexpr std::uint32_t index() const { return value_; }
  constexpr bool valid() const { return value_ != kInvalidValue; }
  static constexpr Id invalid() { return Id(); }

  friend constexpr auto operator<=>(Id, Id) = default;

 private:
  std::uint32_t value_ = kInvalidValue;
};

struct VertexIdTag {};
struct TriangleIdTag {};
struct CornerIdTag {};

using VertexId = Id<VertexIdTag>;
using TriangleId = Id<TriangleIdTag>;
// Corner 3t+i is vertex slot i of triangle t; it also names the edge opposite that vertex.
using Corner = Id<CornerIdTag>;

}  // namespace anatomesh
