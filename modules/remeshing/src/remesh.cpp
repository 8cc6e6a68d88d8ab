// The remesher's driver and its four operations. Structure, as MMG's mmgs: a working mesh that
// starts as a copy of the geometric mesh (the reference), the immutable G1 support over the
// reference, and per working vertex its metric, the reference triangle it lies on (the start of
// every closest-point query near it) and, on feature lines, its place on the line's curves.
//
// The checks, in the order they run (cheapest and most refusing first):
//   shape     — no new triangle flat or below the quality floor in the metric;
//   topology  — SurfaceMesh's link, valence and boundary rules;
//   surface   — every new vertex, a barycentric grid of step ≈ ε over every new triangle and its
//               edges at a step of at most ε/2, within 0.9ε of the flat reference (the input the
//               promise is measured against);
//               each new triangle's normal within θ of the support's normal at its smooth
//               vertices (at its centre when all three are feature vertices), or no farther than
//               the triangles it replaces: no flipped or folded triangle;
//   input     — the reference's samples (vertices, a grid inside each triangle, points at most
//               ε/2 apart on each edge), each attached to a working triangle, within 0.9ε of the new
//               triangles (first fit): the other side of the two-sided bound;
//   crossing  — no new triangle meets a nearby triangle (a spatial hash of all triangles).
// The metric kind is a template parameter: isotropic fields run with scalar sizes, anisotropic
// ones with tensors, and no inner loop asks which.
#include "anatomesh/remeshing/remesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "anatomesh/core/error.h"
#include "anatomesh/core/timer.h"
#include "anatomesh/core/tolerance.h"
#include "anatomesh/core/topology.h"
#include "anatomesh/core/triangle_geometry.h"
#include "anatomesh/core/triangle_grid.h"
#include "anatomesh/metric/metric_operations.h"
#include "anatomesh/support/geometric_support.h"
#include "feature_curves.h"

namespace anatomesh {
namespace {

using M = SurfaceMesh;
using remeshing::CurveLocation;
using remeshing::FeatureCurves;

constexpr double kLongEdge = 1.4142135623730951;   // √2: split above
constexpr double kShortEdge = 0.7071067811865476;  // 1/√2: collapse below
// A collapse may not make an edge longer than this in the first rounds: above √2 the split pass
// cuts it again, but a little slack lets collapses through where √2 exactly refused most of them
// (measured: 97.1% -> 98.5% unit edges on the femur at 0.1%).
constexpr double kCollapseLongEdge = 1.6;
// In the repair pass a collapse that removes a triangle below the quality floor may make an edge
// of any length (the quality floor still holds for every new triangle): one edge outside
// [1/√2, √2] costs less than a sliver, and no split follows to cut it again. Where corners crowd
// (a voxel-scale handle, sizes at h_min) the edges left around a needle are already 2-8 long in
// the metric, and the guard refused every collapse of its short edge. Measured at 0.1%
// (CORNER_PROXIMITY=1 METRIC_FACTOR=0.5 bench/remesh_table), triangles below 0.3 with the guard
// at 2.2 → none: frog liver 35 → 16 (min 0.041 → 0.056), MNI brain 66 → 37, foot bones 399 → 229,
// Nefertiti 12 → 8 (min 0.072 → 0.197); unit edges unchanged (96.7%, 96.6%, 85.1 → 85.7%, 97.3%).
// (At 2.2 it had taken the brain's 150 → 120 against the main passes' 1.6.)
constexpr double kRepairCollapseLongEdge = std::numeric_limits<double>::infinity();
// A short edge's collapse to its middle in the collapse pass is for the edge lengths, not a repair:
// its new triangles stay above this (or the quality floor if higher, or the worst it replaces if
// lower), so that it does not spend the quality the repair pass works for. Measured over the 28
// rows at 20° (see collapse_pass): with the floor at 0.3 the built-in demo's worst triangle fell
// 0.415 -> 0.368; at 0.4 it is 0.580, the rows' unit edges and triangles below 0.3 (28) as at 0.3;
// at the worst replaced (no floor of its own) 34 below 0.3 and unit edges up to 0.7 point lower;
// at 0.5, over the rows at 30°, 98 below 0.3 instead of 88 (the brain's worst 0.138 -> 0.053).
constexpr double kMiddleCollapseFloor = 0.4;
// A split may make thin triangles (a long edge of a flat triangle); the flips and relocations
// after it repair them, so it refuses only what is nearly flat.
constexpr double kSplitQualityFloor = 0.02;
// A move must raise the worst quality of its ball by this factor: smaller gains cost a full check
// each and change little (Nefertiti: 22k moves at 1.001, most of the remesher's time).
constexpr double kRelocationGain = 1.01;
// The quality below which the polish's last repair rounds still look at a triangle.
constexpr double kPolishQuality = 0.5;
// A split puts a point of the support on the edge: its triangles follow the surface better than
// the ones they replace, even where a coarse input leaves the cone θ; it refuses only folds.
const double kSplitCone = std::cos(75.0 * 3.14159265358979323846 / 180.0);
constexpr std::uint32_t kPending = 0xFFFFFFFEu;  // the vertex or triangle a split is about to add
// Points are checked on a grid over each new triangle; between them a flat triangle over a
// piecewise-flat input can be a little farther, so the checks keep a small margin, and vertices
// where the support bulges off the input are pulled closer to it.
constexpr double kCheckMargin = 0.9;
// The new triangles' edges are checked again at a step of at most ε/2 (in units of ε), in up to
// kMaxEdgeDivisions pieces, and the reference's edges are sampled at the same step for the input
// side: the distance between a creased surface and a smoother one peaks on the creases, between
// the grid's points. Result side: a frog organ at 0.5% (bench/frog_organs.sh) measured 0.99ε on a
// 4.1 mm edge sampled every ε, 0.94ε over all 48 rows at ε/2 (the liver's remesh at 0.1%
// 4.53-4.70 -> 4.99-5.28 s). Input side: with a metric that sizes ridge lines finer (an
// experiment of the fifteenth session), the MNI brain at 0.1% measured 1.005ε, input to result,
// between two samples of a reference edge taken every ε; at ε/2 0.92ε (docs/benchmarks.md).
constexpr double kEdgeSampleStep = 0.5;
constexpr int kMaxEdgeDivisions = 64;
constexpr double kVertexPull = 0.5;
// The input's samples (vertices, a grid inside each triangle, edges at a step of at most ε/2) are
// checked with a wider margin than the new triangles' grid: at 0.9 the brain's anisotropic unit
// mesh at 0.1% measured 1.03 ε from its geometric mesh, input to result; at 0.85, 0.93 ε.
constexpr double kInputMargin = 0.85;
constexpr std::uint8_t kFixedVertexTags = kVertexCorner | kVertexRequired | kVertexNonManifold;
constexpr std::uint8_t kLineVertexTags = kVertexRidge | kVertexBoundary;

// ----- the two metric kinds -----------------------------------------------------------------------

struct IsotropicKind {
  using Value = double;  // the size h (mm)
  using Size = double;   // what interpolates linearly: h itself
  static Value from_tensor(const SymmetricMatrix3& m) { return size_range(m)[0]; }
  static SymmetricMatrix3 to_tensor(Value h) { return SymmetricMatrix3::isotropic(h); }
  static Size size_of(Value h) { return h; }
  static Value from_size(Size s) { return s; }
  static Size blend(const Size& a, double wa, const Size& b, double wb, const Size& c, double wc) { return wa * a + wb * b + wc * c; }
  // ∫ L/h(t) dt for h linear along the edge.
  static double length(const Vector3& a, const Vector3& b, Value ha, Value hb) {
    const double chord = distance(a, b);
    const double difference = hb - ha;
    if (std::fabs(difference) < 1e-6 * ha) return 2.0 * chord / (ha + hb);
    return chord * std::log(hb / ha) / difference;
  }
  // Shape in an isotropic metric is the Euclidean shape.
  static double quality(const Vector3& p0, const Vector3& p1, const Vector3& p2, Value, Value, Value) {
    return triangle_quality(p0, p1, p2);
  }
};

struct AnisotropicKind {
  using Value = SymmetricMatrix3;
  using Size = SymmetricMatrix3;  // M^(-1/2), the size tensor of METHOD.md's interpolation
  static Value from_tensor(const SymmetricMatrix3& m) { return m; }
  static SymmetricMatrix3 to_tensor(const Value& m) { return m; }
  static Size size_of(const Value& m) { return metric_power(m, -0.5); }
  static Value from_size(const Size& s) { return metric_power(s, -2.0); }
  static Size blend(const Size& a, double wa, const Size& b, double wb, const Size& c, double wc) {
    return wa * a + wb * b + wc * c;
  }
  static double length(const Vector3& a, const Vector3& b, const Value& ma, const Value& mb) { return edge_length(a, b, ma, mb); }
  static double quality(const Vector3& p0, const Vector3& p1, const Vector3& p2, const Value& m0, const Value& m1, const Value& m2) {
    return triangle_quality(p0, p1, p2, m0, m1, m2);
  }
};

// A triangle as it would be after an operation: its slot (kPending for one a split adds), its
// vertices (kPending for the split's new vertex) and their positions.
struct Candidate {
  std::uint32_t slot = 0;
  std::array<std::uint32_t, 3> vertices{};
  std::array<Vector3, 3> points{};
};

template <class Kind>
class Remesher {
 public:
  using Value = typename Kind::Value;

  Remesher(SurfaceMesh& mesh, const std::vector<SymmetricMatrix3>& metric, const GeometricSupport& support, const RemeshOptions& options,
           double epsilon)
      : mesh_(mesh),
        support_(support),
        reference_(support.mesh()),
        curves_(support.mesh()),
        epsilon_(epsilon),
        epsilon_squared_(epsilon * epsilon),
        check_epsilon_(kCheckMargin * epsilon),
        check_epsilon_squared_(check_epsilon_ * check_epsilon_),
        input_epsilon_squared_(kInputMargin * kInputMargin * epsilon * epsilon),
        cos_theta_(std::cos(options.normal_angle_deg * 3.14159265358979323846 / 180.0)),
        min_quality_(options.min_quality) {
    const std::uint32_t vertex_slots = mesh_.vertex_slot_count();
    metric_.resize(vertex_slots);
    reference_size_.resize(vertex_slots);
    hint_.resize(vertex_slots);
    curve_.resize(vertex_slots);
    normal_.resize(vertex_slots);
    touched_.assign(vertex_slots, 1);
    attempted_.assign(vertex_slots, 0);
    for (std::uint32_t v = 0; v < vertex_slots; ++v) {
      if (!mesh_.is_vertex_alive(VertexId(v))) continue;
      metric_[v] = Kind::from_tensor(metric[v]);
      reference_size_[v] = Kind::size_of(metric_[v]);
      const Corner corner = mesh_.vertex_corner(VertexId(v));
      hint_[v] = M::triangle_of(corner).index();
      if (mesh_.vertex_tags(VertexId(v)) & (kLineVertexTags | kVertexCorner)) {
        curve_[v] = {Corner::invalid(), 0.0, VertexId(v)};
      } else {
        normal_[v] = support_.corner_normal(corner);
      }
    }
    prepared_reference_.resize(reference_.triangle_slot_count());
    for (std::uint32_t t = 0; t < reference_.triangle_slot_count(); ++t) {
      if (!reference_.is_triangle_alive(TriangleId(t))) continue;
      const auto v = reference_.triangle(TriangleId(t));
      prepared_reference_[t] = PreparedTriangle(reference_.position(VertexId(v[0])), reference_.position(VertexId(v[1])),
                                                reference_.position(VertexId(v[2])));
    }
    build_samples();
  }

  // ----- the passes ------------------------------------------------------------------------------
  std::size_t split_pass(double quality_floor = kSplitQualityFloor);
  std::size_t collapse_pass();
  std::size_t flip_pass(double required_gain);
  std::size_t relocation_pass();
  std::size_t repair_pass();

  MetricField output_field(const std::vector<std::uint32_t>& old_to_new) const {
    MetricField field;
    field.anisotropic = std::is_same_v<Kind, AnisotropicKind>;
    field.metrics.resize(mesh_.vertex_slot_count());
    for (std::uint32_t v = 0; v < old_to_new.size(); ++v) {
      if (old_to_new[v] != M::kNoVertex) field.metrics[old_to_new[v]] = Kind::to_tensor(metric_[v]);
    }
    return field;
  }

