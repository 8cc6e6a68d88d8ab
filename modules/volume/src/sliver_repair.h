// Private to the volume module: moves interior points of the few tetrahedra TetGen leaves
// below the dihedral target, to raise the smallest dihedral angle of their stars.
#pragma once

#include <cstddef>
#include <cstdint>

#include "anatomesh/core/tet_mesh.h"

namespace anatomesh::volume_detail {

struct SliverRepairReport {
  std::size_t below_target_before = 0;  // tetrahedra with a dihedral angle below the target
  std::size_t below_target_after = 0;
  std::size_t moved_point_count = 0;
};

// For every tetrahedron with a dihedral angle below `target_deg`, tries to move each of its
// points at index >= `fixed_point_count` (the surface points come first and never move) to
// where the smallest dihedral angle of the point's star is largest: a compass search over 26
// directions at shrinking steps.  A move is taken only when it raises that smallest angle
// without adding tetrahedra below the target to the star, keeps every tetrahedron of the
// star positively oriented, and keeps the star's largest
// radius-edge ratio within max(`radius_edge_bound`, its value before).  The connectivity is
// unchanged.  Rounds repeat while they improve, at most a few times.
SliverRepairReport repair_slivers(TetMesh& mesh, std::size_t fixed_point_count, double target_deg, double radius_edge_bound);

}  // namespace anatomesh::volume_detail
