// Principal curvatures and directions at every vertex by a local quadric (osculating-jet) fit in
// the vertex's tangent frame (Cazals & Pouget 2005; Goldfeather & Interrante 2004), robust to the
// noise of scanned surfaces because it is a least-squares fit over a two-ring, and never across a
// ridge: a vertex on a ridge gets one estimate per side (MMG's two normals per ridge point).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "anatomesh/core/surface_mesh.h"

namespace anatomesh {

struct CurvatureOptions {
  // Depth of the neighbourhood fitted, in rings of triangles around the vertex (1..4). Two rings
  // (about 19 points on a regular mesh) are the usual compromise between noise (more points
  // average it out) and bias (a quadric cannot follow the surface over a large patch).
  int rings = 2;
  // When a side of the vertex has fewer points than this after `rings` (ridge sides, corners,
  // coarse meshes), one more ring is added, at most twice. At least 6 are needed for the 6
  // coefficients of the jet; 10 keeps the fit over-determined enough to smooth noise.
  int min_points = 10;
  // Refit once in the frame of the fitted normal: the first fit's frame comes from the triangle
  // normals, whose error would otherwise tilt the quadric and leak into the curvatures.
  bool refine_normal = true;
};

// One estimate: at a vertex, or at one side of a ridge vertex.
struct PrincipalCurvatures {
  Vector3 normal;          // unit normal of the fitted surface (outward for an outward mesh)
  Vector3 direction_min;   // unit tangent of curvature_min
  Vector3 direction_max;   // unit tangent of curvature_max, orthogonal to direction_min and normal
  double curvature_min = 0.0;  // 1/mm, signed: positive where the surface bends away from its normal
  double curvature_max = 0.0;  // (a convex sphere of radius R has 1/R twice); curvature_min <= curvature_max
  // False when the side had too few points for the full jet (fewer than 6): then the estimate
  // comes from a quadric through the vertex (3 coefficients, at least 3 points) or, with fewer
  // than 3 points, it is flat (curvatures 0) with the normal of the side's triangles.
  bool fitted = true;
};

// The estimates of a mesh, with the side table of ridge vertices.
//   estimates[first_estimate[v] .. first_estimate[v+1]) are vertex v's sides (one on a smooth
//   vertex, one per sector between ridge edges otherwise); corner_side[c] is the side of
//   vertex(c) that triangle_of(c) lies on, so a triangle finds the estimate it should use.
struct CurvatureField {
  std::vector<std::uint32_t> first_estimate;  // vertex_slot_count + 1 entries
  std::vector<PrincipalCurvatures> estimates;
  std::vector<std::uint8_t> corner_side;      // one per corner slot

  int side_count(VertexId v) const { return static_cast<int>(first_estimate[v.index() + 1] - first_estimate[v.index()]); }
  const PrincipalCurvatures& estimate(VertexId v, int side = 0) const { return estimates[first_estimate[v.index()] + static_cast<std::uint32_t>(side)]; }
  const PrincipalCurvatures& estimate_at_corner(const SurfaceMesh& mesh, Corner c) const {
    return estimate(mesh.vertex(c), corner_side[c.index()]);
  }
};

struct CurvatureReport {
  std::size_t vertex_count = 0;
  std::size_t estimate_count = 0;
  std::size_t multi_side_vertex_count = 0;  // ridge vertices with more than one estimate
  std::size_t fallback_estimate_count = 0;  // estimates with fitted == false
  double seconds = 0.0;
};

// Estimates every live vertex. Sides are separated by edges tagged kEdgeRidge (run
// detect_features first to have any); boundary edges end a side as the mesh does. A
// non-manifold vertex is estimated from the fan of its vertex_corner only. Runs in parallel.
CurvatureField estimate_curvature(const SurfaceMesh& mesh, const CurvatureOptions& options = {}, CurvatureReport* report = nullptr);

}  // namespace anatomesh