  std::size_t splits = 0, collapses = 0, flips = 0, relocations = 0, ridge_merges = 0, unlinked_merges = 0, caps_folded = 0, double_caps_folded = 0,
              middle_collapses = 0, chord_splits = 0;
  // The longest edge a collapse may make (kCollapseLongEdge at first, √2 once the sizes settled,
  // kRepairCollapseLongEdge in the repair pass).
  double collapse_long_edge = kCollapseLongEdge;
  double quality_floor() const { return min_quality_; }
  // The polish's last rounds raise the floor for a while (run_remesher).
  void set_quality_floor(double floor) { min_quality_ = floor; }
  std::array<std::size_t, static_cast<std::size_t>(RemeshRefusal::kCount)> refusals{};
  // Split, collapse, flip, relocation: which operation refused, for the debug log.
  std::array<std::array<std::size_t, static_cast<std::size_t>(RemeshRefusal::kCount)>, 4> refusals_by_operation{};
  int operation_ = 0;

 private:
  void refuse(RemeshRefusal why) {
    ++refusals[static_cast<std::size_t>(why)];
    ++refusals_by_operation[operation_][static_cast<std::size_t>(why)];
  }
  const Value& metric_of(std::uint32_t v) const { return v == kPending ? pending_metric_ : metric_[v]; }
  // A vertex's metric, normal and support triangle: a move, fold or collapse sets the new ones
  // for its checks and puts the old ones back when a check refuses.
  struct VertexState {
    Value metric;
    Vector3 normal;
    std::uint32_t hint;
  };
  VertexState state_of(VertexId v) const { return {metric_[v.index()], normal_[v.index()], hint_[v.index()]}; }
  void set_state(VertexId v, const VertexState& state) {
    metric_[v.index()] = state.metric;
    normal_[v.index()] = state.normal;
    hint_[v.index()] = state.hint;
  }
  double length(VertexId a, VertexId b) const {
    return Kind::length(mesh_.position(a), mesh_.position(b), metric_[a.index()], metric_[b.index()]);
  }
  double quality_of(const Candidate& k) const {
    return Kind::quality(k.points[0], k.points[1], k.points[2], metric_of(k.vertices[0]), metric_of(k.vertices[1]), metric_of(k.vertices[2]));
  }
  double quality_of(TriangleId t) const {
    const auto v = mesh_.triangle(t);
    return Kind::quality(mesh_.position(VertexId(v[0])), mesh_.position(VertexId(v[1])), mesh_.position(VertexId(v[2])), metric_[v[0]],
                         metric_[v[1]], metric_[v[2]]);
  }
  Candidate candidate_of(TriangleId t, VertexId moved, const Vector3& moved_to, VertexId replaced = VertexId::invalid()) const {
    Candidate k;
    k.slot = t.index();
    k.vertices = mesh_.triangle(t);
    for (int i = 0; i < 3; ++i) {
      if (replaced.valid() && k.vertices[i] == replaced.index()) k.vertices[i] = moved.index();
      k.points[i] = k.vertices[i] == moved.index() ? moved_to : mesh_.position(VertexId(k.vertices[i]));
    }
    return k;
  }
  void gather_ball(VertexId v, std::vector<std::uint32_t>& triangles) const {
    triangles.clear();
    mesh_.for_each_corner_around(v, [&](Corner c) { triangles.push_back(M::triangle_of(c).index()); });
  }
  // The corner c with vertex(next(c)) = a and vertex(prev(c)) = b, or invalid.
  Corner find_edge(VertexId a, VertexId b) const {
    Corner found = Corner::invalid();
    mesh_.for_each_corner_around(a, [&](Corner k) {
      if (mesh_.vertex(M::next(k)) == b) found = M::prev(k);
    });
    return found;
  }

  // Metric at a point of the support / of a feature line, interpolated over the reference.
  Value metric_at(const SupportPoint& point) const {
    const auto v = reference_.triangle(point.triangle);
    return Kind::from_size(Kind::blend(reference_size_[v[0]], point.barycentric[0], reference_size_[v[1]], point.barycentric[1],
                                       reference_size_[v[2]], point.barycentric[2]));
  }
  Value metric_at(const CurveLocation& location) const {
    if (!location.edge.valid()) return metric_[location.vertex.index()];
    const std::uint32_t start = curves_.start_vertex(location.edge).index(), end = curves_.end_vertex(location.edge).index();
    return Kind::from_size(Kind::blend(reference_size_[start], 1.0 - location.t, reference_size_[end], location.t, reference_size_[end], 0.0));
  }
  Vector3 position_at(const CurveLocation& location) const {
    if (!location.edge.valid()) return reference_.position(location.vertex);
    return support_.edge_point(location.edge, location.t).position;
  }
  double reference_triangle_distance_squared(const Vector3& p, TriangleId t) const {
    return prepared_reference_[t.index()].squared_distance(p);
  }
  // Whether p is within sqrt(bound) of the flat reference, by the descent below from `start`,
  // stopping at the first triangle within the bound; `start` receives the triangle it ended on
  // (the next nearby query's start).
  bool flat_within(const Vector3& p, TriangleId& start, double bound) const {
    TriangleId r = start;
    // A walk first, one triangle per step: across the edge of the most negative barycentric
    // coordinate of p's projection, until a triangle within the bound (most queries end here, a
    // few triangles away) or one whose prism holds p; the fan descent below settles the rest.
    // Each step projects p once: inside, the height decides; beside, the edge distances are
    // computed only when the height alone leaves p possibly within the bound.
    for (int step = 0; step < 64; ++step) {
      const PreparedTriangle& triangle = prepared_reference_[r.index()];
      if (triangle.degenerate) {
        if (triangle.within(p, bound)) {
          start = r;
          return true;
        }
        break;
      }
      const PreparedTriangle::Projection projection = triangle.project(p);
      if (projection.height_squared <= bound && (projection.inside() || triangle.squared_distance(p) <= bound)) {
        start = r;
        return true;
      }
      if (projection.inside()) break;
      const std::array<double, 3>& weights = projection.weights;
      const int slot = weights[0] <= weights[1] && weights[0] <= weights[2] ? 0 : (weights[1] <= weights[2] ? 1 : 2);
      const Corner across = reference_.opposite(M::corner(r, slot));
      if (!across.valid()) break;
      r = M::triangle_of(across);
    }
    double best = 0.0;
    const bool found = fan_descent(p, r, bound, best);
    start = r;
    return found;
  }
  // Descent over the flat reference from triangle r: each step looks at every triangle sharing a
  // vertex with the current one (through edges alone the descent stalls on the ties of a vertex's
  // fan). Stops at the first of them within `bound` (true; r is that triangle), otherwise at a
  // local minimum (false; r is its triangle). `best` is the last squared distance reached: a local
  // minimum, hence an upper bound of the distance to the whole reference, so checks built on it
  // are conservative.
  bool fan_descent(const Vector3& p, TriangleId& r, double bound, double& best) const {
    best = reference_triangle_distance_squared(p, r);
    for (int step = 0; step < 32; ++step) {
      TriangleId next = TriangleId::invalid();
      const auto v = reference_.triangle(r);
      bool found = false;
      for (int i = 0; i < 3 && !found; ++i) {
        reference_.for_each_corner_around(VertexId(v[i]), [&](Corner c) {
          if (found) return;
          const TriangleId t = M::triangle_of(c);
          if (t == r) return;
          const double d = reference_triangle_distance_squared(p, t);
          if (d <= bound) {
            found = true;
            best = d;
            next = t;
          } else if (d < best) {
            best = d;
            next = t;
          }
        });
      }
      if (found) {
        r = next;
        return true;
      }
      if (!next.valid()) break;
      r = next;
    }
    return false;
  }
  // Squared distance from p to the flat reference by fan_descent from r (no early stop); `nearest`
  // receives the triangle it ends on.
  double flat_distance_squared(const Vector3& p, TriangleId r, TriangleId* nearest = nullptr) const {
    double best = 0.0;
    fan_descent(p, r, -1.0, best);
    if (nearest) *nearest = r;
    return best;
  }
  // Within ε of the flat reference (the input; the support is its smooth interpolation and may
  // bulge off it by about ε where the input is coarse, so distances are taken to the flat
  // triangles); returns the support's normal at the nearest support point, for the cone.
  bool near_input(const Vector3& p, std::uint32_t hint, Vector3* normal) const {
    const ClosestPoint closest = hint == kNone ? support_.closest_point(p) : support_.closest_point(p, TriangleId(hint));
    TriangleId start = closest.on_support.triangle;
    if (!flat_within(p, start, check_epsilon_squared_)) return false;
    if (normal) *normal = closest.on_support.normal;
    return true;
  }
  // Within ε of the flat reference only (the points between the support-checked ones).
  bool near_flat_input(const Vector3& p, TriangleId& start) const { return flat_within(p, start, check_epsilon_squared_); }
  // The pieces an edge is cut into to be sampled at a step of at most kEdgeSampleStep·ε, on both
  // sides of the check (at least one, at most kMaxEdgeDivisions).
  int edge_divisions(const Vector3& from, const Vector3& to) const {
    return std::clamp(static_cast<int>(std::ceil(distance(from, to) / (kEdgeSampleStep * epsilon_))), 1, kMaxEdgeDivisions);
  }
  // A point of the support, pulled toward the flat reference when the support bulges farther than
  // kVertexPull·ε from it (the promise is the distance to the input surface, whose smooth interpolation the
  // support is): the nearest point of the flat reference, plus kVertexPull·ε toward p.
  Vector3 within_flat_envelope(const Vector3& p, TriangleId r) const {
    TriangleId nearest_triangle;
    const double gap_squared = flat_distance_squared(p, r, &nearest_triangle);
    if (gap_squared <= kVertexPull * kVertexPull * epsilon_squared_) return p;
    const auto v = reference_.triangle(nearest_triangle);
    const Vector3 nearest = closest_point_on_triangle(p, reference_.position(VertexId(v[0])), reference_.position(VertexId(v[1])),
                                                      reference_.position(VertexId(v[2])));
    const double gap = std::sqrt(gap_squared);
    return nearest + (kVertexPull * epsilon_ / gap) * (p - nearest);
  }
  std::uint32_t hint_of(std::uint32_t v) const { return v == kPending ? pending_hint_ : hint_[v]; }
  bool has_normal(std::uint32_t v) const { return v == kPending ? pending_normal_ != Vector3{} : normal_[v] != Vector3{}; }
  const Vector3& normal_of(std::uint32_t v) const { return v == kPending ? pending_normal_ : normal_[v]; }

  // A smooth vertex folded onto a line takes the line point's metric and support triangle and, as
  // every line vertex, no single normal (the cone is then taken at its smooth neighbours). Returns
  // what it had, for set_state on a refusal.
  VertexState put_on_line(VertexId v, const CurveLocation& location) {
    const VertexState saved = state_of(v);
    set_state(v, {metric_at(location), Vector3{}, curves_.triangle_near(location).index()});
    return saved;
  }
  double worst_quality_of(const std::vector<std::uint32_t>& triangles) const {
    double worst = 1.0;
    for (std::uint32_t t : triangles) worst = std::min(worst, quality_of(TriangleId(t)));
    return worst;
  }
  double worst_quality_of(const std::vector<Candidate>& candidates) const {
    double worst = 1.0;
    for (const Candidate& k : candidates) worst = std::min(worst, quality_of(k));
    return worst;
  }
  // The corner of t with the widest angle (the one opposite its longest edge), and its cosine.
  std::pair<int, double> widest_corner(TriangleId t) const {
    std::pair<int, double> widest{0, 2.0};
    for (int i = 0; i < 3; ++i) {
      const Corner k = M::corner(t, i);
      const Vector3 p = mesh_.position(mesh_.vertex(k));
      const Vector3 u = mesh_.position(mesh_.vertex(M::next(k))) - p, w = mesh_.position(mesh_.vertex(M::prev(k))) - p;
      const double cosine = dot(u, w) / (norm(u) * norm(w));
      if (cosine < widest.second) widest = {i, cosine};
    }
    return widest;
  }
  // A collapse that leaves b at `at`: whether one of b's new edges is longer than the collapses'
  // guard (the split pass would cut it again: MMG's guard against cycling).
  bool makes_long_edge(const std::vector<Candidate>& changed, VertexId b, const Vector3& at) const {
    for (const Candidate& k : changed) {
      for (int i = 0; i < 3; ++i) {
        const std::uint32_t w = k.vertices[(i + 1) % 3];
        if (k.vertices[i] == b.index() && Kind::length(at, mesh_.position(VertexId(w)), metric_[b.index()], metric_[w]) > collapse_long_edge) {
          return true;
        }
      }
    }
    return false;
  }
  // The point at `fraction` of the feature line's path between line vertices a and b (kept off the
  // ends: clamped to [0.1, 0.9]), pulled into the flat envelope: where a smooth vertex folds onto
  // the line, or a line vertex moves along it. False where either end has no place on the curves.
  bool point_on_line(VertexId a, VertexId b, double fraction, CurveLocation& location, Vector3& position) {
    const CurveLocation &at_a = curve_[a.index()], &at_b = curve_[b.index()];
    if ((!at_a.edge.valid() && !at_a.vertex.valid()) || (!at_b.edge.valid() && !at_b.vertex.valid())) return false;
    if (!curves_.point_along(at_a, at_b, std::clamp(fraction, 0.1, 0.9), location)) return false;
    position = within_flat_envelope(position_at(location), curves_.triangle_near(location));
    return true;
  }

