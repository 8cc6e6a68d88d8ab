// The G1 geometric support (Frey 2004 §4.2, METHOD.md §4): a smooth surface through a triangle
// mesh built from its vertex positions and normals only, one patch per triangle — cubic boundary
// curves from end points and end normals (Walton & Meek 1996) and a quartic triangular Gregory
// patch whose interior points are chosen, edge by edge, so that neighbouring patches share their
// tangent plane along the common curve (Chiyokura & Kimura's cross-boundary construction).
// Ridges and boundaries are discontinuities: there the two sides share the curve (watertight)
// but not the normal.
//
// Why it is G1. Along an edge curve C(t) between patches A and B, the derivative of A across the
// edge, D_A(t), is a cubic fixed by the edge's boundary control points and the patch's two
// Gregory points for that edge (the rational blend makes each interior point of a quartic
// triangle take one value per adjacent edge, so the three edges do not compete). The Gregory
// points are solved so that D_A(t) = k_A(t)·B(t) + h_A(t)·C'(t) with k, h linear and
// B(t) = (1−t)·(N_0 × T_0) + t·(N_1 × T_1) the interpolated binormal built from the edge's end
// normals and end tangents. B computes identically (up to sign) from both sides of an edge whose
// end normals are shared, so D_A, D_B and C' all lie in span(B(t), C'(t)): one tangent plane, at
// every t. Where the end normals differ per side (a ridge), each side uses its own, and the sides
// meet C0 along the shared curve only.
//
// Normals. A vertex has one normal per sector: the fans of triangles around it separated by
// ridge edges (kEdgeRidge, as tagged by features::detect_features) and by open boundaries, each
// sector's normal being the weighted mean of its triangles' normals (SupportOptions::normal_weights:
// Max's weights by default, angles on request); at a vertex with one sector the normal of a fitted
// quadric replaces it (SupportOptions::fit_quadric_normals). Sectors of one vertex whose normals
// agree within ~0.6° are merged (a ridge fading out at a line end): no ridge direction can be
// taken between them, and the shared normal keeps the support G1 there. A vertex inside a
// smooth region has one sector; its normal may be given instead (SupportOptions::vertex_normals).
// Label interfaces that are not ridges are feature lines, not creases: the support is G1 across
// them and they keep their curve.
//
// Edge curves. The cubic of edge a→b has inner control points a + L_a·T_a and b − L_b·T_b. The
// tangent T at an end is the chord projected onto the tangent plane of that end, except where
// the two sides of the edge have different normals there (a ridge): then it is the ridge
// direction N_left × N_right (in both tangent planes, so both sides keep their normal at the
// vertex), oriented along the chord. The length L = 2d / (3(1 + cos α)), with d the chord length
// and α the angle between chord and tangent, is the length of the cubic that best matches a
// circular arc with these end tangents (it reduces to d/3 for a straight edge). With second-order
// vertex normals the support converges to a smooth surface as h^3 or faster (h^4 measured on
// spheres and tori); with first-order normals (facet normals on an irregular mesh) as h^2.
//
// Model for the remesher. The support is an immutable value over a fixed reference mesh (the
// geometric mesh): build() copies what it needs, so the caller may change or destroy its mesh
// afterwards. The remesher keeps its own working mesh and records, for each of its vertices, a
// (reference triangle, barycentric) location; new points are placed with edge_point() (a point on
// a reference edge) or closest_point() from a nearby location, which walks over the reference
// patches. Nothing needs updating when the working mesh changes. If the reference itself must
// change, build() again: it is linear in the triangle count, about 5 µs per triangle (35 ms for
// the 7,904-triangle femur, 0.5 s for the 100k-triangle Nefertiti scan; bench/support_bench).
//
// Thread safety: every query is const and allocation-free; one support may be queried from many
// threads at once. Copies share the (immutable) data.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include "anatomesh/core/surface_mesh.h"

