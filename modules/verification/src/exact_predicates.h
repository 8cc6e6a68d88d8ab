// Exact geometric predicates on plain Vector3 (CGAL's filtered exact predicates behind a plain interface).
#pragma once

#include "anatomesh/core/vector3.h"

namespace anatomesh::exact {

// All answers are exact for the double coordinates given (no tolerance).
bool collinear(const Vector3& a, const Vector3& b, const Vector3& c);
bool coplanar(const Vector3& a, const Vector3& b, const Vector3& c, const Vector3& d);
// For coplanar a, b, c, d with a, b, c not collinear: +1 when c and d lie strictly on the
// same side of the line ab, -1 on opposite sides, 0 when d is on the line.
int coplanar_side(const Vector3& a, const Vector3& b, const Vector3& c, const Vector3& d);
// Closed triangles and segments: touching counts.  Degenerate triangles (collinear or
// coincident corners) are handled as the segment or point they are.
bool triangles_intersect(const Vector3& a0, const Vector3& a1, const Vector3& a2,
                         const Vector3& b0, const Vector3& b1, const Vector3& b2);
bool segment_intersects_triangle(const Vector3& s0, const Vector3& s1,
                                 const Vector3& t0, const Vector3& t1, const Vector3& t2);

}  // namespace anatomesh::exact