  // The cone the replaced triangles keep: θ, or their own worst deviation where a coarse input
  // already leaves θ (a unit mesh of a tight curvature can), but never beyond kSplitCone — so an
  // operation never makes the normals worse than they were, and never folds.
  double cone_of(const std::vector<std::uint32_t>& triangles) const {
    double worst = 1.0;
    for (std::uint32_t t : triangles) {
      const auto v = mesh_.triangle(TriangleId(t));
      const Vector3 unit = normalized(mesh_.triangle_normal_unnormalized(TriangleId(t)));
      for (int i = 0; i < 3; ++i) {
        if (normal_[v[i]] != Vector3{}) worst = std::min(worst, dot(unit, normal_[v[i]]));
      }
    }
    return std::max(kSplitCone, std::min(cos_theta_, worst));
  }

  bool check_shapes(const std::vector<Candidate>& changed, double floor) {
    for (const Candidate& k : changed) {
      const Vector3 normal = cross(k.points[1] - k.points[0], k.points[2] - k.points[0]);
      const double scale = squared_norm(k.points[1] - k.points[0]) + squared_norm(k.points[2] - k.points[0]);
      if (!(squared_norm(normal) > 1e-20 * scale * scale)) {
        refuse(RemeshRefusal::kNormalCone);
        return false;
      }
      if (!(quality_of(k) >= floor)) {
        refuse(RemeshRefusal::kQuality);
        return false;
      }
    }
    return true;
  }
  // A triangle along a ridge with all its vertices on lines has its centre near the crease, where
  // the support's nearest point may lie across it, on the side the triangle does not follow. The
  // cone then holds if the support's normal nearest a point between the centre and one vertex is
  // within it (each still a point of the triangle; the fold the cone guards against leaves every
  // one of them out).
  bool normal_in_cone_off_centre(const Candidate& k, const Vector3& unit, double cos_cone) const {
    for (int i = 0; i < 3; ++i) {
      const Vector3 p = (4.0 * k.points[i] + k.points[(i + 1) % 3] + k.points[(i + 2) % 3]) / 6.0;
      const ClosestPoint closest = support_.closest_point(p);  // global: a walk stops on the crease
      if (dot(unit, closest.on_support.normal) >= cos_cone) return true;
    }
    return false;
  }
  // The surface side: centres and the edges at `moved` (each once, as (moved, next) of a triangle)
  // near the input, normals in the cone. `extra_edge` (a flip's new edge) is checked too.
  bool check_surface(const std::vector<Candidate>& changed, std::uint32_t moved, const Vector3* extra_edge, double cos_cone) {
    // The new or moved vertex itself (a feature line's curve may also leave the flat envelope).
    for (int i = 0; moved != kNoMovedVertex && i < 3; ++i) {
      TriangleId start(hint_of(moved));
      if (changed.front().vertices[i] == moved && !near_flat_input(changed.front().points[i], start)) {
        refuse(RemeshRefusal::kSurfaceEnvelope);
        return false;
      }
    }
    for (const Candidate& k : changed) {
      const Vector3 unit = normalized(cross(k.points[1] - k.points[0], k.points[2] - k.points[0]));
      for (int i = 0; i < 3; ++i) {
        if (has_normal(k.vertices[i]) && !(dot(unit, normal_of(k.vertices[i])) >= cos_cone)) {
          refuse(RemeshRefusal::kNormalCone);
          return false;
        }
      }
      // The cone at the smooth vertices above is the paper's P1. A triangle with only feature
      // vertices (on ridges, corners, boundaries) has none: its normal is compared with the
      // support's at its centre instead, found by a global search (a feature vertex's triangle may
      // lie across a ridge, where a walk would stop on the crease).
      if (!has_normal(k.vertices[0]) && !has_normal(k.vertices[1]) && !has_normal(k.vertices[2])) {
        const Vector3 centre = (k.points[0] + k.points[1] + k.points[2]) / 3.0;
        Vector3 normal;
        if (!near_input(centre, kNone, &normal)) {
          refuse(RemeshRefusal::kSurfaceEnvelope);
          return false;
        }
        if (!(dot(unit, normal) >= cos_cone) && !normal_in_cone_off_centre(k, unit, cos_cone)) {
          refuse(RemeshRefusal::kNormalCone);
          return false;
        }
      }
      // A barycentric grid of step about ε along the longest edge (2 to 8 divisions), against the
      // flat input: the distance to a piecewise-flat surface does not peak at edge midpoints.
      const double longest = std::sqrt(std::max({squared_norm(k.points[1] - k.points[0]), squared_norm(k.points[2] - k.points[1]),
                                                 squared_norm(k.points[0] - k.points[2])}));
      const int n = std::clamp(static_cast<int>(std::ceil(longest / epsilon_)), 2, 8);
      TriangleId start = TriangleId::invalid();
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; i + j <= n; ++j) {
          const int l = n - i - j;
          if (i == n || j == n || l == n) continue;  // the corners: vertices, checked when placed
          const Vector3 p = (static_cast<double>(i) * k.points[0] + static_cast<double>(j) * k.points[1] +
                             static_cast<double>(l) * k.points[2]) / static_cast<double>(n);
          // Start from the previous point's triangle (the grid walks in small steps), the first time
          // from the nearest corner's.
          if (!start.valid()) start = TriangleId(hint_of(k.vertices[i >= j && i >= l ? 0 : (j >= l ? 1 : 2)]));
          if (!near_flat_input(p, start)) {
            refuse(RemeshRefusal::kSurfaceEnvelope);
            return false;
          }
        }
      }
      // Each edge again at its own step of at most ε/2 where the grid's is longer: the distance
      // back to a creased input peaks on the result's edges, between the grid's points. The ball's
      // rim too: its edges were checked when made, but flat_within descends from a start triangle
      // and may answer otherwise from another (leaving the rim out changed 15 of the 76 rows).
      for (int e = 0; e < 3; ++e) {
        const Vector3& from = k.points[e];
        const Vector3& to = k.points[(e + 1) % 3];
        const int divisions = edge_divisions(from, to);
        if (divisions <= n) continue;  // the grid's own points on this edge are as close
        // An edge between two new triangles once, from the one that has it in increasing order.
        const std::uint32_t a = k.vertices[e], b = k.vertices[(e + 1) % 3];
        if (a > b && std::any_of(changed.begin(), changed.end(), [&](const Candidate& other) {
              for (int f = 0; f < 3; ++f) {
                if (other.vertices[f] == b && other.vertices[(f + 1) % 3] == a) return true;
              }
              return false;
            })) {
          continue;
        }
        TriangleId edge_start(hint_of(k.vertices[e]));
        for (int step = 1; step < divisions; ++step) {
          if (!near_flat_input(from + (static_cast<double>(step) / divisions) * (to - from), edge_start)) {
            refuse(RemeshRefusal::kSurfaceEnvelope);
            return false;
          }
        }
      }
      for (int i = 0; i < 3; ++i) {
        if (k.vertices[i] != moved) continue;
        TriangleId middle_start(hint_of(moved));
        if (!near_flat_input(0.5 * (k.points[i] + k.points[(i + 1) % 3]), middle_start)) {
          refuse(RemeshRefusal::kSurfaceEnvelope);
          return false;
        }
      }
    }
    TriangleId extra_start(hint_of(changed.front().vertices[0]));
    if (extra_edge && !near_flat_input(0.5 * (extra_edge[0] + extra_edge[1]), extra_start)) {
      refuse(RemeshRefusal::kSurfaceEnvelope);
      return false;
    }
    return true;
  }

