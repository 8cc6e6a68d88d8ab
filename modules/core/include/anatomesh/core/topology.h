// The three topology operations on SurfaceMesh — edge split, edge flip, edge collapse — each as a
// pure check that says why it refuses plus a commit that assumes the check passed (MMG's
// chkcol/colver split, with full names). Geometry (normals, distances, quality) is the caller's.
//
// Every operation names its edge by a corner c: the edge opposite c, from a = vertex(next(c))
// to b = vertex(prev(c)), in triangle T0 = (x0, a, b) with x0 = vertex(c); across it, when the
// edge is interior, T1 = (x1, b, a) with x1 = vertex(opposite(c)).
//
//            x0                     x0                     x0                    x0
//           /  \                   /|\                    / | \                  / \ .
//          / T0 \                 / | \                  /  |  \                /   \ .
//         a------b     split     a--m--b      flip      a   |   b   collapse   /     \ .
//          \ T1 /      ---->      \ | /       ---->      \  |  /    a onto b   \     /
//           \  /                   \|/                    \ | /     ---->       \   /
//            x1                     x1                     x1                    b
#pragma once

#include <cstdint>
#include <string_view>

#include "anatomesh/core/surface_mesh.h"

namespace anatomesh {

enum class TopologyRefusal : std::uint8_t {
  kNone = 0,
  kBoundaryEdge,        // flip of an edge on an open boundary
  kLabelInterface,      // flip across triangles of different labels would move the interface
  kNonManifoldVertex,   // an end or opposite vertex is tagged non-manifold
  kLinkCondition,       // a and b share a neighbour other than x0 (and x1): collapse would pinch
  kValence,             // a vertex would be left with fewer than three triangles
  kEdgeExists,          // the flipped edge x0-x1 is already in the mesh
  kPinchesBoundary,     // collapse of an interior edge between two boundary vertices
  kCount
};

// Readable names for reports ("link_condition", ...).
std::string_view refusal_name(TopologyRefusal refusal);

// ----- split: adds m on the edge; T0 -> (x0,a,m) + (x0,m,b), T1 -> (x1,b,m) + (x1,m,a) --------
// Always legal topologically. The new triangles take the labels of the triangles they come from;
// both halves of the edge keep its tags. Returns m.
VertexId split_edge(SurfaceMesh& mesh, Corner c, const Vector3& position);

// ----- flip: replaces edge a-b by x0-x1 ------------------------------------------------------------
TopologyRefusal check_flip(const SurfaceMesh& mesh, Corner c);
// Assumes check_flip(mesh, c) == kNone. T0 becomes (x0, a, x1) and T1 becomes (x1, b, x0).
void flip_edge(SurfaceMesh& mesh, Corner c);

// ----- collapse: removes a, merging it onto b ------------------------------------------------------
TopologyRefusal check_collapse(const SurfaceMesh& mesh, Corner c);
// Assumes check_collapse(mesh, c) == kNone. Deletes T0 (and T1), moves every corner of a to b,
// deletes a; b keeps its position (set it afterwards if the collapse moves it). Returns b.
VertexId collapse_edge(SurfaceMesh& mesh, Corner c);

}  // namespace anatomesh
