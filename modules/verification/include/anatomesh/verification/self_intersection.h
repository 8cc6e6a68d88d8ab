// Exact detection of crossing triangles in a surface (bounding volume hierarchy + exact predicates).
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "anatomesh/core/surface_mesh.h"

namespace anatomesh {

struct SelfIntersectionReport {
  std::size_t intersecting_pair_count = 0;
  // The lexicographically smallest `max_reported` pairs (first < second), as triangle
  // slot indices, so the list does not depend on thread scheduling.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
};

// Two triangles intersect when they share a point that is not a shared vertex or a shared
// edge of both (a vertex or edge is shared when the triangles reference the same vertex
// ids; coincident vertices with different ids do intersect).  Decided with exact
// predicates.  Two triangles with the same three vertices intersect.  A degenerate
// (zero-area) triangle is tested only against triangles it shares no vertex with; such
// triangles are counted by check_surface().
SelfIntersectionReport find_self_intersections(const SurfaceMesh& mesh, std::size_t max_reported = 100);

}  // namespace anatomesh