  // ----- the input side: samples of the reference attached to working triangles ------------------
  void build_samples() {
    sample_head_.assign(mesh_.triangle_slot_count(), kNone);
    const auto attach = [&](const Vector3& p, std::uint32_t t) {
      sample_position_.push_back(p);
      sample_next_.push_back(sample_head_[t]);
      sample_head_[t] = static_cast<std::uint32_t>(sample_position_.size() - 1);
    };
    for (std::uint32_t v = 0; v < mesh_.vertex_slot_count(); ++v) {
      if (mesh_.is_vertex_alive(VertexId(v))) attach(mesh_.position(VertexId(v)), hint_[v]);
    }
    for (std::uint32_t t = 0; t < mesh_.triangle_slot_count(); ++t) {
      if (!mesh_.is_triangle_alive(TriangleId(t))) continue;
      const auto v = mesh_.triangle(TriangleId(t));
      const Vector3 p[3] = {mesh_.position(VertexId(v[0])), mesh_.position(VertexId(v[1])), mesh_.position(VertexId(v[2]))};
      // A barycentric grid of step about ε along the longest edge (2 to 8 divisions): its interior
      // points. Edges are sampled apart, at a step of at most ε/2 (edge_divisions), each once
      // (from the triangle with the smaller corner): along a crease between large flat triangles
      // the smooth result cuts the corner, and the distance back to it peaks there.
      const double longest = std::sqrt(std::max({squared_norm(p[1] - p[0]), squared_norm(p[2] - p[1]), squared_norm(p[0] - p[2])}));
      const int n = std::clamp(static_cast<int>(std::ceil(longest / epsilon_)), 2, 8);
      bool owns_edge[3];
      for (int e = 0; e < 3; ++e) {
        const Corner c = M::corner(TriangleId(t), e);
        const Corner across = mesh_.opposite(c);
        owns_edge[e] = !across.valid() || across.index() > c.index();
      }
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; i + j <= n; ++j) {
          const int l = n - i - j;
          if (i == n || j == n || l == n) continue;  // vertices: attached above
          if (i == 0 || j == 0 || l == 0) continue;  // on an edge: below
          attach((static_cast<double>(i) * p[0] + static_cast<double>(j) * p[1] + static_cast<double>(l) * p[2]) / static_cast<double>(n), t);
        }
      }
      for (int e = 0; e < 3; ++e) {
        if (!owns_edge[e]) continue;
        const Vector3& from = p[(e + 1) % 3];
        const Vector3& to = p[(e + 2) % 3];
        // An edge shorter than ε/2 needs no point between its ends (a dense input: vertices suffice).
        const int divisions = edge_divisions(from, to);
        for (int k = 1; k < divisions; ++k) attach(from + (static_cast<double>(k) / divisions) * (to - from), t);
      }
    }
  }
  // Every sample of `old_triangles` must be within ε of a changed triangle or of one of `others`
  // (unchanged triangles); the choice is kept in samples_/targets_ for commit_samples.
  bool check_input(const std::vector<std::uint32_t>& old_triangles, const std::vector<Candidate>& changed,
                   const std::vector<std::uint32_t>& others) {
    samples_.clear();
    targets_.clear();
    prepared_changed_.clear();
    for (const Candidate& k : changed) prepared_changed_.emplace_back(k.points[0], k.points[1], k.points[2]);
    for (std::uint32_t t : old_triangles) {
      // The changed triangle in the sample's own slot first: first fit is enough for the bound,
      // and most samples stay where they were.
      std::uint32_t own = 0;
      while (own < changed.size() && changed[own].slot != t) ++own;
      for (std::uint32_t s = sample_head_[t]; s != kNone; s = sample_next_[s]) {
        const Vector3& p = sample_position_[s];
        std::uint32_t target = kNone;
        if (own < changed.size() && prepared_changed_[own].within(p, input_epsilon_squared_)) target = own;
        for (std::uint32_t i = 0; i < changed.size() && target == kNone; ++i) {
          if (i != own && prepared_changed_[i].within(p, input_epsilon_squared_)) target = i;
        }
        for (std::uint32_t i = 0; i < others.size() && target == kNone; ++i) {
          const auto v = mesh_.triangle(TriangleId(others[i]));
          if (squared_distance_to_triangle(p, mesh_.position(VertexId(v[0])), mesh_.position(VertexId(v[1])),
                                           mesh_.position(VertexId(v[2]))) <= input_epsilon_squared_) {
            target = static_cast<std::uint32_t>(changed.size()) + i;
          }
        }
        if (target == kNone) {
          refuse(RemeshRefusal::kInputEnvelope);
          return false;
        }
        samples_.push_back(s);
        targets_.push_back(target);
      }
    }
    return true;
  }
  void commit_samples(const std::vector<std::uint32_t>& old_triangles, const std::vector<Candidate>& changed,
                      const std::vector<std::uint32_t>& others) {
    if (sample_head_.size() < mesh_.triangle_slot_count()) sample_head_.resize(mesh_.triangle_slot_count(), kNone);
    // Every operation commits through here: its triangles' vertices are the ones whose
    // neighbourhood changed, so the later passes look at them again.
    for (const Candidate& k : changed) {
      for (std::uint32_t v : k.vertices) touched_[v] = clock_;
    }
    for (std::uint32_t t : old_triangles) sample_head_[t] = kNone;
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      const std::uint32_t target = targets_[i];
      const std::uint32_t slot = target < changed.size() ? changed[target].slot : others[target - changed.size()];
      sample_next_[samples_[i]] = sample_head_[slot];
      sample_head_[slot] = samples_[i];
    }
  }

  bool check_crossings(const std::vector<Candidate>& changed, const std::vector<std::uint32_t>& excluded) {
    if (!crosses_nearby(changed, *grid_, mesh_, excluded)) return true;
    refuse(RemeshRefusal::kSelfIntersection);
    return false;
  }
  void build_grid() {
    double total = 0.0;
    std::size_t count = 0;
    for (std::uint32_t t = 0; t < mesh_.triangle_slot_count(); ++t) {
      if (!mesh_.is_triangle_alive(TriangleId(t))) continue;
      const auto v = mesh_.triangle(TriangleId(t));
      total += distance(mesh_.position(VertexId(v[0])), mesh_.position(VertexId(v[1])));
      ++count;
    }
    grid_.emplace(2.0 * std::max(total / static_cast<double>(std::max<std::size_t>(count, 1)), 1e-9), mesh_.triangle_slot_count());
    for (std::uint32_t t = 0; t < mesh_.triangle_slot_count(); ++t) {
      if (!mesh_.is_triangle_alive(TriangleId(t))) continue;
      const auto v = mesh_.triangle(TriangleId(t));
      grid_->insert(t, mesh_.position(VertexId(v[0])), mesh_.position(VertexId(v[1])), mesh_.position(VertexId(v[2])));
    }
  }
  void update_grid(const std::vector<std::uint32_t>& removed, const std::vector<Candidate>& changed) {
    grid_->grow(mesh_.triangle_slot_count());
    for (std::uint32_t t : removed) grid_->remove(t);
    for (const Candidate& k : changed) grid_->insert(k.slot, k.points[0], k.points[1], k.points[2]);
  }
  void grow_vertex_data() {
    const std::uint32_t slots = mesh_.vertex_slot_count();
    if (metric_.size() >= slots) return;
    metric_.resize(slots);
    hint_.resize(slots);
    curve_.resize(slots);
    normal_.resize(slots);
    touched_.resize(slots, clock_);
    attempted_.resize(slots, 0);
  }

  // Where a split puts its new point.
  enum class SplitPlace {
    kOnSupport,  // on a feature line, the line's curve; else the support's point nearest the chord's
    kOnChord,    // the chord's point itself: no point of the surface moves (the repair's last resort)
  };
  // The new point at `fraction` of the edge from vertex(next(c)) to vertex(prev(c)), placed as
  // `place` says.
  bool try_split(Corner c, double quality_floor = kSplitQualityFloor, double fraction = 0.5, SplitPlace place = SplitPlace::kOnSupport);
  // Repair pass: the edge of t cut where the pieces are predicted best, when that is not its middle.
  bool try_split_off_centre(TriangleId t, SplitPlace place = SplitPlace::kOnSupport);
  // merge_ridge_lines: the sliver rule of collapse_merges_ridge_lines instead of the feature rule.
  bool try_collapse(Corner c, bool merge_ridge_lines = false);
  // A cap whose long edge is a ridge between two line vertices, its obtuse smooth vertex nearly on
  // that edge: the edge is flipped away and the vertex moved onto the line's curve at its foot,
  // where it joins the line (the two cap edges become the ridge). Repair pass only.
  bool try_fold_cap_onto_line(TriangleId t);
  // Both triangles on a ridge edge are caps, their smooth apexes nearly on it: a fold of one
  // leaves the other apex as flat over the new edge, so both apexes go to one point of the line's
  // curve between their feet, where they become one line vertex (the flip of the edge and the
  // collapse of the new one, checked as one change). Repair pass only.
  bool try_fold_both_caps_onto_line(TriangleId t);
  // short_edge: called by the collapse pass for an edge below 1/√2 (else by the repair pass for a
  // triangle below the floor).
  bool try_collapse_to_middle(Corner c, bool short_edge = false);
  bool try_flip(Corner c, double required_gain);
  // persist: on a refusal, try the shorter steps that also gain (the repair pass).
  bool try_relocate(VertexId v, TriangleId toward = TriangleId::invalid(), bool persist = false);
  // The ridge merge of c's edge after flipping away the edges that make the link condition refuse it.
  bool try_unlink_and_merge(Corner c);
  // To `fraction` of the line's path between v's two line neighbours (the middle by default).
  bool try_relocate_on_line(VertexId v, double fraction = 0.5);
  // The common end of both moves: v (whose ball is ball_) to moved_to with its new metric, normal
  // and hint, under every check; on refusal v keeps what it had.
  bool try_move(VertexId v, const Vector3& moved_to, const Value& metric, const Vector3& normal, std::uint32_t hint,
                double old_min_quality, double cone);

  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  static constexpr std::uint32_t kNoMovedVertex = 0xFFFFFFFDu;

  SurfaceMesh& mesh_;
  const GeometricSupport& support_;
  const SurfaceMesh& reference_;
  FeatureCurves curves_;
  double epsilon_, epsilon_squared_, check_epsilon_, check_epsilon_squared_, input_epsilon_squared_, cos_theta_, min_quality_;
  std::vector<Value> metric_;
  std::vector<typename Kind::Size> reference_size_;  // per reference vertex
  std::vector<std::uint32_t> hint_;                  // reference triangle of each working vertex
  std::vector<CurveLocation> curve_;                 // feature vertices: place on the lines
  std::vector<Vector3> normal_;                      // smooth vertices: the support's normal; else zero
  std::optional<TriangleGrid> grid_;
  double grid_triangle_count_ = 0.0;
  std::vector<Vector3> sample_position_;
  std::vector<std::uint32_t> sample_next_, sample_head_;
  // The new vertex of a split while it is checked.
  Value pending_metric_{};
  std::uint32_t pending_hint_ = 0;
  Vector3 pending_normal_;
  // Scratch, reused so the operations do not allocate once warmed up.
  std::vector<Candidate> changed_;
  std::vector<PreparedTriangle> prepared_reference_, prepared_changed_;
  std::vector<std::uint32_t> ball_, others_, old_triangles_, samples_, targets_, neighbours_;
  struct EdgeEntry {
    double length;
    std::uint32_t a, b;
  };
  std::vector<EdgeEntry> edges_;
  // The active set (MMG's "base" marks): each pass bumps the clock; a commit stamps the vertices of
  // its triangles; a vertex or edge whose neighbourhood is unchanged since its last refused attempt
  // is not tried again — the result would be the same.
  std::uint32_t clock_ = 1;
  std::vector<std::uint32_t> touched_, attempted_;
  std::uint32_t last_flip_pass_ = 0, last_collapse_pass_ = 0;

 public:
  void start_pass() {
    ++clock_;
    // The hash is kept up to date by every commit; it is rebuilt only when the triangles' number
    // (hence their size, for which its cells were chosen) changed by half since it was built.
    const double count = mesh_.triangle_count();
    if (!grid_ || count > 1.5 * grid_triangle_count_ || count < grid_triangle_count_ / 1.5) {
      build_grid();
      grid_triangle_count_ = count;
    }
  }
};

template <class Kind>
bool Remesher<Kind>::try_split(Corner c, double quality_floor, double fraction, SplitPlace place) {
  operation_ = 0;
  const VertexId a = mesh_.vertex(M::next(c)), b = mesh_.vertex(M::prev(c)), x0 = mesh_.vertex(c);
  const Corner o = mesh_.opposite(c);
  const std::uint8_t edge = mesh_.edge_tags(c);
  Vector3 position;
  CurveLocation location;
  const bool on_line = edge & kFeatureEdgeTags;
  const Vector3 on_chord = (1.0 - fraction) * mesh_.position(a) + fraction * mesh_.position(b);
  if (on_line) {
    // The point at `fraction` of the line between a and b, on the reference's edge curves.
    if (!curve_[a.index()].vertex.valid() && !curve_[a.index()].edge.valid()) {
      refuse(RemeshRefusal::kFeature);
      return false;
    }
    if ((!curve_[b.index()].vertex.valid() && !curve_[b.index()].edge.valid()) ||
        !curves_.point_along(curve_[a.index()], curve_[b.index()], fraction, location)) {
      refuse(RemeshRefusal::kFeature);
      return false;
    }
    // On the line's curve, pulled toward the flat input where the curve bulges off it (a long
    // straight-chorded ridge between two corners: the hip's split of one was refused for 0.9ε).
    // At the chord's point instead, the line stays on the polyline the mesh had (the new vertex
    // keeps its place on the curve, where a later move along the line may take it).
    position = place == SplitPlace::kOnChord ? on_chord : within_flat_envelope(position_at(location), curves_.triangle_near(location));
    pending_metric_ = metric_at(location);
    pending_hint_ = curves_.triangle_near(location).index();
    pending_normal_ = Vector3{};
  } else {
    // From a smooth end's triangle (a feature end's may be across a ridge), else a global search.
    const ClosestPoint closest = has_normal(a.index())   ? support_.closest_point(on_chord, TriangleId(hint_[a.index()]))
                                 : has_normal(b.index()) ? support_.closest_point(on_chord, TriangleId(hint_[b.index()]))
                                                         : support_.closest_point(on_chord);
    position = place == SplitPlace::kOnChord ? on_chord : within_flat_envelope(closest.on_support.position, closest.on_support.triangle);
    pending_metric_ = metric_at(closest.on_support);
    pending_hint_ = closest.on_support.triangle.index();
    pending_normal_ = closest.on_support.normal;
  }
  changed_.clear();
  const TriangleId t0 = M::triangle_of(c);
  changed_.push_back({t0.index(), {x0.index(), a.index(), kPending}, {mesh_.position(x0), mesh_.position(a), position}});
  changed_.push_back({kPending, {x0.index(), kPending, b.index()}, {mesh_.position(x0), position, mesh_.position(b)}});
  old_triangles_.assign(1, t0.index());
  if (o.valid()) {
    const VertexId x1 = mesh_.vertex(o);
    const TriangleId t1 = M::triangle_of(o);
    changed_.push_back({t1.index(), {x1.index(), b.index(), kPending}, {mesh_.position(x1), mesh_.position(b), position}});
    changed_.push_back({kPending, {x1.index(), kPending, a.index()}, {mesh_.position(x1), position, mesh_.position(a)}});
    old_triangles_.push_back(t1.index());
  }
  // Never worse than the triangles it cuts: a sliver bounded by feature lines (every edge a ridge,
  // nothing to flip) only gets better by cutting its lines, and each half is no thinner than it.
  double old_quality = quality_of(t0);
  if (o.valid()) old_quality = std::min(old_quality, quality_of(M::triangle_of(o)));
  if (!check_shapes(changed_, std::min(quality_floor, old_quality))) return false;
  if (!check_surface(changed_, kPending, nullptr, kSplitCone)) return false;
  others_.clear();
  if (!check_input(old_triangles_, changed_, others_)) return false;
  if (!check_crossings(changed_, old_triangles_)) return false;

  const VertexId m = split_edge(mesh_, c, position);
  grow_vertex_data();
  metric_[m.index()] = pending_metric_;
  hint_[m.index()] = pending_hint_;
  normal_[m.index()] = pending_normal_;
  curve_[m.index()] = on_line ? location : CurveLocation{};
  if (on_line) mesh_.set_vertex_tags(m, static_cast<std::uint8_t>(kVertexRidge | ((edge & kEdgeBoundary) ? kVertexBoundary : 0)));
  // The split's new triangles: T2 across a–x0's new edge from T0, T3 likewise from T1.
  for (Candidate& k : changed_) {
    for (auto& v : k.vertices) {
      if (v == kPending) v = m.index();
    }
  }
  changed_[1].slot = M::triangle_of(mesh_.opposite(M::next(c))).index();
  if (o.valid()) changed_[3].slot = M::triangle_of(mesh_.opposite(M::next(o))).index();
  commit_samples(old_triangles_, changed_, others_);
  update_grid(old_triangles_, changed_);
  ++splits;
  if (place == SplitPlace::kOnChord) ++chord_splits;
  return true;
}