namespace anatomesh {

// How the triangles of a sector weigh in its vertex normal.
enum class VertexNormalWeights {
  // sin(angle) / (|e1|·|e2|), the corner's angle over the lengths of its two edges (Max 1999):
  // exact for any fan whose vertices lie on a sphere (the support then converges as h^4), and
  // like every facet weighting first-order on general irregular fans (see fit_quadric_normals).
  kSineOverEdgeLengths,
  // The corner's angle: first-order only on irregular fans (on icospheres the support then
  // converges as h^2, measured), but insensitive to very short edges.
  kAngle,
};

struct SupportOptions {
  // One unit normal per vertex slot of the mesh (or empty: they are computed, see normal_weights).
  // Used at vertices with a single sector (not on a ridge); a vertex on a ridge gets its per-side
  // normals from the triangles of each side whatever is given. Each given normal must be finite,
  // non-zero and within 90° of the vertex's computed normal (otherwise the patches around it
  // would fold); it is normalised.
  std::vector<Vector3> vertex_normals;
  // Weights of the computed normals (the sectors' normals, and every vertex when none are given).
  VertexNormalWeights normal_weights = VertexNormalWeights::kSineOverEdgeLengths;
  // At a vertex with one sector and no given normal, replace the facet estimate by the normal of
  // a quadric height function fitted to the vertices of its fan and of the triangles across its
  // fan's edges (not crossing ridges or boundaries). Facet normals of any weighting are
  // first-order accurate on irregular meshes, which limits the support to h^2 there (measured on
  // a stretched icosphere); the fit is second-order and restores h^3 asymptotically, but with a
  // larger constant: on the test spheres and tori at practical resolutions Max's weights are 2-10x
  // closer, hence off by default. A fit that tilts the facet normal by more than ~30° is discarded.
  bool fit_quadric_normals = false;
  // Cap on the steps of one closest_point() query (Gauss–Newton steps, edge crossings and moves
  // along edges together); [8, 100000]. A query that reaches it returns its best point so far
  // with converged = false, so a query can never hang.
  int max_projection_steps = 200;
};

struct SupportReport {
  std::size_t triangle_count = 0;
  std::size_t crease_edge_count = 0;       // interior edges whose two sides have different normals (ridges)
  std::size_t boundary_edge_count = 0;     // open edges (one side only)
  std::size_t split_vertex_count = 0;      // vertices with more than one sector (one normal per side)
  std::size_t given_normal_count = 0;      // vertices whose normal came from SupportOptions::vertex_normals
  // Edge ends whose chord is within ~0.06° of the end normal, where no tangent can be taken from
  // the chord: the curve leaves that end straight along the chord (the patch normal there then
  // differs from the vertex normal). 0 on any reasonable mesh.
  std::size_t straight_tangent_fallback_count = 0;
  // Corners whose normal makes more than 90° with their triangle's normal: the patch folds there
  // (its normal flips; neighbours still share the tangent plane, with opposite orientation). 0 on
  // a mesh whose triangles follow its vertex normals, as the simplifier's normal cone ensures.
  std::size_t folded_corner_count = 0;
  double build_seconds = 0.0;
};

// A point of the support: the patch (reference triangle), barycentric coordinates in it (for the
// triangle's vertex slots 0, 1, 2), the position and the unit normal (outward for an outward mesh).
struct SupportPoint {
  TriangleId triangle;
  std::array<double, 3> barycentric{};
  Vector3 position;
  Vector3 normal;
};

// A point on an edge curve. `tangent` is the unit direction of increasing t; `normal` is the
// normal of the patch of the corner's triangle there, `opposite_normal` that of the triangle
// across the edge (equal to `normal` on a smooth edge and on an open boundary edge).
struct EdgePoint {
  Vector3 position;
  Vector3 tangent;
  Vector3 normal;
  Vector3 opposite_normal;
};

struct ClosestPoint {
  SupportPoint on_support;
  double distance = 0.0;         // |query − position| (mm)
  double signed_distance = 0.0;  // positive on the side the normal points to
  int steps = 0;                 // steps the query took
  bool converged = false;        // false only when max_projection_steps was reached
};

class GeometricSupport {
 public:
  // Builds the support of the live triangles of `mesh`, using its edge tags (run
  // detect_features first for ridges; open boundaries are found from the adjacency whatever the
  // tags). Dead slots keep their ids and are never returned by queries. Throws Error naming the
  // element on: a mesh without live triangles, a non-finite vertex coordinate, a zero-area
  // triangle (longest-edge-relative area below 1e-12: its normal is meaningless), a sector whose
  // normals cancel, and given normals of the wrong count or failing the rules above.
  static GeometricSupport build(const SurfaceMesh& mesh, const SupportOptions& options = {});

  // The point and unit normal of the patch of `triangle` at `barycentric` (components >= 0,
  // summing to 1; deviations up to 1e-9 are clamped and renormalised). At a vertex slot it
  // returns the vertex and that triangle's normal for it. Throws Error naming the triangle or the
  // coordinates when they are out of range or not finite.
  SupportPoint evaluate(TriangleId triangle, const std::array<double, 3>& barycentric) const;

  // The point at parameter t in [0, 1] on the curve of the edge opposite corner `c`, from
  // vertex(next(c)) (t = 0) to vertex(prev(c)) (t = 1). The curve is shared: edge_point(opposite(c),
  // 1 − t) gives the same position (the opposite tangent, and the normals swapped).
  EdgePoint edge_point(Corner c, double t) const;

  // The closest point of the support to `query`: starts at the closest point of the closest flat
  // triangle (a bounding-volume hierarchy), then Gauss–Newton steps on the patch, walking to the
  // neighbouring patch when the parameter leaves the triangle, and along an edge or around a
  // vertex when the minimum lies on a crease or boundary. For points within about one radius of
  // curvature of the support this is the nearest point (a local minimum farther away).
  ClosestPoint closest_point(const Vector3& query) const;
  // The same, starting from a nearby triangle instead of the global search (the remesher's hint:
  // the reference triangle of a neighbouring vertex); cheaper when the hint is a few triangles
  // away at most. Throws Error when `start` is not a live triangle.
  ClosestPoint closest_point(const Vector3& query, TriangleId start) const;

  // The normal of the patch of triangle(c) at vertex(c): the normal of c's sector.
  Vector3 corner_normal(Corner c) const;
  // The reference mesh the support was built over (a copy; its ids are the ids queries use).
  const SurfaceMesh& mesh() const;
  const SupportReport& report() const;

  struct Data;  // the patches and the search structure (in the .cpp)

 private:
  explicit GeometricSupport(std::shared_ptr<const Data> data) : data_(std::move(data)) {}
  std::shared_ptr<const Data> data_;
};

}  // namespace anatomesh
