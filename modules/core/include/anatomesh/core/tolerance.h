// A distance tolerance given either in mm or as a fraction of a mesh's bounding-box diagonal — two
// keys with distinct names, never one key with a mode flag — resolved to mm. The simplifier and
// the remesher take their ε this way.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "anatomesh/core/error.h"
#include "anatomesh/core/surface_mesh.h"

namespace anatomesh {

// Throws Error, naming `stage`, unless exactly one is given, the absolute one positive or the
// relative one in (0, 1).
inline double resolve_hausdorff_tolerance(const SurfaceMesh& mesh, const std::optional<double>& hausdorff,
                                          const std::optional<double>& hausdorff_relative, std::string_view stage) {
  const std::string where(stage);
  if (hausdorff.has_value() == hausdorff_relative.has_value()) {
    throw Error(where + ": give exactly one of hausdorff (mm) and hausdorff_relative (fraction of the bounding-box diagonal)");
  }
  if (hausdorff) {
    if (!(*hausdorff > 0.0)) throw Error(where + ": hausdorff must be positive, got " + std::to_string(*hausdorff));
    return *hausdorff;
  }
  if (!(*hausdorff_relative > 0.0 && *hausdorff_relative < 1.0)) {
    throw Error(where + ": hausdorff_relative must be in (0, 1), got " + std::to_string(*hausdorff_relative));
  }
  return *hausdorff_relative * mesh.bounding_box_diagonal();
}

}  // namespace anatomesh