template <class Kind>
bool Remesher<Kind>::try_split_off_centre(TriangleId t, SplitPlace place) {
  // Where two ridges leave a corner at a narrow angle, the triangle between them has its corner's
  // angle fixed by the lines, and its best shape is the isosceles one: cut the longer ridge at the
  // shorter one's length from the corner. Likewise a cap is cut at its apex's foot. Each edge of t
  // is tried at the points that make one piece isosceles or cut at an apex's foot, predicted on
  // the chord (Euclidean shapes), best first; try_split then checks the real pieces. Measured
  // (CORNER_PROXIMITY=1 METRIC_FACTOR=0.5 bench/remesh_table 0.001): the MNI brain's worst
  // triangle 0.089 → 0.114, triangles below 0.3 35 → 33; Nefertiti 7 → 6.
  struct Cut {
    double predicted;
    int edge;
    double fraction;
  };
  std::array<Cut, 18> cuts{};
  int count = 0;
  const double current = quality_of(t);
  for (int i = 0; i < 3; ++i) {
    const Corner c = M::corner(t, i);
    const Corner o = mesh_.opposite(c);
    const Vector3 &pa = mesh_.position(mesh_.vertex(M::next(c))), &pb = mesh_.position(mesh_.vertex(M::prev(c)));
    const double ab = distance(pa, pb);
    if (!(ab > 0.0)) continue;
    for (const Corner apex_corner : {c, o}) {
      if (!apex_corner.valid()) continue;
      const Vector3& apex = mesh_.position(mesh_.vertex(apex_corner));
      for (const double f : {distance(pa, apex) / ab, 1.0 - distance(pb, apex) / ab, dot(apex - pa, pb - pa) / (ab * ab)}) {
        const double fraction = std::clamp(f, 0.15, 0.85);
        if (std::fabs(fraction - 0.5) < 0.05) continue;  // near the middle: left to the plain split
        const Vector3 m = (1.0 - fraction) * pa + fraction * pb;
        double predicted = 1.0;
        for (const Corner side : {c, o}) {
          if (!side.valid()) continue;
          const Vector3& x = mesh_.position(mesh_.vertex(side));
          const Vector3 &p = mesh_.position(mesh_.vertex(M::next(side))), &q = mesh_.position(mesh_.vertex(M::prev(side)));
          predicted = std::min({predicted, triangle_quality(x, p, m), triangle_quality(x, m, q)});
        }
        if (predicted > current) cuts[count++] = {predicted, i, fraction};
      }
    }
  }
  std::sort(cuts.begin(), cuts.begin() + count, [](const Cut& x, const Cut& y) { return x.predicted > y.predicted; });
  for (int k = 0; k < std::min(count, 3); ++k) {
    if (try_split(M::corner(t, cuts[k].edge), current, cuts[k].fraction, place)) return true;
  }
  return false;
}

template <class Kind>
bool Remesher<Kind>::try_unlink_and_merge(Corner c) {
  const Corner o = mesh_.opposite(c);
  if (!o.valid() || !collapse_merges_ridge_lines(mesh_, c) || check_collapse(mesh_, c) != TopologyRefusal::kLinkCondition) return false;
  const VertexId x = mesh_.vertex(M::next(c)), y = mesh_.vertex(M::prev(c));
  const VertexId apex = mesh_.vertex(c), other_apex = mesh_.vertex(o);
  // The neighbours of x that are also y's, the two apexes aside.
  VertexId shared[4];
  int count = 0;
  mesh_.for_each_corner_around(x, [&](Corner k) {
    const VertexId w = mesh_.vertex(M::next(k));
    if (w == y || w == apex || w == other_apex || count == 4) return;
    if (find_edge(y, w).valid() || find_edge(w, y).valid()) shared[count++] = w;
  });
  for (int i = 0; i < count; ++i) {
    for (const VertexId end : {x, y}) {
      Corner edge = find_edge(end, shared[i]);
      if (!edge.valid()) edge = find_edge(shared[i], end);
      // Gain 0: the flip need not raise the quality, only keep every check (the floor among them).
      if (edge.valid() && try_flip(edge, 0.0)) {
        if (check_collapse(mesh_, c) == TopologyRefusal::kLinkCondition) continue;
        const bool merged = try_collapse(c, true) || try_collapse(mesh_.opposite(c), true);
        if (merged) ++unlinked_merges;
        return merged;
      }
    }
  }
  return false;
}

template <class Kind>
bool Remesher<Kind>::try_collapse(Corner c, bool merge_ridge_lines) {
  operation_ = 1;
  const VertexId a = mesh_.vertex(M::next(c)), b = mesh_.vertex(M::prev(c));
  if (merge_ridge_lines ? !collapse_merges_ridge_lines(mesh_, c) : !collapse_keeps_features(mesh_, c)) {
    refuse(RemeshRefusal::kFeature);
    return false;
  }
  const TriangleId t0 = M::triangle_of(c);
  const Corner o = mesh_.opposite(c);
  const TriangleId t1 = o.valid() ? M::triangle_of(o) : TriangleId::invalid();
  gather_ball(a, ball_);
  changed_.clear();
  double old_min_quality = 1.0;
  const Vector3& pb = mesh_.position(b);
  for (std::uint32_t t : ball_) {
    old_min_quality = std::min(old_min_quality, quality_of(TriangleId(t)));
    if (TriangleId(t) == t0 || TriangleId(t) == t1) continue;
    changed_.push_back(candidate_of(TriangleId(t), b, pb, a));
  }
  if (makes_long_edge(changed_, b, pb)) {
    refuse(RemeshRefusal::kQuality);
    return false;
  }
  if (!check_shapes(changed_, std::min(min_quality_, old_min_quality))) return false;
  if (check_collapse(mesh_, c) != TopologyRefusal::kNone) {
    refuse(RemeshRefusal::kTopology);
    return false;
  }
  if (!check_surface(changed_, b.index(), nullptr, cone_of(ball_))) return false;
  gather_ball(b, others_);
  std::erase_if(others_, [&](std::uint32_t t) { return TriangleId(t) == t0 || TriangleId(t) == t1; });
  if (!check_input(ball_, changed_, others_)) return false;
  if (!check_crossings(changed_, ball_)) return false;
  commit_samples(ball_, changed_, others_);
  old_triangles_.clear();
  old_triangles_.push_back(t0.index());
  if (t1.valid()) old_triangles_.push_back(t1.index());
  for (const Candidate& k : changed_) old_triangles_.push_back(k.slot);
  update_grid(old_triangles_, changed_);
  const VertexId apex = mesh_.vertex(c), other_apex = o.valid() ? mesh_.vertex(o) : VertexId::invalid();
  collapse_edge(mesh_, c);
  ++collapses;
  if (merge_ridge_lines) {
    // The merged line's vertices become fixed corners; a split of a merged edge, which would
    // need one curve through both lines, is refused by the curve walk.
    ++ridge_merges;
    for (VertexId v : {b, apex, other_apex}) {
      if (v.valid()) mark_merged_feature_vertex(mesh_, v);
    }
  }
  return true;
}

template <class Kind>
bool Remesher<Kind>::try_collapse_to_middle(Corner c, bool short_edge) {
  // Both ends of an edge between two smooth vertices go to the point of the support between them.
  // A needle's short edge is refused both ways when the far end would take the triangles around it
  // out of the envelope; each end moving half the way often stays within it. Likewise a short
  // edge in a curved or stretched metric, where either end moving the whole way makes a long edge
  // or leaves the envelope.
  operation_ = 1;
  const VertexId a = mesh_.vertex(M::next(c)), b = mesh_.vertex(M::prev(c));
  if ((mesh_.vertex_tags(a) | mesh_.vertex_tags(b)) & (kFixedVertexTags | kLineVertexTags)) return false;
  if (!collapse_keeps_features(mesh_, c)) {
    refuse(RemeshRefusal::kFeature);
    return false;
  }
  if (check_collapse(mesh_, c) != TopologyRefusal::kNone) {
    refuse(RemeshRefusal::kTopology);
    return false;
  }
  const TriangleId t0 = M::triangle_of(c);
  const Corner o = mesh_.opposite(c);
  const TriangleId t1 = o.valid() ? M::triangle_of(o) : TriangleId::invalid();
  const ClosestPoint closest =
      support_.closest_point(0.5 * (mesh_.position(a) + mesh_.position(b)), TriangleId(hint_[a.index()]));
  const Vector3 middle = within_flat_envelope(closest.on_support.position, closest.on_support.triangle);
  gather_ball(a, ball_);
  gather_ball(b, others_);
  old_triangles_ = ball_;
  for (std::uint32_t t : others_) {
    if (TriangleId(t) != t0 && TriangleId(t) != t1) old_triangles_.push_back(t);
  }
  double old_min_quality = 1.0;
  std::size_t old_below_floor = 0;
  for (std::uint32_t t : old_triangles_) {
    const double q = quality_of(TriangleId(t));
    old_min_quality = std::min(old_min_quality, q);
    old_below_floor += q < min_quality_ ? 1 : 0;
  }
  const double cone = cone_of(old_triangles_);  // before b takes its new normal
  // The survivor b takes the middle's metric, normal and support triangle for the checks.
  const VertexState saved = state_of(b);
  set_state(b, {metric_at(closest.on_support), closest.on_support.normal, closest.on_support.triangle.index()});
  changed_.clear();
  for (std::uint32_t t : ball_) {
    if (TriangleId(t) != t0 && TriangleId(t) != t1) changed_.push_back(candidate_of(TriangleId(t), b, middle, a));
  }
  for (std::uint32_t t : others_) {
    if (TriangleId(t) != t0 && TriangleId(t) != t1) changed_.push_back(candidate_of(TriangleId(t), b, middle));
  }
  // Fewer triangles below the floor than before, not only a better worst one: the move touches
  // two balls, and trading one sliver for two thin triangles is no repair (the brain at 0.1%:
  // triangles below 0.3, 41 -> 44 without this rule).
  std::size_t new_below_floor = 0;
  for (const Candidate& k : changed_) new_below_floor += quality_of(k) < min_quality_ ? 1 : 0;
  // In the collapse pass, for a short edge: no more triangles below the floor than before, and no
  // new edge longer than the pass's guard (the split pass would cut it again).
  const bool refused = short_edge ? new_below_floor > old_below_floor || makes_long_edge(changed_, b, middle)
                                   : new_below_floor >= old_below_floor;
  if (refused) refuse(RemeshRefusal::kQuality);
  const double floor = std::min(short_edge ? std::max(min_quality_, kMiddleCollapseFloor) : min_quality_, old_min_quality);
  const std::vector<std::uint32_t> no_others;
  if (changed_.empty() || refused || !check_shapes(changed_, floor) ||
      !check_surface(changed_, b.index(), nullptr, cone) || !check_input(old_triangles_, changed_, no_others) ||
      !check_crossings(changed_, old_triangles_)) {
    set_state(b, saved);
    return false;
  }
  commit_samples(old_triangles_, changed_, no_others);
  update_grid(old_triangles_, changed_);
  collapse_edge(mesh_, c);
  mesh_.set_position(b, middle);
  ++collapses;
  ++middle_collapses;
  return true;
}

template <class Kind>
bool Remesher<Kind>::try_fold_cap_onto_line(TriangleId t) {
  operation_ = 2;
  // The obtuse corner (beyond 120°), opposite the long edge.
  const auto [obtuse, cosine] = widest_corner(t);
  if (!(cosine < -0.5)) return false;
  const Corner c = M::corner(t, obtuse);
  const Corner o = mesh_.opposite(c);
  // A ridge only: across a label interface the flip would move the labels; required edges stay.
  if (!o.valid() || mesh_.edge_tags(c) != kEdgeRidge || mesh_.label(t) != mesh_.label(M::triangle_of(o))) return false;
  const VertexId x0 = mesh_.vertex(c), x1 = mesh_.vertex(o), a = mesh_.vertex(M::next(c)), b = mesh_.vertex(M::prev(c));
  if (mesh_.vertex_tags(x0) & (kFixedVertexTags | kLineVertexTags | kVertexBoundary)) return false;
  if (check_flip(mesh_, c) != TopologyRefusal::kNone) return false;
  const Vector3 &pa = mesh_.position(a), &pb = mesh_.position(b), &p1 = mesh_.position(x1);
  CurveLocation location;
  Vector3 foot;
  if (!point_on_line(a, b, dot(mesh_.position(x0) - pa, pb - pa) / squared_norm(pb - pa), location, foot)) return false;
  gather_ball(x0, ball_);
  const TriangleId t1 = M::triangle_of(o);
  old_triangles_.assign(ball_.begin(), ball_.end());
  old_triangles_.push_back(t1.index());
  const double old_min_quality = worst_quality_of(old_triangles_), cone = cone_of(old_triangles_);
  const VertexState saved = put_on_line(x0, location);
  const auto restore = [&] { set_state(x0, saved); return false; };
  // The flipped pair first (check_surface reads the moved vertex from the first), as flip_edge
  // makes them: T0 = (x0, a, x1), T1 = (x1, b, x0); then the rest of x0's ball, x0 at the foot.
  changed_.clear();
  changed_.push_back({t.index(), {x0.index(), a.index(), x1.index()}, {foot, pa, p1}});
  changed_.push_back({t1.index(), {x1.index(), b.index(), x0.index()}, {p1, pb, foot}});
  for (std::uint32_t k : ball_) {
    if (TriangleId(k) != t) changed_.push_back(candidate_of(TriangleId(k), x0, foot));
  }
  if (!(worst_quality_of(changed_) > old_min_quality)) return restore();
  if (!check_shapes(changed_, std::min(min_quality_, old_min_quality))) return restore();
  const Vector3 new_edge[2] = {foot, p1};
  if (!check_surface(changed_, x0.index(), new_edge, cone)) return restore();
  others_.clear();
  if (!check_input(old_triangles_, changed_, others_) || !check_crossings(changed_, old_triangles_)) return restore();
  commit_samples(old_triangles_, changed_, others_);
  update_grid(old_triangles_, changed_);
  flip_edge(mesh_, c);
  mesh_.set_position(x0, foot);
  mesh_.set_vertex_tags(x0, static_cast<std::uint8_t>(mesh_.vertex_tags(x0) | kVertexRidge));
  // In the flipped pair x0–a is opposite prev(c) in T0, b–x0 opposite o in T1: now the ridge.
  mesh_.set_edge_tags(M::prev(c), kEdgeRidge);
  mesh_.set_edge_tags(o, kEdgeRidge);
  curve_[x0.index()] = location;
  ++caps_folded;
  ++flips;
  return true;
}

