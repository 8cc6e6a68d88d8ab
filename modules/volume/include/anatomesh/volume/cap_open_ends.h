// Closes the open ends of a vessel-like surface (where a segmentation was cut) with caps that
// each carry their own face id, so inlets and outlets become boundary patches of the volume.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "anatomesh/core/surface_mesh.h"
#include "anatomesh/core/vector3.h"

namespace anatomesh {

struct CapReport {
  struct Cap {
    std::int32_t face_id = 0;
    std::size_t boundary_edge_count = 0;  // edges of the loop it closes
    double perimeter_mm = 0.0;
    double area_mm2 = 0.0;
    Vector3 centre;                       // the loop's length-weighted centroid, mm
    std::size_t triangle_count = 0;
  };
  std::vector<Cap> caps;  // in face-id order
};

// Returns `surface` with every open boundary loop closed by a cap: concentric rings scaled
// from the loop towards its centroid (about one loop edge length apart, with as many points
// as keep their edges near that length), zipped together and closed with a fan at the centre,
// oriented consistently with the surface.  A planar loop gets a flat cap.  Caps take the face
// ids first_face_id, first_face_id + 1, ... by decreasing perimeter (the largest opening
// first); the surface keeps its own labels.  The result lists the input's live vertices first
// (compact order), then the cap points; vertex tags are recomputed from the topology.
// A closed surface comes back unchanged (compacted) with no caps.  Throws Error when a
// boundary vertex has several open edges leaving it (a pinched boundary, whose loops are
// ambiguous) or a face id would overflow.
SurfaceMesh cap_open_ends(const SurfaceMesh& surface, std::int32_t first_face_id, CapReport* report = nullptr);

}  // namespace anatomesh
