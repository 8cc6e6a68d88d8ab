// Exact geometric predicates on plain Vector3, implemented with CGAL's filtered exact predicates kernel.
// This is the only translation unit of the module that includes CGAL (it compiles slowly).
#include "exact_predicates.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <array>
#include <variant>

namespace anatomesh::exact {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Segment = Kernel::Segment_3;
using Triangle = Kernel::Triangle_3;

Point to_cgal(const Vector3& p) { return Point(p.x, p.y, p.z); }

// A triangle as the simplex it really is: CGAL's triangle predicates require a
// non-degenerate triangle, so zero-area ones become their longest segment or a point.
using Simplex = std::variant<Point, Segment, Triangle>;

Simplex make_simplex(const Vector3& a, const Vector3& b, const Vector3& c) {
  const Point p = to_cgal(a), q = to_cgal(b), r = to_cgal(c);
  if (!CGAL::collinear(p, q, r)) return Triangle(p, q, r);
  if (p == q && q == r) return p;
  // Collinear: the hull is the segment between the two extreme points.  Extremes along the
  // lexicographic order are extremes along the line (the order is monotone on a line).
  std::array<Point, 3> points{p, q, r};
  const auto [lowest, highest] = std::minmax_element(points.begin(), points.end());
  return Segment(*lowest, *highest);
}

struct IntersectVisitor {
  template <class A, class B>
  bool operator()(const A& first, const B& second) const {
    if constexpr (std::is_same_v<A, Point> && std::is_same_v<B, Point>) {
      return first == second;
    } else if constexpr (std::is_same_v<A, Point> && std::is_same_v<B, Segment>) {
      return second.has_on(first);
    } else if constexpr (std::is_same_v<A, Segment> && std::is_same_v<B, Point>) {
      return first.has_on(second);
    } else if constexpr (std::is_same_v<A, Point> && std::is_same_v<B, Triangle>) {
      return second.has_on(first);
    } else if constexpr (std::is_same_v<A, Triangle> && std::is_same_v<B, Point>) {
      return first.has_on(second);
    } else {
      return CGAL::do_intersect(first, second);
    }
  }
};

}  // namespace

bool collinear(const Vector3& a, const Vector3& b, const Vector3& c) {
  return CGAL::collinear(to_cgal(a), to_cgal(b), to_cgal(c));
}

bool coplanar(const Vector3& a, const Vector3& b, const Vector3& c, const Vector3& d) {
  return CGAL::coplanar(to_cgal(a), to_cgal(b), to_cgal(c), to_cgal(d));
}

int coplanar_side(const Vector3& a, const Vector3& b, const Vector3& c, const Vector3& d) {
  const CGAL::Orientation side = CGAL::coplanar_orientation(to_cgal(a), to_cgal(b), to_cgal(c), to_cgal(d));
  return side == CGAL::POSITIVE ? 1 : (side == CGAL::NEGATIVE ? -1 : 0);
}

bool triangles_intersect(const Vector3& a0, const Vector3& a1, const Vector3& a2,
                         const Vector3& b0, const Vector3& b1, const Vector3& b2) {
  return std::visit(IntersectVisitor{}, make_simplex(a0, a1, a2), make_simplex(b0, b1, b2));
}

bool segment_intersects_triangle(const Vector3& s0, const Vector3& s1,
                                 const Vector3& t0, const Vector3& t1, const Vector3& t2) {
  const Simplex segment = s0 == s1 ? Simplex(to_cgal(s0)) : Simplex(Segment(to_cgal(s0), to_cgal(s1)));
  return std::visit(IntersectVisitor{}, segment, make_simplex(t0, t1, t2));
}

}  // namespace anatomesh::exact