template <class Kind>
bool Remesher<Kind>::try_fold_both_caps_onto_line(TriangleId t) {
  operation_ = 1;
  // The long edge: the one opposite the widest angle, which must be a ridge between two triangles
  // of one label (the labels are not moved), its apexes both smooth.
  const Corner c = M::corner(t, widest_corner(t).first);
  const Corner o = mesh_.opposite(c);
  if (!o.valid() || mesh_.edge_tags(c) != kEdgeRidge || mesh_.label(t) != mesh_.label(M::triangle_of(o))) return false;
  const VertexId x0 = mesh_.vertex(c), x1 = mesh_.vertex(o), a = mesh_.vertex(M::next(c)), b = mesh_.vertex(M::prev(c));
  constexpr std::uint8_t kNotSmooth = kFixedVertexTags | kLineVertexTags | kVertexBoundary;
  if ((mesh_.vertex_tags(x0) | mesh_.vertex_tags(x1)) & kNotSmooth) return false;
  if ((mesh_.vertex_tags(a) | mesh_.vertex_tags(b)) & kVertexNonManifold) return false;
  if (mesh_.is_boundary_vertex(a) && mesh_.is_boundary_vertex(b)) return false;  // the collapse would pinch the boundary
  // Topology, as the flip then the collapse would see it: x0 and x1 not yet neighbours and sharing
  // only a and b (the link condition of the new edge), a and b each losing two triangles, and the
  // component keeping more than four vertices.
  if (check_flip(mesh_, c) != TopologyRefusal::kNone) {
    refuse(RemeshRefusal::kTopology);
    return false;
  }
  neighbours_.clear();
  mesh_.for_each_corner_around(x0, [&](Corner k) { neighbours_.push_back(mesh_.vertex(M::next(k)).index()); });
  int common = 0;
  mesh_.for_each_corner_around(x1, [&](Corner k) {
    common += std::find(neighbours_.begin(), neighbours_.end(), mesh_.vertex(M::next(k)).index()) != neighbours_.end();
  });
  const std::size_t both_valences = neighbours_.size() + static_cast<std::size_t>(mesh_.valence(x1));
  if (common != 2 || mesh_.valence(a) < 5 || mesh_.valence(b) < 5 || both_valences <= 6 || both_valences > 60) {
    refuse(RemeshRefusal::kTopology);
    return false;
  }
  // The point of the curve between the two apexes' feet.
  const Vector3 &pa = mesh_.position(a), &pb = mesh_.position(b);
  const double along = 0.5 * dot(mesh_.position(x0) + mesh_.position(x1) - 2.0 * pa, pb - pa) / squared_norm(pb - pa);
  CurveLocation location;
  Vector3 foot;
  if (!point_on_line(a, b, along, location, foot)) {
    refuse(RemeshRefusal::kFeature);
    return false;
  }
  const TriangleId t1 = M::triangle_of(o);
  gather_ball(x0, ball_);
  gather_ball(x1, others_);
  old_triangles_ = ball_;
  old_triangles_.insert(old_triangles_.end(), others_.begin(), others_.end());
  const double old_min_quality = worst_quality_of(old_triangles_), cone = cone_of(old_triangles_);
  const VertexState saved = put_on_line(x0, location);
  const auto restore = [&] { set_state(x0, saved); return false; };
  changed_.clear();
  for (std::uint32_t k : ball_) {
    if (TriangleId(k) != t) changed_.push_back(candidate_of(TriangleId(k), x0, foot));
  }
  for (std::uint32_t k : others_) {
    if (TriangleId(k) != t1) changed_.push_back(candidate_of(TriangleId(k), x0, foot, x1));
  }
  if (!(worst_quality_of(changed_) > old_min_quality)) {
    refuse(RemeshRefusal::kQuality);
    return restore();
  }
  if (!check_shapes(changed_, std::min(min_quality_, old_min_quality))) return restore();
  if (!check_surface(changed_, x0.index(), nullptr, cone)) return restore();
  const std::vector<std::uint32_t> no_others;
  if (!check_input(old_triangles_, changed_, no_others) || !check_crossings(changed_, old_triangles_)) return restore();
  commit_samples(old_triangles_, changed_, no_others);
  update_grid(old_triangles_, changed_);
  // As in the single fold: after the flip T0 = (x0, a, x1) in t and T1 = (x1, b, x0) in t1, and
  // x0–a, b–x0 become the ridge; the collapse of x1 onto x0 then merges x1–a into x0–a and b–x1
  // into b–x0 (their tags joined), and removes t and t1.
  flip_edge(mesh_, c);
  mesh_.set_edge_tags(M::prev(c), kEdgeRidge);
  mesh_.set_edge_tags(o, kEdgeRidge);
  const Corner onto_x0 = find_edge(x1, x0);
  collapse_edge(mesh_, onto_x0);
  mesh_.set_position(x0, foot);
  mesh_.set_vertex_tags(x0, static_cast<std::uint8_t>(mesh_.vertex_tags(x0) | kVertexRidge));
  curve_[x0.index()] = location;
  ++double_caps_folded;
  ++collapses;
  return true;
}

template <class Kind>
bool Remesher<Kind>::try_flip(Corner c, double required_gain) {
  operation_ = 2;
  const Corner o = mesh_.opposite(c);
  if (!o.valid() || (mesh_.edge_tags(c) & kFeatureEdgeTags)) return false;
  if (check_flip(mesh_, c) != TopologyRefusal::kNone) return false;
  const VertexId x0 = mesh_.vertex(c), x1 = mesh_.vertex(o);
  const VertexId a = mesh_.vertex(M::next(c)), b = mesh_.vertex(M::prev(c));
  const TriangleId t0 = M::triangle_of(c), t1 = M::triangle_of(o);
  const double before = std::min(quality_of(t0), quality_of(t1));
  changed_.clear();
  changed_.push_back({t0.index(), {x0.index(), a.index(), x1.index()}, {mesh_.position(x0), mesh_.position(a), mesh_.position(x1)}});
  changed_.push_back({t1.index(), {x1.index(), b.index(), x0.index()}, {mesh_.position(x1), mesh_.position(b), mesh_.position(x0)}});
  const double after = std::min(quality_of(changed_[0]), quality_of(changed_[1]));
  if (!(after > required_gain * before)) return false;
  if (!check_shapes(changed_, std::min(min_quality_, before))) return false;
  const Vector3 new_edge[2] = {mesh_.position(x0), mesh_.position(x1)};
  old_triangles_.assign({t0.index(), t1.index()});
  if (!check_surface(changed_, kNoMovedVertex, new_edge, cone_of(old_triangles_))) return false;
  others_.clear();
  if (!check_input(old_triangles_, changed_, others_)) return false;
  if (!check_crossings(changed_, old_triangles_)) return false;
  commit_samples(old_triangles_, changed_, others_);
  update_grid(old_triangles_, changed_);
  flip_edge(mesh_, c);
  ++flips;
  return true;
}

template <class Kind>
bool Remesher<Kind>::try_relocate(VertexId v, TriangleId toward, bool persist) {
  operation_ = 3;
  if (mesh_.vertex_tags(v) & (kFixedVertexTags | kLineVertexTags)) return false;
  gather_ball(v, ball_);
  const Vector3 p = mesh_.position(v);
  const Vector3& n = normal_[v.index()];
  const Value& metric = metric_[v.index()];
  // The optimal position in the metric: the mean of the points that would make each triangle of
  // the ball equilateral in v's metric over its opposite edge (in the tangent plane); with
  // `toward`, that triangle's point alone.
  Vector3 target;
  double old_min_quality = 1.0;
  std::size_t contributions = 0;
  const SymmetricMatrix3 tensor = Kind::to_tensor(metric);
  for (std::uint32_t t : ball_) {
    old_min_quality = std::min(old_min_quality, quality_of(TriangleId(t)));
    if (toward.valid() && TriangleId(t) != toward) continue;
    ++contributions;
    const auto tri = mesh_.triangle(TriangleId(t));
    int slot = 0;
    while (tri[slot] != v.index()) ++slot;
    const Vector3& q1 = mesh_.position(VertexId(tri[(slot + 1) % 3]));
    const Vector3& q2 = mesh_.position(VertexId(tri[(slot + 2) % 3]));
    const Vector3 e = q2 - q1;
    Vector3 w = cross(n, e);  // in the tangent plane, toward v (the triangle (v, q1, q2) turns counter-clockwise)
    const double ee = tensor.quadratic_form(e);
    w = w - (dot(e, tensor * w) / ee) * e;
    const double ww = tensor.quadratic_form(w);
    if (!(ee > 0.0) || !(ww > 0.0)) return false;
    target += 0.5 * (q1 + q2) + (0.8660254037844386 * std::sqrt(ee / ww)) * w;
  }
  if (contributions == 0) return false;
  target = target / static_cast<double>(contributions);
  target = target - dot(target - p, n) * n;
  // A cheap first look, in the tangent plane with v's metric: most vertices of a settled mesh do
  // not gain, and the projection onto the support costs more than this.
  // Where the full step does not gain (the mean of the ideal points can be a compromise that
  // leaves the worst triangle as it is), half and a quarter of it are tried. With `persist` (the
  // repair pass) a shorter step that gains is also tried when a longer one was refused by the
  // checks: near a feature of the input narrower than the triangle, the envelope may hold the
  // vertex to a fraction of the way.
  const Vector3 step = target - p;
  const double cone = cone_of(ball_);  // before v takes its new normal
  for (const double fraction : {1.0, 0.5, 0.25}) {
    target = p + fraction * step;
    double tangent_min_quality = 1.0;
    for (std::uint32_t t : ball_) tangent_min_quality = std::min(tangent_min_quality, quality_of(candidate_of(TriangleId(t), v, target)));
    if (!(tangent_min_quality > kRelocationGain * old_min_quality)) continue;
    const ClosestPoint closest = support_.closest_point(target, TriangleId(hint_[v.index()]));
    const Vector3 moved_to = within_flat_envelope(closest.on_support.position, closest.on_support.triangle);
    if (squared_norm(moved_to - p) < 1e-12 * epsilon_squared_) return false;
    if (try_move(v, moved_to, metric_at(closest.on_support), closest.on_support.normal, closest.on_support.triangle.index(),
                 old_min_quality, cone)) {
      return true;
    }
    if (!persist) return false;
  }
  return false;
}

template <class Kind>
bool Remesher<Kind>::try_move(VertexId v, const Vector3& moved_to, const Value& metric, const Vector3& normal, std::uint32_t hint,
                              double old_min_quality, double cone) {
  const VertexState saved = state_of(v);
  set_state(v, {metric, normal, hint});
  changed_.clear();
  double new_min_quality = 1.0;
  for (std::uint32_t t : ball_) {
    changed_.push_back(candidate_of(TriangleId(t), v, moved_to));
    new_min_quality = std::min(new_min_quality, quality_of(changed_.back()));
  }
  const auto restore = [&] {
    set_state(v, saved);
    return false;
  };
  if (!(new_min_quality > kRelocationGain * old_min_quality)) return restore();
  if (!check_shapes(changed_, 0.0) || !check_surface(changed_, v.index(), nullptr, cone)) return restore();
  others_.clear();
  if (!check_input(ball_, changed_, others_) || !check_crossings(changed_, ball_)) return restore();
  commit_samples(ball_, changed_, others_);
  update_grid(ball_, changed_);
  mesh_.set_position(v, moved_to);
  ++relocations;
  return true;
}

template <class Kind>
bool Remesher<Kind>::try_relocate_on_line(VertexId v, double fraction) {
  operation_ = 3;
  const std::uint8_t tags = mesh_.vertex_tags(v);
  if ((tags & kFixedVertexTags) || !(tags & kLineVertexTags)) return false;
  const CurveLocation& here = curve_[v.index()];
  if (!here.edge.valid() && !here.vertex.valid()) return false;
  VertexId ends[2];
  int count = 0;
  gather_ball(v, ball_);
  mesh_.for_each_corner_around(v, [&](Corner c) {
    // The edge v–vertex(next(c)) is opposite prev(c); a boundary fan's last edge is opposite next(c).
    for (const Corner edge : {M::prev(c), M::next(c)}) {
      if (!(mesh_.edge_tags(edge) & kFeatureEdgeTags)) continue;
      const VertexId other = edge == M::prev(c) ? mesh_.vertex(M::next(c)) : mesh_.vertex(M::prev(c));
      if ((count == 0 || ends[0] != other) && (count < 2 || ends[1] != other)) {
        if (count < 2) ends[count] = other;
        ++count;
      }
    }
  });
  if (count != 2) return false;
  CurveLocation target;
  Vector3 moved_to;
  if (!point_on_line(ends[0], ends[1], fraction, target, moved_to)) return false;
  const Vector3 p = mesh_.position(v);
  if (squared_norm(moved_to - p) < 1e-12 * epsilon_squared_) return false;
  const double old_min_quality = worst_quality_of(ball_);
  const double cone = cone_of(ball_);
  // A line vertex has no single normal (zero: the cone is taken at its smooth neighbours).
  if (!try_move(v, moved_to, metric_at(target), Vector3{}, curves_.triangle_near(target).index(), old_min_quality, cone)) return false;
  curve_[v.index()] = target;
  return true;
}

template <class Kind>
std::size_t Remesher<Kind>::split_pass(double quality_floor) {
  start_pass();
  edges_.clear();
  for (std::uint32_t c = 0; c < 3 * mesh_.triangle_slot_count(); ++c) {
    const Corner corner(c);
    if (!mesh_.is_triangle_alive(M::triangle_of(corner))) continue;
    const Corner o = mesh_.opposite(corner);
    if (o.valid() && o.index() < c) continue;
    const VertexId a = mesh_.vertex(M::next(corner)), b = mesh_.vertex(M::prev(corner));
    const double l = length(a, b);
    if (l > kLongEdge) edges_.push_back({l, a.index(), b.index()});
  }
  // Longest first, so the sizes settle from the coarsest places down.
  std::sort(edges_.begin(), edges_.end(), [](const EdgeEntry& x, const EdgeEntry& y) { return x.length > y.length; });
  std::size_t done = 0;
  for (const EdgeEntry& entry : edges_) {
    Corner c = find_edge(VertexId(entry.a), VertexId(entry.b));
    if (!c.valid()) c = find_edge(VertexId(entry.b), VertexId(entry.a));
    if (!c.valid()) continue;
    if (try_split(c, quality_floor)) ++done;
  }
  return done;
}

template <class Kind>
std::size_t Remesher<Kind>::collapse_pass() {
  start_pass();
  const std::uint32_t previous_pass = last_collapse_pass_;
  last_collapse_pass_ = clock_;
  edges_.clear();
  for (std::uint32_t c = 0; c < 3 * mesh_.triangle_slot_count(); ++c) {
    const Corner corner(c);
    if (!mesh_.is_triangle_alive(M::triangle_of(corner))) continue;
    const Corner o = mesh_.opposite(corner);
    if (o.valid() && o.index() < c) continue;
    const VertexId a = mesh_.vertex(M::next(corner)), b = mesh_.vertex(M::prev(corner));
    if (std::max(touched_[a.index()], touched_[b.index()]) < previous_pass) continue;  // refused before, nothing changed
    const double l = length(a, b);
    if (l < kShortEdge) edges_.push_back({l, a.index(), b.index()});
  }
  std::sort(edges_.begin(), edges_.end(), [](const EdgeEntry& x, const EdgeEntry& y) { return x.length < y.length; });
  std::size_t done = 0;
  for (const EdgeEntry& entry : edges_) {
    const VertexId a(entry.a), b(entry.b);
    if (!mesh_.is_vertex_alive(a) || !mesh_.is_vertex_alive(b)) continue;
    if (!(length(a, b) < kShortEdge)) continue;
    // Remove a onto b, else b onto a.
    const Corner forward = find_edge(a, b);
    if (forward.valid() && try_collapse(forward)) {
      ++done;
      continue;
    }
    const Corner backward = find_edge(b, a);
    if (backward.valid() && try_collapse(backward)) {
      ++done;
      continue;
    }
    // Else both ends to the middle. Measured over the 28 rows (CORNER_PROXIMITY=1 METRIC_FACTOR=0.5
    // bench/remesh_table, geometric meshes at 20°): unit edges 0.2-1.6 points higher on every row
    // (the anisotropic bunny at 0.1% 94.4% -> 96.0%), 3% fewer triangles, below 0.3 29 -> 28.
    if (forward.valid() && try_collapse_to_middle(forward, true)) ++done;
  }
  return done;
}

template <class Kind>
std::size_t Remesher<Kind>::flip_pass(double required_gain) {
  start_pass();
  const std::uint32_t previous_pass = last_flip_pass_;
  last_flip_pass_ = clock_;
  std::size_t done = 0;
  for (std::uint32_t c = 0; c < 3 * mesh_.triangle_slot_count(); ++c) {
    const Corner corner(c);
    if (!mesh_.is_triangle_alive(M::triangle_of(corner))) continue;
    const Corner o = mesh_.opposite(corner);
    if (!o.valid() || o.index() < c) continue;
    if (std::max({touched_[mesh_.vertex(corner).index()], touched_[mesh_.vertex(o).index()], touched_[mesh_.vertex(M::next(corner)).index()],
                  touched_[mesh_.vertex(M::prev(corner)).index()]}) < previous_pass) {
      continue;
    }
    if (try_flip(corner, required_gain)) ++done;
  }
  return done;
}

template <class Kind>
std::size_t Remesher<Kind>::relocation_pass() {
  start_pass();
  std::size_t done = 0;
  for (std::uint32_t v = 0; v < mesh_.vertex_slot_count(); ++v) {
    if (!mesh_.is_vertex_alive(VertexId(v)) || touched_[v] < attempted_[v]) continue;
    attempted_[v] = clock_;
    if (mesh_.vertex_tags(VertexId(v)) & kLineVertexTags ? try_relocate_on_line(VertexId(v)) : try_relocate(VertexId(v))) ++done;
  }
  return done;
}

template <class Kind>
std::size_t Remesher<Kind>::repair_pass() {
  // Triangles still below the floor: every flip that raises the local minimum, every collapse of
  // one of their edges (both ways) and a move of each of their vertices, under all the checks.
  start_pass();
  std::size_t done = 0;
  for (std::uint32_t t = 0; t < mesh_.triangle_slot_count(); ++t) {
    if (!mesh_.is_triangle_alive(TriangleId(t)) || quality_of(TriangleId(t)) >= min_quality_) continue;
    bool repaired = false;
    for (int i = 0; i < 3 && !repaired; ++i) repaired = try_flip(M::corner(TriangleId(t), i), 1.0);
    for (int i = 0; i < 3 && !repaired; ++i) {
      const Corner c = M::corner(TriangleId(t), i);
      const Corner o = mesh_.opposite(c);
      repaired = try_collapse(c) || (o.valid() && try_collapse(o));
    }
    for (int i = 0; i < 3 && !repaired; ++i) repaired = try_collapse_to_middle(M::corner(TriangleId(t), i));
    // Then the collapses that merge the two ridge lines a sliver lies between, and a cap folded
    // onto the ridge it leans on.
    for (int i = 0; i < 3 && !repaired; ++i) {
      const Corner c = M::corner(TriangleId(t), i);
      const Corner o = mesh_.opposite(c);
      repaired = try_collapse(c, true) || (o.valid() && try_collapse(o, true));
    }
    // A merge the link condition refuses: its ends share a neighbour besides the two apexes (the
    // thin fins of a crumpled geometric mesh, where the surface folds back within ε). An edge to
    // that neighbour is flipped away when that flip is sound on its own (no triangle below the
    // floor), and the merge is tried again.
    for (int i = 0; i < 3 && !repaired; ++i) {
      if (!mesh_.is_triangle_alive(TriangleId(t))) break;
      repaired = try_unlink_and_merge(M::corner(TriangleId(t), i));
    }
    if (!repaired && mesh_.is_triangle_alive(TriangleId(t))) repaired = try_fold_cap_onto_line(TriangleId(t));
    if (!repaired && mesh_.is_triangle_alive(TriangleId(t))) repaired = try_fold_both_caps_onto_line(TriangleId(t));
    for (int i = 0; i < 3 && !repaired; ++i) {
      if (!mesh_.is_triangle_alive(TriangleId(t))) break;
      const VertexId corner_vertex = mesh_.vertex(M::corner(TriangleId(t), i));
      if (mesh_.vertex_tags(corner_vertex) & kLineVertexTags) {
        // Off the middle too: a line vertex next to a corner may do best nearer one end. Measured
        // at 0.5% (bench/remesh_table, corner proximity): triangles below 0.3 on the frog liver
        // 19 → 15 (anisotropic 26 → 21), the brain's anisotropic worst 0.059 → 0.099.
        for (const double fraction : {0.5, 0.35, 0.65, 0.2, 0.8}) {
          if ((repaired = try_relocate_on_line(corner_vertex, fraction))) break;
        }
      } else {
        // The ball's optimal position first; then the one that makes this triangle equilateral
        // (the mean of the ball's ideal points can leave the worst one as it is). Measured over
        // the 28 rows of the default tables: triangles below 0.3, 185 -> 180 (the brain at 0.5%
        // 25 -> 18, at 0.1% 35 -> 37), worst triangles unchanged.
        repaired = try_relocate(corner_vertex, TriangleId::invalid(), true) || try_relocate(corner_vertex, TriangleId(t), true);
      }
    }
    // Insertion: split the longest edge (on a feature line, at the line's curve) when no new
    // triangle is worse than the ones it cuts — the way out where corners and ridges leave nothing
    // to collapse — then cut an edge off centre.
    // Last, the same cuts at the chord's point. Where the surface folds across a smooth edge, the
    // support's point pulls the new triangles out of the envelope, and where a ridge between two
    // corners bends, its curve's point tilts a cap's halves out of the normal cone; the chord's
    // point leaves every point of the surface where it is, so only the shapes can refuse it, and
    // the new vertex gives the next round a vertex to move, a flip or a collapse. Measured over
    // the 28 rows (bench/remesh_table at 20°, corner proximity), smooth edges only: triangles
    // below 0.3 28 → 20; the liver at 0.1% 0.280 → 0.311 (anisotropic 0.235 → 0.304), the brain at
    // 0.1% 0.146 → 0.229 (anisotropic 0.128 → 0.220). The lines too, through the default 30°
    // geometric mesh: the brain at 0.1% 11 → 2 below 0.3 (worst 0.089 → 0.191, a cap on an 8.5 mm
    // ridge chord), at 0.5% 9 → 8, the liver 3 → 1 and 6 → 2.
    if (!repaired && mesh_.is_triangle_alive(TriangleId(t))) {
      int longest = 0;
      double longest_length = 0.0;
      for (int i = 0; i < 3; ++i) {
        const Corner c = M::corner(TriangleId(t), i);
        const double l = length(mesh_.vertex(M::next(c)), mesh_.vertex(M::prev(c)));
        if (l > longest_length) {
          longest_length = l;
          longest = i;
        }
      }
      const Corner longest_corner = M::corner(TriangleId(t), longest);
      for (const SplitPlace place : {SplitPlace::kOnSupport, SplitPlace::kOnChord}) {
        // try_split never lets its triangles be worse than the ones it cuts (this one among them),
        // so this triangle's quality is the floor.
        if (!repaired) repaired = try_split(longest_corner, quality_of(TriangleId(t)), 0.5, place);
        if (!repaired) repaired = try_split_off_centre(TriangleId(t), place);
      }
    }
    if (repaired) ++done;
  }
  return done;
}

// After this long a run logs each iteration at info level, not only with -v.
constexpr double kProgressAfterSeconds = 10.0;

template <class Kind>
MetricField run_remesher(SurfaceMesh& mesh, const std::vector<SymmetricMatrix3>& metric, const GeometricSupport& support,
                         const RemeshOptions& options, double epsilon, RemeshReport& report, const Logger& logger) {
  const Stopwatch setup_watch;
  Remesher<Kind> remesher(mesh, metric, support, options, epsilon);
  const double setup_seconds = setup_watch.seconds();
  std::array<double, 4> pass_seconds{};
  int iteration = 0;
  for (; iteration < options.iterations; ++iteration) {
    const Stopwatch iteration_watch;
    // Collapses that make edges between √2 and 1.6 let the sizes settle in the first rounds; later
    // they only feed the split pass, edge for edge (measured: ~350 splits and 350 collapses per
    // round on Nefertiti), so the guard tightens to √2.
    if (iteration == 3) remesher.collapse_long_edge = kLongEdge;
    Stopwatch watch;
    const std::size_t splits = remesher.split_pass();
    pass_seconds[0] += watch.seconds();
    watch = Stopwatch();
    const std::size_t collapses = remesher.collapse_pass();
    pass_seconds[1] += watch.seconds();
    watch = Stopwatch();
    const std::size_t flips = remesher.flip_pass(1.02);
    pass_seconds[2] += watch.seconds();
    watch = Stopwatch();
    const std::size_t relocations = remesher.relocation_pass();
    pass_seconds[3] += watch.seconds();
    // A long run shows its progress without -v: a probe's tight tolerance ran minutes in silence.
    logger.log(setup_watch.seconds() > kProgressAfterSeconds ? LogLevel::kInfo : LogLevel::kDebug,
               "remesh: iteration " + std::to_string(iteration + 1) + ": " + std::to_string(splits) + " splits, " +
                   std::to_string(collapses) + " collapses, " + std::to_string(flips) + " flips, " + std::to_string(relocations) +
                   " relocations, " + std::to_string(mesh.triangle_count()) + " triangles, " + std::to_string(iteration_watch.seconds()) + " s");
    if (splits + collapses + flips == 0) {
      ++iteration;
      break;
    }
  }
  remesher.collapse_long_edge = kRepairCollapseLongEdge;
  const Stopwatch polish_watch;
  // The polish: repair rounds until one repairs nothing, then a collapse, a split, a flip and a
  // relocation pass over what changed, and again until neither the repairs, the collapses nor the
  // flips change anything (four cycles at most: every surface measured had settled by the
  // fourth). A repair can leave a thin triangle next to it (each new triangle only better than the
  // worst it replaces) that the next round takes, and the passes after the repairs free triangles
  // that no repair could reach. The collapses keep the repair's guard (an edge of any length may
  // result, every new triangle above the floor; with the main passes' √2 instead, 145 triangles
  // below 0.3 where 124 without the splits), and the splits hold the floor.
  // Measured over the 28 rows of the default tables (bench/remesh_table, CORNER_PROXIMITY=1
  // METRIC_FACTOR=0.5, both tolerances, isotropic and anisotropic), triangles below 0.3: three
  // repair rounds and one relocation pass 194; ten rounds 185 (with the relocation toward the
  // triangle's own ideal point 180); with a flip pass 176; four cycles of repairs, flips and
  // moves 148; with the collapses and splits 120. No row's worst triangle got worse: the hip at
  // 0.5% went 0.283 -> 0.314, Nefertiti at 0.5% 0.058 -> 0.193, the brain at 0.5% 0.089 -> 0.144,
  // the liver at 0.5% 0.045 -> 0.085 (anisotropic 0.036 -> 0.080); unit edges 0.1-0.7 point lower.
  for (int cycle = 0; cycle < 4; ++cycle) {
    std::size_t changes = 0;
    for (int round = 0; round < 10; ++round) {
      const std::size_t repaired = remesher.repair_pass();
      changes += repaired;
      if (repaired == 0) break;
    }
    changes += remesher.collapse_pass();
    // The collapses may leave an edge longer than √2: cut again where no triangle falls below the
    // floor (without these splits the leaning tetrahedron at 1.5 mm kept 88% unit edges, not 90%).
    remesher.split_pass(remesher.quality_floor());
    changes += remesher.flip_pass(1.02);
    remesher.relocation_pass();
    if (changes == 0) break;
  }
  // Last, up to three repair rounds for the triangles below kPolishQuality (above the floor, no
  // repair looked at them): with the floor raised so, every repair must leave no new triangle
  // worse than the worst it replaces, so nothing gets worse. The main passes keep the user's
  // floor: raising it for them (remesh.min_quality 0.4) took the liver at 0.1%, through the default
  // 30° geometric mesh, from 3 to 10 triangles below 0.3. Measured over the 28 rows of the
  // computational-mesh table (bench/remesh_table, 20°, corner proximity): triangles below 0.3 6 →
  // 5 (the anisotropic Nefertiti at 0.1% 0.240 → 0.389), the worst triangle higher on 20 rows and
  // lower on none (Nefertiti at 0.5% 0.300 → 0.501, the hip 0.383 → 0.545, the liver 0.303 →
  // 0.333), unit edges within 0.1 point, 0.2% fewer triangles; through the 30° chain the liver
  // 0.274 → 0.347 and 0.162 → 0.312 (none below 0.3), the brain at 0.1% 0.191 → 0.204; the
  // built-in demo 0.372 → 0.462.
  remesher.set_quality_floor(std::max(options.min_quality, kPolishQuality));
  for (int round = 0; round < 3; ++round) {
    if (remesher.repair_pass() == 0) break;
  }
  remesher.set_quality_floor(options.min_quality);
  static constexpr const char* kOperationNames[4] = {"split", "collapse", "flip", "relocation"};
  logger.debug("remesh: setup " + std::to_string(setup_seconds) + " s, polish " + std::to_string(polish_watch.seconds()) + " s, passes: split " + std::to_string(pass_seconds[0]) + " s, collapse " +
               std::to_string(pass_seconds[1]) + " s, flip " + std::to_string(pass_seconds[2]) + " s, relocation " +
               std::to_string(pass_seconds[3]) + " s");
  for (int operation = 0; operation < 4; ++operation) {
    std::string line = std::string("remesh: ") + kOperationNames[operation] + " refusals:";
    for (std::size_t r = 0; r < remesher.refusals.size(); ++r) {
      line += " " + std::string(remesh_refusal_name(static_cast<RemeshRefusal>(r))) + " " +
              std::to_string(remesher.refusals_by_operation[operation][r]);
    }
    logger.debug(line);
  }
  report.iterations_run = iteration;
  report.split_count = remesher.splits;
  report.collapse_count = remesher.collapses;
  report.ridge_merge_count = remesher.ridge_merges;
  report.unlinked_merge_count = remesher.unlinked_merges;
  report.cap_fold_count = remesher.caps_folded;
  report.double_cap_fold_count = remesher.double_caps_folded;
  report.middle_collapse_count = remesher.middle_collapses;
  report.chord_split_count = remesher.chord_splits;
  report.flip_count = remesher.flips;
  report.relocation_count = remesher.relocations;
  report.refusal_counts = remesher.refusals;
  const std::vector<std::uint32_t> old_to_new = mesh.compact();
  return remesher.output_field(old_to_new);
}

}  // namespace

std::string_view remesh_refusal_name(RemeshRefusal refusal) {
  switch (refusal) {
    case RemeshRefusal::kTopology: return "topology";
    case RemeshRefusal::kFeature: return "feature";
    case RemeshRefusal::kNormalCone: return "normal_cone";
    case RemeshRefusal::kQuality: return "quality";
    case RemeshRefusal::kSurfaceEnvelope: return "surface_envelope";
    case RemeshRefusal::kInputEnvelope: return "input_envelope";
    case RemeshRefusal::kSelfIntersection: return "self_intersection";
    case RemeshRefusal::kCount: break;
  }
  return "unknown";
}

double resolve_remesh_hausdorff(const SurfaceMesh& mesh, const RemeshOptions& options) {
  return resolve_hausdorff_tolerance(mesh, options.hausdorff, options.hausdorff_relative, "remesh");
}

namespace {

// The surface's area in the metric over a unit equilateral triangle's (√3/4): about the number of
// triangles a unit mesh of it has. Each triangle's metric area is ½·√det of its edge Gram matrix
// in the mean of its vertex tensors.
std::size_t estimated_unit_triangle_count(const SurfaceMesh& mesh, const std::vector<SymmetricMatrix3>& tensors) {
  double area = 0.0;
  for (std::uint32_t t = 0; t < mesh.triangle_slot_count(); ++t) {
    if (!mesh.is_triangle_alive(TriangleId(t))) continue;
    const auto v = mesh.triangle(TriangleId(t));
    const Vector3 e1 = mesh.position(VertexId(v[1])) - mesh.position(VertexId(v[0]));
    const Vector3 e2 = mesh.position(VertexId(v[2])) - mesh.position(VertexId(v[0]));
    const SymmetricMatrix3 mean = (1.0 / 3.0) * (tensors[v[0]] + tensors[v[1]] + tensors[v[2]]);
    const double g11 = mean.quadratic_form(e1), g22 = mean.quadratic_form(e2), g12 = dot(e1, mean * e2);
    area += 0.5 * std::sqrt(std::max(0.0, g11 * g22 - g12 * g12));
  }
  const double count = area / (std::sqrt(3.0) / 4.0);
  return count < 1e18 ? static_cast<std::size_t>(count) : std::numeric_limits<std::size_t>::max();
}

}  // namespace

MetricField remesh(SurfaceMesh& mesh, const MetricField& metric, const RemeshOptions& options, RemeshReport* report_out,
                   const Logger& logger) {
  const Stopwatch stopwatch;
  const double epsilon = resolve_remesh_hausdorff(mesh, options);
  if (!(options.normal_angle_deg > 0.0 && options.normal_angle_deg <= 90.0)) {
    throw Error("remesh: normal_angle_deg must be in (0, 90], got " + std::to_string(options.normal_angle_deg));
  }
  if (!(options.ridge_angle_deg > 0.0 && options.ridge_angle_deg < 180.0)) {
    throw Error("remesh: ridge_angle_deg must be in (0, 180), got " + std::to_string(options.ridge_angle_deg));
  }
  if (options.iterations < 1 || options.iterations > 100) throw Error("remesh: iterations must be in [1, 100]");
  if (!(options.min_quality > 0.0 && options.min_quality < 1.0)) {
    throw Error("remesh: min_quality must be in (0, 1), got " + std::to_string(options.min_quality));
  }
  if (metric.metrics.size() != mesh.vertex_slot_count()) {
    throw Error("remesh: the metric has " + std::to_string(metric.metrics.size()) + " tensors for " +
                std::to_string(mesh.vertex_slot_count()) + " vertex slots");
  }
  std::vector<SymmetricMatrix3> tensors;
  {
    const std::vector<std::uint32_t> old_to_new = mesh.compact();
    tensors.resize(mesh.vertex_slot_count());
    for (std::uint32_t v = 0; v < old_to_new.size(); ++v) {
      if (old_to_new[v] == M::kNoVertex) continue;
      const auto range = size_range(metric.metrics[v]);
      if (!(range[0] > 0.0) || !std::isfinite(range[1])) {
        throw Error("remesh: the metric of vertex " + std::to_string(v) + " is not positive definite");
      }
      tensors[old_to_new[v]] = metric.metrics[v];
    }
  }
  if (options.max_triangles < 1000 || options.max_triangles > 1'000'000'000) {
    throw Error("remesh: max_triangles must be in [1000, 1e9], got " + std::to_string(options.max_triangles));
  }
  RemeshReport report;
  report.estimated_triangle_count = estimated_unit_triangle_count(mesh, tensors);
  logger.info("remesh: the metric asks for about " + std::to_string(report.estimated_triangle_count) + " triangles");
  if (report.estimated_triangle_count > options.max_triangles) {
    throw Error("remesh: the metric asks for about " + std::to_string(report.estimated_triangle_count) +
                " triangles, more than max_triangles (" + std::to_string(options.max_triangles) +
                "); raise the sizes that bound it (h_min, h_max, h_size) or the Hausdorff tolerance, or max_triangles if that many are wanted");
  }
  report.input_vertex_count = mesh.vertex_count();
  report.input_triangle_count = mesh.triangle_count();
  report.hausdorff_mm = epsilon;
  report.anisotropic = metric.anisotropic;
  report.features = detect_features(mesh, {.ridge_angle_deg = options.ridge_angle_deg});
  report.input_unit_mesh = measure_unit_mesh(mesh, {tensors, metric.anisotropic});
  const Stopwatch support_watch;
  const GeometricSupport support = GeometricSupport::build(mesh);
  report.support_seconds = support_watch.seconds();
  MetricField result = metric.anisotropic ? run_remesher<AnisotropicKind>(mesh, tensors, support, options, epsilon, report, logger)
                                          : run_remesher<IsotropicKind>(mesh, tensors, support, options, epsilon, report, logger);
  report.output_vertex_count = mesh.vertex_count();
  report.output_triangle_count = mesh.triangle_count();
  report.output_unit_mesh = measure_unit_mesh(mesh, result);
  report.seconds = stopwatch.seconds();
  logger.info("remesh: " + std::to_string(report.input_triangle_count) + " -> " + std::to_string(report.output_triangle_count) +
              " triangles, " + std::to_string(100.0 * report.output_unit_mesh.fraction_unit_edges) + "% unit edges, mean quality " +
              std::to_string(report.output_unit_mesh.mean_quality));
  if (report_out) *report_out = report;
  return result;
}

}  // namespace anatomesh
