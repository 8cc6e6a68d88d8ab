// The simplifier: a priority queue of edge collapses (shortest first), then flips and vertex
// relocation, every change checked against the frozen input surface in both directions.
//
// Two-sided envelope, as METHOD.md §2 allows ("an exact check against the original points that
// each triangle covers"):
//  * input → result: every input vertex and every input triangle centroid is a sample attached
//    to one current triangle; an operation must re-attach the samples of the triangles it changes
//    to a triangle within ε;
//  * result → input: every changed triangle is sampled on a barycentric grid and each sample must
//    lie within ε of the input, found by walking over the input's triangle adjacency from a nearby
//    input triangle (a local search: it can only over-estimate distances, so it errs on the side
//    of refusing).
// The final verdict on the result comes from the verification module, independently.
#include "anatomesh/simplification/simplify.h"

#include <algorithm>
#include <optional>
#include <cmath>
#include <vector>

#include "anatomesh/core/error.h"
#include "anatomesh/core/large_buffer.h"
#include "anatomesh/core/timer.h"
#include "anatomesh/core/tolerance.h"
#include "anatomesh/core/topology.h"
#include "anatomesh/core/triangle_geometry.h"
#include "anatomesh/core/triangle_grid.h"

namespace anatomesh {
namespace {

using M = SurfaceMesh;
// The arrays of one entry per input sample or input triangle: tens of megabytes, filled once
// (large_buffer.h says why they get huge pages).
template <class T>
using LargeArray = std::vector<T, LargeBufferAllocator<T>>;

constexpr std::uint32_t kNone = 0xffffffffu;
// Both envelope checks are exact only at their samples; between samples the distance can rise a
// little (the distance to a piecewise-linear surface bends at its creases). Working to 85% of ε
// keeps the densely measured distance within ε on the real surfaces of the Table I benchmark
// and the brain template: at 100% it reached 1.13 ε on the hip bone, at 90% 1.04 ε on the
// brain, at 85% at most 0.94 ε (docs/benchmarks.md).
constexpr double kWorkingFraction = 0.85;
// The most points a new edge is cut into by the result-to-input check: an edge longer than 64
// working ε (at 0.5%, about a quarter of the bounding box's diagonal) is sampled more sparsely.
constexpr int kMaxEdgeDivisions = 64;
// The closing repair removes triangles below the quality floor; its flips and collapses keep
// every check but take a normal cone of 60° (θ if wider). A sliver between ridges that a tight
// cone made (at θ = 20° the bunny at 0.1% kept one at 0.014, Nefertiti eleven under 0.1, worst
// 0.012) is mostly removable only by tilting its neighbours a little further: with 60° the bunny's
// worst went to 0.147 and Nefertiti kept two (worst 0.046), in the same distance to the input; at
// the default 30° Nefertiti 0.108 -> 0.115, nothing else moved. 40° left five on Nefertiti.
constexpr double kRepairNormalAngleDeg = 60.0;

// The frozen input surface.
struct Reference {
  std::vector<Vector3> positions;
  std::vector<TriangleVertices> triangles;
  std::vector<std::array<std::uint32_t, 3>> neighbours;  // across each edge, kNone on a boundary
  std::vector<Vector3> vertex_normals;                   // area-weighted
  // Triangles around each vertex (compressed rows): a feature vertex has one normal per side.
  std::vector<std::uint32_t> vertex_triangle_start, vertex_triangles;
  // The same rows' unit normals, filled for the vertices on feature lines at setup (empty rows
  // elsewhere): the normal cone reads them for every candidate triangle at such a vertex, and
  // through vertex_triangles each was a cache miss (perf annotate of the cone on the liver).
  std::vector<std::uint32_t> feature_normal_start;
  std::vector<Vector3> feature_normals;

  // Triangles prepared for distance queries, contiguous: the walks read them in the innermost loop.
  LargeArray<PreparedTriangle> prepared;

  // Unit normals, computed once: the normal cone at a feature vertex reads those of all its input
  // triangles for every triangle of every candidate (the shape checks, which computed them
  // there, were 8% of a profile of the frog's label map).
  std::vector<Vector3> unit_normals;

  double squared_distance(const Vector3& p, std::uint32_t t) const { return prepared[t].squared_distance(p); }
  const Vector3& triangle_normal(std::uint32_t t) const { return unit_normals[t]; }
};

// A candidate change, described as triangles with their new corner positions, before any commit.
struct Candidate {
  std::uint32_t triangle;  // slot id of the triangle after the change
  std::array<std::uint32_t, 3> vertices;
  std::array<Vector3, 3> points;
};

// Which edges of a change's triangles the result-to-input envelope check samples: the new ones,
// each once. An edge is new when it has the moved vertex at an end (a collapse's survivor, a
// relocated vertex) or when two of the changed triangles share it (a flip's diagonal, a spoke of
// a fan). Any other edge keeps both its ends in place, is already in the mesh, and was sampled at
// a step of at most ε when the triangle that made it passed the check. Sampling it again would
// only test it at other points of a similar step: on the surfaces of Table I that never changed
// the measured distance, and it was 29% of the points on the MNI brain at 0.1%. The remesher
// samples every edge again: there, skipping the old ones raised the measured distance of the frog
// liver at 0.1% from 0.93 ε to 1.00 ε. `masks[k]` gets bit i for the edge opposite corner i of
// changed[k]; `edges` is scratch; `moved` matches no vertex for a flip. A collapse's survivor is
// not moved: its edges to the two apexes of the removed triangles (`kept`) were in the mesh
// before, with both ends in place, and are not sampled again unless two changed triangles share
// them (measured in docs/benchmarks.md, nineteenth session).
void new_edges_to_sample(const std::vector<Candidate>& changed, std::uint32_t moved, std::array<std::uint32_t, 2> kept,
                         std::vector<std::uint8_t>& masks, std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges) {
  edges.clear();
  for (const Candidate& k : changed) {
    for (int corner = 0; corner < 3; ++corner) {
      const std::uint32_t u = k.vertices[(corner + 1) % 3], w = k.vertices[(corner + 2) % 3];
      edges.emplace_back(std::min(u, w), std::max(u, w));
    }
  }
  masks.assign(changed.size(), 0);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const auto edge = edges[e];
    bool first = true, shared = false;
    for (std::size_t other = 0; other < edges.size(); ++other) {
      if (other == e || edges[other] != edge) continue;
      shared = true;
      if (other < e) first = false;
    }
    const bool at_moved = edge.first == moved || edge.second == moved;
    const std::uint32_t other_end = edge.first == moved ? edge.second : edge.first;
    const bool existed = at_moved && (other_end == kept[0] || other_end == kept[1]);
    if (first && (shared || (at_moved && !existed))) masks[e / 3] |= static_cast<std::uint8_t>(1u << (e % 3));
  }
}

class Simplifier {
 public:
  Simplifier(SurfaceMesh& mesh, const SimplifyOptions& options, double epsilon)
      : mesh_(mesh),
        epsilon_(kWorkingFraction * epsilon),
        epsilon_squared_(epsilon_ * epsilon_),
        cos_normal_(std::cos(options.normal_angle_deg * std::acos(-1.0) / 180.0)),
        min_quality_(options.min_quality),
        cos_cone_(cos_normal_) {
    Stopwatch watch;
    build_reference();
    reference_seconds = watch.seconds();
    watch = Stopwatch();
    build_samples();  // already in the order sort_samples makes
    samples_seconds = watch.seconds();
    watch = Stopwatch();
    build_grid();
    grid_seconds = watch.seconds();
  }

  void collapse_pass();
  void flip_pass();
  void repair_pass(double quality_floor);
  void relocation_pass();

  std::size_t collapses = 0, flips = 0, relocations = 0, ridge_merges = 0;
  std::size_t sample_count() const { return sample_position_.size(); }
  double reference_seconds = 0.0, samples_seconds = 0.0, grid_seconds = 0.0;  // the setup's parts
  std::array<std::size_t, static_cast<std::size_t>(SimplifyRefusal::kCount)> refusals{};

 private:
  void refuse(SimplifyRefusal reason) { ++refusals[static_cast<std::size_t>(reason)]; }
  void build_reference();
  void build_samples();
  void build_grid();
  void sort_samples();
  void update_grid(const std::vector<Candidate>& changed, TriangleId removed_first, TriangleId removed_second);

  // Checks shared by every operation; `removed` triangles are about to disappear, `changed` are
  // the triangles after the operation, `neighbours` unchanged triangles samples may move to.
  bool check_shapes(const std::vector<Candidate>& changed, double old_min_quality);
  // The same, with the old triangles' minimum quality computed only if a new triangle falls
  // below min_quality_ (the floor is the smaller of the two): most candidates leave on the
  // normal cone first, or keep every triangle above min_quality_.
  bool check_shapes(const std::vector<Candidate>& changed, const std::vector<std::uint32_t>& old_triangles);
  template <class OldMinimum>
  bool check_shapes_with(const std::vector<Candidate>& changed, OldMinimum&& old_minimum);
  bool normal_cone_holds(VertexId v, const Vector3& unit_normal) const;
  // `moved` is the vertex the change moves or makes (none for a flip): only new edges are
  // sampled besides the interiors (new_edges_to_sample).
  bool check_surface_envelope(const std::vector<Candidate>& changed, std::uint32_t moved,
                              std::array<std::uint32_t, 2> kept = {kNone, kNone});
  // The first triangle within ε of p among `changed` (the one at index `own` first), then
  // `neighbours`; kNone when there is none. Needs prepared_changed_ for `changed`.
  std::uint32_t covering_triangle(const Vector3& p, std::size_t own, const std::vector<Candidate>& changed,
                                  const std::vector<std::uint32_t>& neighbours);
  bool check_input_envelope(const std::vector<std::uint32_t>& old_triangles, const std::vector<Candidate>& changed,
                            const std::vector<std::uint32_t>& neighbours);
  // `excluded` are the triangles the change replaces (they are tested in their new form).
  bool check_self_intersection(const std::vector<Candidate>& changed, const std::vector<std::uint32_t>& excluded);
  void commit_samples();

  double descend(const Vector3& p, std::uint32_t& t, double stop_squared) const;
  bool within_epsilon_of_reference(const Vector3& p, std::uint32_t& hint) const;
  Vector3 project_to_reference(const Vector3& p, std::uint32_t& hint) const;
  Candidate make_candidate(TriangleId t, VertexId moved, const Vector3& moved_to, VertexId replaced = VertexId::invalid()) const;
  void gather_ball(VertexId v, std::vector<std::uint32_t>& triangles) const;
  // merge_ridge_lines: the sliver rule of collapse_merges_ridge_lines instead of the feature rule.
  bool try_collapse(Corner c, bool merge_ridge_lines = false);
  bool try_flip(Corner c, double required_gain);
  void push_edges_around(VertexId v);
  // After a commit: every vertex of a triangle that the commit changed or gave samples to.
  void stamp_vertices_around(VertexId v);
  void stamp_vertex(VertexId v) { changed_at_[v.index()] = commit_count_; }
  // Whether an attempt refused at commit `refused_at` (kNone: never tried) may now pass: some
  // triangle at v changed since.
  bool changed_since(std::uint32_t refused_at, VertexId v) const { return refused_at == kNone || changed_at_[v.index()] > refused_at; }
  // The same for an attempt at the edge of corner c: at its ends, or at the vertices opposite it,
  // whose valences and rings the topology checks read.
  bool edge_changed_since(std::uint32_t refused_at, Corner c) const {
    if (refused_at == kNone) return true;
    const Corner o = mesh_.opposite(c);
    return changed_since(refused_at, mesh_.vertex(M::next(c))) || changed_since(refused_at, mesh_.vertex(M::prev(c))) ||
           changed_since(refused_at, mesh_.vertex(c)) || (o.valid() && changed_since(refused_at, mesh_.vertex(o)));
  }

  SurfaceMesh& mesh_;
  const double epsilon_, epsilon_squared_, cos_normal_, min_quality_;
  double cos_cone_;  // the cone P1 is checked with: cos_normal_, wider during the repair pass
  Reference reference_;
  std::vector<std::uint32_t> vertex_hint_;   // a reference triangle near each current vertex
  std::vector<Vector3> vertex_normal_;       // reference normal carried by each current vertex
  // Input samples: position, current triangle, and an intrusive list per current triangle.
  LargeArray<Vector3> sample_position_;
  LargeArray<Vector3> sort_positions_;                 // sort_samples' scratch
  LargeArray<std::uint32_t> sort_order_, sort_lengths_;  // sort_samples' scratch
  LargeArray<std::uint32_t> sample_triangle_, sample_next_;
  std::vector<std::uint32_t> triangle_first_sample_;
  // Workspace, reused so the hot loops do not allocate.
  std::vector<std::uint32_t> ball_, old_triangles_, neighbour_triangles_, pending_samples_, pending_targets_;
  std::vector<Candidate> changed_;
  std::vector<std::uint8_t> edge_masks_;  // check_surface_envelope's
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edge_scratch_;
  std::vector<PreparedTriangle> prepared_changed_, prepared_neighbours_;
  std::vector<std::uint32_t> vertex_version_;
  // Refused attempts are not made again while nothing they read has changed. An attempt at edge
  // ab (a collapse either way, a flip) reads the triangles at a and b, their samples and their
  // vertices' positions and normals, and the rings of the vertices opposite ab (valences, the
  // flip's new edge); a relocation of v reads the triangles at v. Each commit stamps every
  // vertex of the triangles it changed or moved samples to (commit_count_, from 1), and an
  // attempt is made again only when one of those four vertices (v) carries a stamp newer than
  // its refusal.
  // The passes after the first had repeated every refused attempt of the one before, and few
  // of those had anything new to read (the frog liver's later passes were a fifth of its time).
  // Self-intersection is the one check that reads farther (any triangle whose box meets the
  // change's): skipping an attempt there can only leave a collapse undone, never a crossing.
  std::uint32_t commit_count_ = 1;
  std::vector<std::uint32_t> changed_at_;                              // per vertex
  std::vector<std::uint32_t> collapse_refused_at_, flip_refused_at_;  // per corner, kNone if never
  std::vector<std::uint32_t> relocation_refused_at_;                  // per vertex, kNone if never
  // One entry per edge (both directions are tried when it comes up), its squared length in
  // single precision: 16 bytes, against 24 bytes per direction before.
  struct QueueEntry {
    float squared_length;
    std::uint32_t corner, version_a, version_b;
    // Shortest first; the corner breaks ties, so that the order does not depend on the heap.
    bool before(const QueueEntry& other) const {
      return squared_length < other.squared_length || (squared_length == other.squared_length && corner < other.corner);
    }
  };
  // A four-ary min-heap: the queue holds up to a few million entries and a pop walks it from
  // root to leaf; with four children per node the walk is half as deep (std::priority_queue's
  // pops were a tenth of the run).
  //
  // The entries start three slots into a block aligned to 64 bytes, so that the four children of
  // a node (slots 4h+1 to 4h+4 of the heap, 4h+4 to 4h+7 of the block) fill one cache line instead
  // of straddling two; and while a node's children are compared, their own children are asked
  // for. The pops' time was in cache misses on the children (perf annotate of the collapse pass).
  class EdgeQueue {
   public:
    EdgeQueue() : entries_(kOffset) {}
    bool empty() const { return entries_.size() == kOffset; }
    void clear() { entries_.resize(kOffset); }
    void push(const QueueEntry& entry) {
      std::size_t slot = entries_.size() - kOffset;
      entries_.push_back(entry);
      while (slot > 0) {
        const std::size_t parent = (slot - 1) / 4;
        if (!entry.before(at(parent))) break;
        at(slot) = at(parent);
        slot = parent;
      }
      at(slot) = entry;
    }
    QueueEntry pop() {
      const QueueEntry top = at(0);
      const QueueEntry last = entries_.back();
      entries_.pop_back();
      const std::size_t size = entries_.size() - kOffset;
      if (size == 0) return top;
      std::size_t slot = 0;
      for (;;) {
        const std::size_t first_child = 4 * slot + 1;
        if (first_child >= size) break;
        const std::size_t end = std::min(first_child + 4, size);
        for (std::size_t child = first_child; child < end; ++child) {
          if (4 * child + 1 < size) __builtin_prefetch(&at(4 * child + 1));
        }
        std::size_t best = first_child;
        for (std::size_t child = first_child + 1; child < end; ++child) {
          if (at(child).before(at(best))) best = child;
        }
        if (!at(best).before(last)) break;
        at(slot) = at(best);
        slot = best;
      }
      at(slot) = last;
      return top;
    }

   private:
    static constexpr std::size_t kOffset = 3;
    QueueEntry& at(std::size_t slot) { return entries_[slot + kOffset]; }
    LargeArray<QueueEntry> entries_;  // blocks on cache lines (large_buffer.h)
  };
  void push_edge(Corner edge);
  EdgeQueue queue_;
  std::optional<TriangleGrid> grid_;
  std::size_t grid_triangle_count_ = 0;  // alive triangles when the grid was built
};

void Simplifier::build_grid() {
  // Cells of two mean edges of the current mesh: each triangle is then in a handful of cells and
  // a query visits a few dozen. Triangles grow as the mesh coarsens, so the grid is rebuilt each
  // time the triangle count halves (edges are then ~1.4 times longer); the rebuilds cost
  // O(n) in all, while a grid kept at the input's scale made late queries visit hundreds of cells.
  double length_sum = 0.0;
  std::size_t count = 0;
  for (std::uint32_t t = 0; t < mesh_.triangle_slot_count(); ++t) {
    if (!mesh_.is_triangle_alive(TriangleId(t))) continue;
    const auto v = mesh_.triangle(TriangleId(t));
    length_sum += distance(mesh_.position(VertexId(v[0])), mesh_.position(VertexId(v[1])));
    ++count;
  }
  const double mean_edge = count == 0 ? 1.0 : length_sum / static_cast<double>(count);
  grid_.emplace(2.0 * std::max(mean_edge, 1e-9), mesh_.triangle_slot_count());
  for (std::uint32_t t = 0; t < mesh_.triangle_slot_count(); ++t) {
    if (!mesh_.is_triangle_alive(TriangleId(t))) continue;
    const auto v = mesh_.triangle(TriangleId(t));
    grid_->insert(t, mesh_.position(VertexId(v[0])), mesh_.position(VertexId(v[1])), mesh_.position(VertexId(v[2])));
  }
  grid_triangle_count_ = count;
}

void Simplifier::sort_samples() {
  // Renumbers the input samples list by list, keeping each list's order: an envelope check
  // reads every sample of a ball, and after many re-attachments each list is scattered over the
  // whole array, one cache miss per sample. Done at each rebuild of the grid (each halving of
  // the triangle count).
  // The scratch buffers are members, swapped with the live ones: from the second call on, their
  // pages are already mapped (fresh buffers cost a page fault per 4 KB, ~3% of the whole run).
  LargeArray<std::uint32_t>& order = sort_order_;
  LargeArray<std::uint32_t>& lengths = sort_lengths_;
  order.clear();
  lengths.assign(triangle_first_sample_.size(), 0);
  for (std::uint32_t t = 0; t < triangle_first_sample_.size(); ++t) {
    for (std::uint32_t s = triangle_first_sample_[t]; s != kNone; s = sample_next_[s]) {
      order.push_back(s);
      ++lengths[t];
    }
  }
  LargeArray<Vector3>& positions = sort_positions_;
  positions.resize(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) positions[i] = sample_position_[order[i]];
  std::swap(sample_position_, positions);
  sample_triangle_.resize(order.size());
  sample_next_.resize(order.size());
  std::uint32_t index = 0;
  for (std::uint32_t t = 0; t < triangle_first_sample_.size(); ++t) {
    if (triangle_first_sample_[t] == kNone) continue;
    const std::uint32_t length = lengths[t];
    triangle_first_sample_[t] = index;
    for (std::uint32_t i = 0; i < length; ++i, ++index) {
      sample_triangle_[index] = t;
      sample_next_[index] = i + 1 < length ? index + 1 : kNone;
    }
  }
}

void Simplifier::update_grid(const std::vector<Candidate>& changed, TriangleId removed_first, TriangleId removed_second) {
  if (removed_first.valid()) grid_->remove(removed_first.index());
  if (removed_second.valid()) grid_->remove(removed_second.index());
  for (const Candidate& k : changed) {
    grid_->remove(k.triangle);
    grid_->insert(k.triangle, k.points[0], k.points[1], k.points[2]);
  }
}

void Simplifier::build_reference() {
  const std::uint32_t vertex_count = mesh_.vertex_slot_count();
  const std::uint32_t triangle_count = mesh_.triangle_slot_count();
  reference_.positions.assign(mesh_.positions().begin(), mesh_.positions().end());
  reference_.triangles.resize(triangle_count);
  reference_.neighbours.resize(triangle_count);
  reference_.vertex_normals.assign(vertex_count, Vector3{});
  reference_.prepared.resize(triangle_count);
  reference_.unit_normals.resize(triangle_count);
  for (std::uint32_t t = 0; t < triangle_count; ++t) {
    reference_.triangles[t] = mesh_.triangle(TriangleId(t));
    const auto& v = reference_.triangles[t];
    reference_.prepared[t] = PreparedTriangle(mesh_.position(VertexId(v[0])), mesh_.position(VertexId(v[1])), mesh_.position(VertexId(v[2])));
    const Vector3 weighted = mesh_.triangle_normal_unnormalized(TriangleId(t));
    reference_.unit_normals[t] = normalized(weighted);
    for (int i = 0; i < 3; ++i) {
      const Corner o = mesh_.opposite(M::corner(TriangleId(t), i));
      reference_.neighbours[t][i] = o.valid() ? M::triangle_of(o).index() : kNone;
      reference_.vertex_normals[reference_.triangles[t][i]] += weighted;
    }
  }
  for (auto& n : reference_.vertex_normals) n = normalized(n);
  // The normal of P1 is the input surface's, estimated over the first ring of triangles; on
  // scanned and voxel surfaces that estimate is noisy, so it is averaged once more over the
  // neighbouring vertices (feature vertices use their per-side triangle normals instead).
  {
    std::vector<Vector3> averaged(vertex_count, Vector3{});
    for (std::uint32_t t = 0; t < triangle_count; ++t) {
      const auto& tri = reference_.triangles[t];
      const Vector3 sum = reference_.vertex_normals[tri[0]] + reference_.vertex_normals[tri[1]] + reference_.vertex_normals[tri[2]];
      for (std::uint32_t v : tri) averaged[v] += sum;
    }
    for (std::uint32_t v = 0; v < vertex_count; ++v) reference_.vertex_normals[v] = normalized(averaged[v]);
  }
  reference_.vertex_triangle_start.assign(vertex_count + 1, 0);
  for (const auto& tri : reference_.triangles) {
    for (std::uint32_t v : tri) ++reference_.vertex_triangle_start[v + 1];
  }
  for (std::uint32_t v = 0; v < vertex_count; ++v) reference_.vertex_triangle_start[v + 1] += reference_.vertex_triangle_start[v];
  reference_.vertex_triangles.resize(reference_.vertex_triangle_start[vertex_count]);
  {
    std::vector<std::uint32_t> fill(reference_.vertex_triangle_start.begin(), reference_.vertex_triangle_start.end() - 1);
    for (std::uint32_t t = 0; t < triangle_count; ++t) {
      for (std::uint32_t v : reference_.triangles[t]) reference_.vertex_triangles[fill[v]++] = t;
    }
  }
  reference_.feature_normal_start.assign(vertex_count + 1, 0);
  const auto on_feature = [&](std::uint32_t v) { return (mesh_.vertex_tags(VertexId(v)) & (kVertexRidge | kVertexCorner)) != 0; };
  for (std::uint32_t v = 0; v < vertex_count; ++v) {
    const std::uint32_t row = on_feature(v) ? reference_.vertex_triangle_start[v + 1] - reference_.vertex_triangle_start[v] : 0;
    reference_.feature_normal_start[v + 1] = reference_.feature_normal_start[v] + row;
  }
  reference_.feature_normals.resize(reference_.feature_normal_start[vertex_count]);
  for (std::uint32_t v = 0; v < vertex_count; ++v) {
    if (!on_feature(v)) continue;
    std::uint32_t out = reference_.feature_normal_start[v];
    for (std::uint32_t i = reference_.vertex_triangle_start[v]; i < reference_.vertex_triangle_start[v + 1]; ++i) {
      reference_.feature_normals[out++] = reference_.unit_normals[reference_.vertex_triangles[i]];
    }
  }
  vertex_hint_.resize(vertex_count);
  for (std::uint32_t v = 0; v < vertex_count; ++v) vertex_hint_[v] = M::triangle_of(mesh_.vertex_corner(VertexId(v))).index();
  vertex_normal_ = reference_.vertex_normals;
  vertex_version_.assign(vertex_count, 0);
  changed_at_.assign(vertex_count, 0);
  relocation_refused_at_.assign(vertex_count, kNone);
  collapse_refused_at_.assign(3 * static_cast<std::size_t>(triangle_count), kNone);
  flip_refused_at_.assign(3 * static_cast<std::size_t>(triangle_count), kNone);
}

void Simplifier::build_samples() {
  const std::uint32_t vertex_count = mesh_.vertex_slot_count();
  const std::uint32_t triangle_count = mesh_.triangle_slot_count();
  // Each input triangle is sampled on a barycentric grid about ε apart (its corners are the
  // vertex samples): the distance from the input to the result is a minimum over result
  // triangles, so it can peak inside an input triangle that straddles a crease of the result.
  // The grid's interior points belong to the triangle; the points on an edge are made once, at
  // the finer of the two triangles' steps (the same or denser points than each grid has there,
  // and a third fewer samples than when each triangle sampled its own edges).
  std::vector<int> divisions(triangle_count);
  for (std::uint32_t t = 0; t < triangle_count; ++t) {
    const auto& tri = reference_.triangles[t];
    const Vector3 &a = reference_.positions[tri[0]], &b = reference_.positions[tri[1]], &c = reference_.positions[tri[2]];
    const double longest = std::sqrt(std::max({squared_norm(b - a), squared_norm(c - b), squared_norm(a - c)}));
    divisions[t] = std::clamp(static_cast<int>(std::ceil(longest / epsilon_)), 1, 6);
  }
  // Divisions of the edge opposite corner `edge` of t, 0 where the neighbour across makes it.
  const auto edge_divisions = [&](std::uint32_t t, int edge) {
    const std::uint32_t other = reference_.neighbours[t][edge];
    if (other == kNone) return divisions[t];
    return other < t ? 0 : std::max(divisions[t], divisions[other]);
  };
  // Counted per triangle first, so that every sample is written once at its place: each
  // triangle's samples contiguous, as sort_samples would leave them (the arrays are allocated
  // once; growing them copied and page-faulted each several times over, and a sort after the
  // build cost another pass over all of them).
  std::vector<std::uint32_t> cursor(triangle_count + 1, 0);
  for (std::uint32_t v = 0; v < vertex_count; ++v) ++cursor[vertex_hint_[v] + 1];
  for (std::uint32_t t = 0; t < triangle_count; ++t) {
    const std::size_t n = static_cast<std::size_t>(divisions[t]);
    std::size_t own = n == 1 ? 1 : (n - 1) * (n - 2) / 2;
    for (int edge = 0; edge < 3; ++edge) own += static_cast<std::size_t>(std::max(edge_divisions(t, edge) - 1, 0));
    cursor[t + 1] += static_cast<std::uint32_t>(own);
  }
  for (std::uint32_t t = 0; t < triangle_count; ++t) cursor[t + 1] += cursor[t];
  const std::size_t sample_count = cursor[triangle_count];
  sample_position_.resize(sample_count);
  sample_triangle_.resize(sample_count);
  sample_next_.resize(sample_count);
  triangle_first_sample_.assign(triangle_count, kNone);
  for (std::uint32_t t = 0; t < triangle_count; ++t) {
    const std::uint32_t first = cursor[t], end = cursor[t + 1];
    if (first == end) continue;
    triangle_first_sample_[t] = first;
    for (std::uint32_t s = first; s < end; ++s) {
      sample_triangle_[s] = t;
      sample_next_[s] = s + 1 < end ? s + 1 : kNone;
    }
    cursor[t] = end;  // from here on, one past the next sample to write (filled backwards)
  }
  // Filled from the end of each triangle's range: the list order is the reverse of the order
  // the samples are made in, the order the earlier build (prepending to each list) gave.
  const auto attach = [&](const Vector3& p, std::uint32_t t) { sample_position_[--cursor[t]] = p; };
  for (std::uint32_t v = 0; v < vertex_count; ++v) attach(reference_.positions[v], vertex_hint_[v]);
  for (std::uint32_t t = 0; t < triangle_count; ++t) {
    const auto& tri = reference_.triangles[t];
    const Vector3 &a = reference_.positions[tri[0]], &b = reference_.positions[tri[1]], &c = reference_.positions[tri[2]];
    const int n = divisions[t];
    if (n == 1) {
      attach((a + b + c) / 3.0, t);
    }
    for (int i = 1; i < n; ++i) {
      for (int j = 1; i + j < n; ++j) {
        const int l = n - i - j;
        attach((static_cast<double>(i) * a + static_cast<double>(j) * b + static_cast<double>(l) * c) / static_cast<double>(n), t);
      }
    }
    for (int edge = 0; edge < 3; ++edge) {
      // Edge opposite corner `edge`: from vertex edge+1 to vertex edge+2.
      const int m = edge_divisions(t, edge);
      const Vector3 &from = reference_.positions[tri[(edge + 1) % 3]], &to = reference_.positions[tri[(edge + 2) % 3]];
      for (int k = 1; k < m; ++k) attach(from + (static_cast<double>(k) / static_cast<double>(m)) * (to - from), t);
    }
  }
}

// Greedy descent over the input's adjacency from `t` toward the triangle nearest to p, stopping
// as soon as the distance is at most `stop_squared`; returns the squared distance reached.
double Simplifier::descend(const Vector3& p, std::uint32_t& t, double stop_squared) const {
  // A walk first, one triangle per step, across the edge of the most negative barycentric
  // coordinate of p's projection: most queries end a few triangles away within the bound, where the
  // descent below would evaluate three neighbours per step.
  // Each step projects p once: inside, the height is the distance; beside, the edge distances are
  // computed only when the height alone leaves p possibly within the bound.
  for (int step = 0; step < 64; ++step) {
    const PreparedTriangle& triangle = reference_.prepared[t];
    if (triangle.degenerate) {
      if (triangle.within(p, stop_squared)) return triangle.squared_distance(p);
      break;
    }
    const PreparedTriangle::Projection projection = triangle.project(p);
    if (projection.inside()) {
      if (projection.height_squared <= stop_squared) return projection.height_squared;
      break;
    }
    if (projection.height_squared <= stop_squared) {
      const double d = triangle.squared_distance(p);
      if (d <= stop_squared) return d;
    }
    const std::array<double, 3>& weights = projection.weights;
    const int slot = weights[0] <= weights[1] && weights[0] <= weights[2] ? 0 : (weights[1] <= weights[2] ? 1 : 2);
    if (reference_.neighbours[t][slot] == kNone) break;
    t = reference_.neighbours[t][slot];
  }
  double d = reference_.squared_distance(p, t);
  for (int step = 0; step < 64 && d > stop_squared; ++step) {
    std::uint32_t best = t;
    for (std::uint32_t u : reference_.neighbours[t]) {
      if (u == kNone) continue;
      const double du = reference_.squared_distance(p, u);
      if (du < d) {
        d = du;
        best = u;
      }
    }
    if (best == t) break;
    t = best;
  }
  return d;
}

bool Simplifier::within_epsilon_of_reference(const Vector3& p, std::uint32_t& hint) const {
  double d = descend(p, hint, epsilon_squared_);
  // Stuck above ε: look one ring further before concluding, and descend again from there.
  for (int retry = 0; retry < 4 && d > epsilon_squared_; ++retry) {
    std::uint32_t best = hint;
    double best_d = d;
    for (std::uint32_t u : reference_.neighbours[hint]) {
      if (u == kNone) continue;
      for (std::uint32_t w : reference_.neighbours[u]) {
        if (w == kNone) continue;
        const double dw = reference_.squared_distance(p, w);
        if (dw < best_d) {
          best_d = dw;
          best = w;
        }
      }
    }
    if (best == hint) break;
    hint = best;
    d = descend(p, hint, epsilon_squared_);
  }
  return d <= epsilon_squared_;
}

Vector3 Simplifier::project_to_reference(const Vector3& p, std::uint32_t& hint) const {
  descend(p, hint, 0.0);
  // Closest point on the triangle reached: p moved along the normal when that lands inside,
  // else the nearest point of an edge.
  const PreparedTriangle& prepared = reference_.prepared[hint];
  const Vector3 a = prepared.a, b = prepared.b(), c = prepared.c();
  const Vector3 n = reference_.triangle_normal(hint);
  const Vector3 in_plane = p - dot(p - a, n) * n;
  if (squared_distance_to_triangle(in_plane, a, b, c) < 1e-24) return in_plane;
  Vector3 best_point = a;
  double best = squared_norm(p - a);
  for (auto [s, e] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
    const Vector3 d_edge = e - s;
    const double length = squared_norm(d_edge);
    const double u = length > 0.0 ? std::clamp(dot(p - s, d_edge) / length, 0.0, 1.0) : 0.0;
    const Vector3 q = s + u * d_edge;
    if (squared_norm(p - q) < best) {
      best = squared_norm(p - q);
      best_point = q;
    }
  }
  return best_point;
}

void Simplifier::gather_ball(VertexId v, std::vector<std::uint32_t>& triangles) const {
  triangles.clear();
  mesh_.for_each_corner_around(v, [&](Corner c) { triangles.push_back(M::triangle_of(c).index()); });
}

// Triangle t after `moved` goes to `moved_to` (and, for a collapse, `replaced` becomes `moved`).
Candidate Simplifier::make_candidate(TriangleId t, VertexId moved, const Vector3& moved_to, VertexId replaced) const {
  Candidate candidate;
  candidate.triangle = t.index();
  const auto vertices = mesh_.triangle(t);
  for (int i = 0; i < 3; ++i) {
    VertexId v(vertices[i]);
    if (replaced.valid() && v == replaced) v = moved;
    candidate.vertices[i] = v.index();
    candidate.points[i] = v == moved ? moved_to : mesh_.position(v);
  }
  return candidate;
}

template <class OldMinimum>
bool Simplifier::check_shapes_with(const std::vector<Candidate>& changed, OldMinimum&& old_minimum) {
  for (const Candidate& k : changed) {
    const Vector3 normal = cross(k.points[1] - k.points[0], k.points[2] - k.points[0]);
    const double length = norm(normal);
    if (!(length > 0.0)) {
      refuse(SimplifyRefusal::kNormalCone);
      return false;
    }
    const Vector3 unit = normal / length;
    for (int i = 0; i < 3; ++i) {
      if (!normal_cone_holds(VertexId(k.vertices[i]), unit)) {
        refuse(SimplifyRefusal::kNormalCone);
        return false;
      }
    }
    // Below the floor, min(min_quality_, the old minimum): the old minimum only when needed.
    const double quality = triangle_quality(k.points[0], k.points[1], k.points[2]);
    if (quality < min_quality_ && quality < old_minimum()) {
      refuse(SimplifyRefusal::kQuality);
      return false;
    }
  }
  return true;
}

bool Simplifier::check_shapes(const std::vector<Candidate>& changed, double old_min_quality) {
  return check_shapes_with(changed, [&] { return old_min_quality; });
}

bool Simplifier::check_shapes(const std::vector<Candidate>& changed, const std::vector<std::uint32_t>& old_triangles) {
  double old_min_quality = -1.0;  // not computed yet
  return check_shapes_with(changed, [&] {
    if (old_min_quality < 0.0) {
      old_min_quality = 1.0;
      for (std::uint32_t t : old_triangles) {
        const auto v = mesh_.triangle(TriangleId(t));
        old_min_quality = std::min(old_min_quality, triangle_quality(mesh_.position(VertexId(v[0])), mesh_.position(VertexId(v[1])),
                                                                     mesh_.position(VertexId(v[2]))));
      }
    }
    return old_min_quality;
  });
}

bool Simplifier::normal_cone_holds(VertexId v, const Vector3& unit_normal) const {
  // A vertex on a ridge has a normal per side (MMG keeps two): P1 holds when the triangle is
  // within θ of one of the input triangles at that vertex. Feature vertices never move, so they
  // are still input vertices.
  if (mesh_.vertex_tags(v) & (kVertexRidge | kVertexCorner)) {
    const std::uint32_t first = reference_.feature_normal_start[v.index()], end = reference_.feature_normal_start[v.index() + 1];
    if (first < end) {
      for (std::uint32_t i = first; i < end; ++i) {
        if (dot(unit_normal, reference_.feature_normals[i]) >= cos_cone_) return true;
      }
      return false;
    }
    // A vertex that became a feature vertex after the setup (a merge of ridge lines).
    for (std::uint32_t i = reference_.vertex_triangle_start[v.index()]; i < reference_.vertex_triangle_start[v.index() + 1]; ++i) {
      if (dot(unit_normal, reference_.triangle_normal(reference_.vertex_triangles[i])) >= cos_cone_) return true;
    }
    return false;
  }
  return dot(unit_normal, vertex_normal_[v.index()]) >= cos_cone_;
}

bool Simplifier::check_surface_envelope(const std::vector<Candidate>& changed, std::uint32_t moved, std::array<std::uint32_t, 2> kept) {
  new_edges_to_sample(changed, moved, kept, edge_masks_, edge_scratch_);
  for (std::size_t index = 0; index < changed.size(); ++index) {
    const Candidate& k = changed[index];
    const double longest = std::sqrt(std::max({squared_norm(k.points[1] - k.points[0]), squared_norm(k.points[2] - k.points[1]),
                                               squared_norm(k.points[0] - k.points[2])}));
    // Inside, a grid of step about ε along the longest edge, between 2 and 8 divisions (the
    // verification's much denser sampling of the result measures what this grid misses); the
    // new edges below at their own step.
    const int n = std::clamp(static_cast<int>(std::ceil(longest / epsilon_)), 2, 8);
    const std::uint8_t mask = edge_masks_[index];
    std::uint32_t hint = vertex_hint_[k.vertices[0]];
    // A point of the triangle within the working ε of the input, else a refusal (a second start
    // from the corner named, before concluding).
    const auto within = [&](const Vector3& p, int other_corner) {
      if (within_epsilon_of_reference(p, hint)) return true;
      std::uint32_t other = vertex_hint_[k.vertices[other_corner]];
      if (!within_epsilon_of_reference(p, other)) return false;
      hint = other;
      return true;
    };
    for (int i = 1; i < n; ++i) {
      for (int j = 1; i + j < n; ++j) {
        const int l = n - i - j;
        const Vector3 p = (static_cast<double>(i) * k.points[0] + static_cast<double>(j) * k.points[1] +
                           static_cast<double>(l) * k.points[2]) / static_cast<double>(n);
        if (!within(p, j > i ? 1 : 2)) {
          refuse(SimplifyRefusal::kSurfaceEnvelope);
          return false;
        }
      }
    }
    // The new edges, each at its own step of at most ε, whatever the grid's. The distance from the
    // result to the input peaks on the result's edges, its creases: on 11 of the 12 Table I rows
    // the densely measured worst point lay on an edge. An edge longer than 8 steps, on the grid's
    // 8 divisions, was sampled up to 2.5 ε apart, and the foot bones at 0.5% measured 0.996 ε.
    // Sampled so, that row measures 0.870 ε and the worst row 0.952 ε (not 0.996), for at most
    // 2% more triangles (docs/benchmarks.md, fourteenth session).
    for (int edge = 0; edge < 3; ++edge) {
      if (!(mask & (1u << edge))) continue;
      const Vector3 &from = k.points[(edge + 1) % 3], &to = k.points[(edge + 2) % 3];
      const int m = std::clamp(static_cast<int>(std::ceil(distance(from, to) / epsilon_)), 2, kMaxEdgeDivisions);
      for (int step = 1; step < m; ++step) {
        const Vector3 p = from + (static_cast<double>(step) / static_cast<double>(m)) * (to - from);
        if (!within(p, step * 2 < m ? (edge + 1) % 3 : (edge + 2) % 3)) {
          refuse(SimplifyRefusal::kSurfaceEnvelope);
          return false;
        }
      }
    }
  }
  return true;
}

std::uint32_t Simplifier::covering_triangle(const Vector3& p, std::size_t own, const std::vector<Candidate>& changed,
                                            const std::vector<std::uint32_t>& neighbours) {
  // Where the changed triangle that replaces the sample's triangle exists, it is tried first:
  // first fit, not best fit, is enough for the bound, and most samples stay where they were.
  // A triangle that p projects into first: that test needs no edge distances, which the full
  // test computes for every triangle p lies beside.
  if (own < changed.size() && prepared_changed_[own].within_over_interior(p, epsilon_squared_)) return changed[own].triangle;
  for (std::size_t i = 0; i < changed.size(); ++i) {
    if (i != own && prepared_changed_[i].within_over_interior(p, epsilon_squared_)) return changed[i].triangle;
  }
  if (own < changed.size() && prepared_changed_[own].within(p, epsilon_squared_)) return changed[own].triangle;
  for (std::size_t i = 0; i < changed.size(); ++i) {
    if (i != own && prepared_changed_[i].within(p, epsilon_squared_)) return changed[i].triangle;
  }
  // The unchanged neighbours only when no changed triangle is within ε: a sample stays attached
  // to the piece of surface that replaced its triangle whenever it can. They are prepared the
  // first time a sample of this check needs them.
  if (prepared_neighbours_.empty()) {
    for (std::uint32_t u : neighbours) {
      const auto v = mesh_.triangle(TriangleId(u));
      prepared_neighbours_.emplace_back(mesh_.position(VertexId(v[0])), mesh_.position(VertexId(v[1])), mesh_.position(VertexId(v[2])));
    }
  }
  for (std::size_t i = 0; i < neighbours.size(); ++i) {
    if (prepared_neighbours_[i].within(p, epsilon_squared_)) return neighbours[i];
  }
  return kNone;
}

bool Simplifier::check_input_envelope(const std::vector<std::uint32_t>& old_triangles, const std::vector<Candidate>& changed,
                                      const std::vector<std::uint32_t>& neighbours) {
  pending_samples_.clear();
  pending_targets_.clear();
  // Each changed triangle is asked about every sample of the ball: prepare it once. The
  // unchanged neighbours are prepared only if some sample needs them.
  prepared_changed_.clear();
  for (const Candidate& k : changed) prepared_changed_.emplace_back(k.points[0], k.points[1], k.points[2]);
  prepared_neighbours_.clear();
  // The head of each list first: it is the sample that refused the last attempt here, if any.
  for (std::uint32_t t : old_triangles) {
    const std::uint32_t head = triangle_first_sample_[t];
    if (head != kNone && covering_triangle(sample_position_[head], changed.size(), changed, neighbours) == kNone) {
      refuse(SimplifyRefusal::kInputEnvelope);
      return false;
    }
  }
  for (std::uint32_t t : old_triangles) {
    std::size_t own = changed.size();
    for (std::size_t i = 0; i < changed.size(); ++i) {
      if (changed[i].triangle == t) own = i;
    }
    // A removed triangle's samples have no own triangle: each tries first the changed triangle
    // that took the sample before it, since a list's neighbours in it lie close together.
    const bool removed = own == changed.size();
    for (std::uint32_t s = triangle_first_sample_[t], previous = kNone; s != kNone; previous = s, s = sample_next_[s]) {
      // The next samples' positions are asked for while this one is tested: between two sorts the
      // lists jump about the array, and the first read of a sample's position was most of this
      // loop's time (perf annotate).
      if (const std::uint32_t next = sample_next_[s]; next != kNone) {
        __builtin_prefetch(&sample_position_[next]);
        if (const std::uint32_t after = sample_next_[next]; after != kNone) __builtin_prefetch(&sample_position_[after]);
      }
      const std::uint32_t target = covering_triangle(sample_position_[s], own, changed, neighbours);
      if (removed) {
        own = changed.size();
        for (std::size_t i = 0; i < changed.size(); ++i) {
          if (changed[i].triangle == target) own = i;
        }
      }
      if (target == kNone) {
        // Most attempts are refused here, by a few samples far from the new triangles, and the
        // same region is tried again after each nearby change: the refusing sample moves to the
        // front of its list so that the next attempt meets it first. Order within a list does
        // not change which triangle a sample belongs to.
        if (previous != kNone) {
          sample_next_[previous] = sample_next_[s];
          sample_next_[s] = triangle_first_sample_[t];
          triangle_first_sample_[t] = s;
        }
        refuse(SimplifyRefusal::kInputEnvelope);
        return false;
      }
      pending_samples_.push_back(s);
      pending_targets_.push_back(target);
    }
  }
  return true;
}

void Simplifier::commit_samples() {
  // Unlink from the old lists, then push onto the new ones.
  for (std::uint32_t s : pending_samples_) triangle_first_sample_[sample_triangle_[s]] = kNone;
  for (std::size_t i = 0; i < pending_samples_.size(); ++i) {
    const std::uint32_t s = pending_samples_[i], t = pending_targets_[i];
    sample_triangle_[s] = t;
  }
  // Samples not pending keep their lists; rebuild the lists of the pending targets by prepending.
  for (std::size_t i = 0; i < pending_samples_.size(); ++i) {
    const std::uint32_t s = pending_samples_[i], t = pending_targets_[i];
    sample_next_[s] = triangle_first_sample_[t];
    triangle_first_sample_[t] = s;
  }
}

bool Simplifier::check_self_intersection(const std::vector<Candidate>& changed, const std::vector<std::uint32_t>& excluded) {
  if (!crosses_nearby(changed, *grid_, mesh_, excluded)) return true;
  refuse(SimplifyRefusal::kSelfIntersection);
  return false;
}

bool Simplifier::try_collapse(Corner c, bool merge_ridge_lines) {
  const VertexId a = mesh_.vertex(M::next(c)), b = mesh_.vertex(M::prev(c));
  if (merge_ridge_lines ? !collapse_merges_ridge_lines(mesh_, c) : !collapse_keeps_features(mesh_, c)) {
    refuse(SimplifyRefusal::kFeature);
    return false;
  }
  const TriangleId t0 = M::triangle_of(c);
  const Corner o = mesh_.opposite(c);
  const TriangleId t1 = o.valid() ? M::triangle_of(o) : TriangleId::invalid();
  gather_ball(a, ball_);
  changed_.clear();
  for (std::uint32_t t : ball_) {
    if (TriangleId(t) == t0 || TriangleId(t) == t1) continue;
    changed_.push_back(make_candidate(TriangleId(t), b, mesh_.position(b), a));
  }
  // Cheapest checks first: shapes, then the input samples, then the sampled new triangles.
  if (!check_shapes(changed_, ball_)) return false;
  // Topology after the shapes: the normal cone refuses most candidates, and more cheaply.
  if (check_collapse(mesh_, c) != TopologyRefusal::kNone) {
    refuse(SimplifyRefusal::kTopology);
    return false;
  }
  // Samples of a's ball may also go to b's other triangles.
  gather_ball(b, neighbour_triangles_);
  std::erase_if(neighbour_triangles_, [&](std::uint32_t t) { return TriangleId(t) == t0 || TriangleId(t) == t1; });
  if (!check_input_envelope(ball_, changed_, neighbour_triangles_)) return false;
  {
    // The survivor b stays where it is: its edges to the apexes of t0 and t1 are old.
    const std::uint32_t apex = mesh_.vertex(c).index(), other_apex = o.valid() ? mesh_.vertex(o).index() : kNone;
    if (!check_surface_envelope(changed_, b.index(), {apex, other_apex})) return false;
  }
  if (!check_self_intersection(changed_, ball_)) return false;
  commit_samples();
  update_grid(changed_, t0, t1);
  const VertexId apex = mesh_.vertex(c), other_apex = o.valid() ? mesh_.vertex(o) : VertexId::invalid();
  collapse_edge(mesh_, c);
  ++collapses;
  ++vertex_version_[b.index()];
  // b's triangles are now the changed ones and the neighbours that may have taken samples.
  stamp_vertices_around(b);
  if (merge_ridge_lines) {
    ++ridge_merges;
    for (VertexId v : {b, apex, other_apex}) {
      if (v.valid()) mark_merged_feature_vertex(mesh_, v);
    }
  }
  return true;
}

void Simplifier::stamp_vertices_around(VertexId v) {
  ++commit_count_;
  mesh_.for_each_corner_around(v, [&](Corner c) {
    for (std::uint32_t u : mesh_.triangle(M::triangle_of(c))) stamp_vertex(VertexId(u));
  });
}

void Simplifier::push_edge(Corner edge) {
  // An edge that the feature rule forbids to collapse either way is not queued: on the frog's
  // label map (25 labels, 617 components) such edges were popped about a million times, each a
  // walk through a heap of millions, only to be refused twice (feature refusals 2.85M → 0.83M).
  // The rule reads the tags of the edge and of its ends; a collapse changes none but those of the
  // survivor's edges, which are queued again.
  const Corner opposite = mesh_.opposite(edge);
  if (!collapse_keeps_features(mesh_, edge) && !(opposite.valid() && collapse_keeps_features(mesh_, opposite))) return;
  const VertexId a = mesh_.vertex(M::next(edge)), b = mesh_.vertex(M::prev(edge));
  queue_.push({static_cast<float>(squared_norm(mesh_.position(a) - mesh_.position(b))), edge.index(), vertex_version_[a.index()],
               vertex_version_[b.index()]});
}

void Simplifier::push_edges_around(VertexId v) {
  mesh_.for_each_corner_around(v, [&](Corner c) {
    // Each edge at v once: an inner edge is the one opposite prev(c) in exactly one triangle of
    // the fan; a boundary edge may be the one opposite next(c) instead.
    push_edge(M::prev(c));
    if (!mesh_.opposite(M::next(c)).valid()) push_edge(M::next(c));
  });
}

void Simplifier::collapse_pass() {
  queue_.clear();
  for (std::uint32_t c = 0; c < 3 * mesh_.triangle_slot_count(); ++c) {
    const Corner corner(c);
    if (!mesh_.is_triangle_alive(M::triangle_of(corner))) continue;
    const Corner o = mesh_.opposite(corner);
    if (o.valid() && o.index() < c) continue;  // each edge once
    push_edge(corner);
  }
  while (!queue_.empty()) {
    const QueueEntry entry = queue_.pop();
    const Corner c(entry.corner);
    if (!mesh_.is_triangle_alive(M::triangle_of(c))) continue;
    const VertexId a = mesh_.vertex(M::next(c)), b = mesh_.vertex(M::prev(c));
    if (vertex_version_[a.index()] != entry.version_a || vertex_version_[b.index()] != entry.version_b) continue;
    if (static_cast<float>(squared_norm(mesh_.position(a) - mesh_.position(b))) != entry.squared_length) continue;
    // Refused before and nothing it reads has changed since. The test is made here and not when
    // the queue is filled: an edge may change before its turn comes.
    if (!edge_changed_since(collapse_refused_at_[c.index()], c)) continue;
    // a onto b first, then b onto a (the corner across the edge, in the other triangle).
    VertexId survivor = b;
    bool collapsed = try_collapse(c);
    if (!collapsed) {
      const Corner o = mesh_.opposite(c);
      if (o.valid() && try_collapse(o)) {
        collapsed = true;
        survivor = a;
      }
    }
    if (!collapsed) {
      collapse_refused_at_[c.index()] = commit_count_;
      if (const Corner o = mesh_.opposite(c); o.valid()) collapse_refused_at_[o.index()] = commit_count_;
    }
    if (collapsed) {
      push_edges_around(survivor);
      if (2 * mesh_.triangle_count() < grid_triangle_count_) {
        build_grid();
        sort_samples();
      }
    }
  }
}

void Simplifier::flip_pass() {
  for (std::uint32_t c = 0; c < 3 * mesh_.triangle_slot_count(); ++c) {
    const Corner corner(c);
    if (!mesh_.is_triangle_alive(M::triangle_of(corner))) continue;
    const Corner o = mesh_.opposite(corner);
    if (!o.valid() || o.index() < c) continue;
    if (!edge_changed_since(flip_refused_at_[c], corner)) continue;
    // Flip only for a clear gain, so flips cannot cycle.
    if (!try_flip(corner, 1.05)) flip_refused_at_[c] = commit_count_;
  }
}

bool Simplifier::try_flip(Corner corner, double required_gain) {
  {
    const Corner o = mesh_.opposite(corner);
    if (!o.valid() || (mesh_.edge_tags(corner) & kFeatureEdgeTags)) return false;
    if (check_flip(mesh_, corner) != TopologyRefusal::kNone) return false;
    const VertexId x0 = mesh_.vertex(corner), x1 = mesh_.vertex(o);
    const VertexId a = mesh_.vertex(M::next(corner)), b = mesh_.vertex(M::prev(corner));
    const Vector3 &p0 = mesh_.position(x0), &p1 = mesh_.position(x1), &pa = mesh_.position(a), &pb = mesh_.position(b);
    const double before = std::min(triangle_quality(p0, pa, pb), triangle_quality(p1, pb, pa));
    const double after = std::min(triangle_quality(p0, pa, p1), triangle_quality(p1, pb, p0));
    if (!(after > required_gain * before)) return false;
    changed_.clear();
    const TriangleId t0 = M::triangle_of(corner), t1 = M::triangle_of(o);
    changed_.push_back({t0.index(), {x0.index(), a.index(), x1.index()}, {p0, pa, p1}});
    changed_.push_back({t1.index(), {x1.index(), b.index(), x0.index()}, {p1, pb, p0}});
    if (!check_shapes(changed_, before)) return false;
    old_triangles_ = {t0.index(), t1.index()};
    neighbour_triangles_.clear();
    if (!check_input_envelope(old_triangles_, changed_, neighbour_triangles_) || !check_surface_envelope(changed_, kNone)) return false;
    if (!check_self_intersection(changed_, old_triangles_)) return false;
    commit_samples();
    update_grid(changed_, TriangleId::invalid(), TriangleId::invalid());
    flip_edge(mesh_, corner);
    ++flips;
    ++commit_count_;
    for (VertexId v : {x0, x1, a, b}) {
      ++vertex_version_[v.index()];
      stamp_vertex(v);
    }
  }
  return true;
}

void Simplifier::repair_pass(double quality_floor) {
  // Triangles below the floor that the passes left (on feature lines, or where the cone and the
  // envelope refused the ordinary moves): every flip that raises the local minimum and every
  // collapse of one of their edges, in both directions, under all the usual checks but with the
  // repair's wider normal cone (kRepairNormalAngleDeg).
  cos_cone_ = std::min(cos_normal_, std::cos(kRepairNormalAngleDeg * std::acos(-1.0) / 180.0));
  for (int round = 0; round < 3; ++round) {
    bool changed_any = false;
    for (std::uint32_t t = 0; t < mesh_.triangle_slot_count(); ++t) {
      if (!mesh_.is_triangle_alive(TriangleId(t))) continue;
      const auto v = mesh_.triangle(TriangleId(t));
      if (triangle_quality(mesh_.position(VertexId(v[0])), mesh_.position(VertexId(v[1])), mesh_.position(VertexId(v[2]))) >= quality_floor) {
        continue;
      }
      bool repaired = false;
      for (int i = 0; i < 3 && !repaired; ++i) repaired = try_flip(M::corner(TriangleId(t), i), 1.0);
      // Ordinary collapses first, then those that merge the two ridge lines the sliver lies
      // between (or reroute a line onto a nearby edge), which only a sliver justifies.
      for (bool merge : {false, true}) {
        for (int i = 0; i < 3 && !repaired; ++i) {
          const Corner c = M::corner(TriangleId(t), i);
          if (try_collapse(c, merge)) {
            repaired = true;
          } else if (const Corner o = mesh_.opposite(c); o.valid() && try_collapse(o, merge)) {
            repaired = true;
          }
        }
      }
      changed_any = changed_any || repaired;
    }
    if (!changed_any) break;
  }
  cos_cone_ = cos_normal_;
}

void Simplifier::relocation_pass() {
  for (std::uint32_t vi = 0; vi < mesh_.vertex_slot_count(); ++vi) {
    const VertexId v(vi);
    if (!mesh_.is_vertex_alive(v) || (mesh_.vertex_tags(v) & (kVertexRidge | kVertexCorner | kVertexRequired | kVertexBoundary | kVertexNonManifold))) continue;
    if (!changed_since(relocation_refused_at_[vi], v)) continue;
    // Refused unless committed below (the commit stamps v, which clears this).
    relocation_refused_at_[vi] = commit_count_;
    gather_ball(v, ball_);
    Vector3 centroid;
    double old_min_quality = 1.0;
    for (std::uint32_t t : ball_) {
      const auto tri = mesh_.triangle(TriangleId(t));
      for (int i = 0; i < 3; ++i) {
        if (tri[i] != vi) centroid += mesh_.position(VertexId(tri[i]));
      }
      old_min_quality = std::min(old_min_quality, triangle_quality(mesh_.position(VertexId(tri[0])), mesh_.position(VertexId(tri[1])),
                                                                   mesh_.position(VertexId(tri[2]))));
    }
    centroid = centroid / (2.0 * static_cast<double>(ball_.size()));
    // Move in the tangent plane toward the centroid of the ring, then back onto the input.
    const Vector3 p = mesh_.position(v);
    const Vector3 n = vertex_normal_[vi];
    Vector3 target = centroid - dot(centroid - p, n) * n;
    std::uint32_t hint = vertex_hint_[vi];
    target = project_to_reference(target, hint);
    if (squared_norm(target - p) < 1e-6 * epsilon_squared_) continue;
    changed_.clear();
    double new_min_quality = 1.0;
    for (std::uint32_t t : ball_) {
      changed_.push_back(make_candidate(TriangleId(t), v, target));
      const Candidate& k = changed_.back();
      new_min_quality = std::min(new_min_quality, triangle_quality(k.points[0], k.points[1], k.points[2]));
    }
    if (!(new_min_quality > old_min_quality)) continue;
    const Vector3 saved_normal = vertex_normal_[vi];
    const std::uint32_t saved_hint = vertex_hint_[vi];
    vertex_normal_[vi] = reference_.triangle_normal(hint);
    vertex_hint_[vi] = hint;
    neighbour_triangles_.clear();
    if (!check_shapes(changed_, old_min_quality) || !check_input_envelope(ball_, changed_, neighbour_triangles_) ||
        !check_surface_envelope(changed_, vi) || !check_self_intersection(changed_, ball_)) {
      vertex_normal_[vi] = saved_normal;
      vertex_hint_[vi] = saved_hint;
      continue;
    }
    commit_samples();
    update_grid(changed_, TriangleId::invalid(), TriangleId::invalid());
    mesh_.set_position(v, target);
    ++relocations;
    ++vertex_version_[vi];
    stamp_vertices_around(v);
  }
}

}  // namespace

std::string_view simplify_refusal_name(SimplifyRefusal refusal) {
  switch (refusal) {
    case SimplifyRefusal::kTopology: return "topology";
    case SimplifyRefusal::kFeature: return "feature";
    case SimplifyRefusal::kNormalCone: return "normal_cone";
    case SimplifyRefusal::kQuality: return "quality";
    case SimplifyRefusal::kSurfaceEnvelope: return "surface_envelope";
    case SimplifyRefusal::kInputEnvelope: return "input_envelope";
    case SimplifyRefusal::kSelfIntersection: return "self_intersection";
    case SimplifyRefusal::kCount: break;
  }
  return "unknown";
}

double resolve_hausdorff(const SurfaceMesh& mesh, const SimplifyOptions& options) {
  return resolve_hausdorff_tolerance(mesh, options.hausdorff, options.hausdorff_relative, "simplify");
}

// After this long a run logs each pass at info level, not only with -v.
constexpr double kProgressAfterSeconds = 10.0;

SimplifyReport simplify(SurfaceMesh& mesh, const SimplifyOptions& options, const Logger& logger) {
  const Stopwatch stopwatch;
  const double epsilon = resolve_hausdorff(mesh, options);
  if (!(options.normal_angle_deg > 0.0 && options.normal_angle_deg <= 90.0)) {
    throw Error("simplify: normal_angle_deg must be in (0, 90], got " + std::to_string(options.normal_angle_deg));
  }
  if (!(options.min_quality > 0.0 && options.min_quality < 1.0)) {
    throw Error("simplify: min_quality must be in (0, 1), got " + std::to_string(options.min_quality));
  }
  if (options.passes < 1 || options.passes > 100) throw Error("simplify: passes must be in [1, 100]");
  mesh.compact();
  SimplifyReport report;
  report.input_vertex_count = mesh.vertex_count();
  report.input_triangle_count = mesh.triangle_count();
  report.hausdorff_mm = epsilon;
  const Stopwatch features_watch;
  report.features = detect_features(mesh, {.ridge_angle_deg = options.ridge_angle_deg});
  const double features_seconds = features_watch.seconds();
  const Stopwatch setup_watch;
  Simplifier simplifier(mesh, options, epsilon);
  logger.debug("simplify: features " + std::to_string(features_seconds) + " s; setup " + std::to_string(setup_watch.seconds()) +
               " s (reference " + std::to_string(simplifier.reference_seconds) + " s, " + std::to_string(simplifier.sample_count()) +
               " input samples " + std::to_string(simplifier.samples_seconds) + " s, grid " + std::to_string(simplifier.grid_seconds) + " s)");
  for (int pass = 0; pass < options.passes; ++pass) {
    const std::size_t before = simplifier.collapses + simplifier.flips + simplifier.relocations;
    Stopwatch watch;
    simplifier.collapse_pass();
    const double collapse_seconds = watch.seconds();
    watch = Stopwatch();
    simplifier.flip_pass();
    const double flip_seconds = watch.seconds();
    watch = Stopwatch();
    simplifier.relocation_pass();
    // A long run shows its progress without -v: a probe's tight tolerance ran minutes in silence.
    logger.log(stopwatch.seconds() > kProgressAfterSeconds ? LogLevel::kInfo : LogLevel::kDebug,
               "simplify: pass " + std::to_string(pass + 1) + ", " + std::to_string(mesh.triangle_count()) + " triangles; collapse " +
                   std::to_string(collapse_seconds) + " s, flip " + std::to_string(flip_seconds) + " s, relocation " +
                   std::to_string(watch.seconds()) + " s");
    if (simplifier.collapses + simplifier.flips + simplifier.relocations == before) break;
  }
  // The quality the geometric-mesh issue asks of every triangle: 4√3·area/Σl² ≥ 0.1.
  simplifier.repair_pass(0.1);
  mesh.compact();
  report.output_vertex_count = mesh.vertex_count();
  report.output_triangle_count = mesh.triangle_count();
  report.collapse_count = simplifier.collapses;
  report.flip_count = simplifier.flips;
  report.relocation_count = simplifier.relocations;
  report.ridge_merge_count = simplifier.ridge_merges;
  report.refusal_counts = simplifier.refusals;
  report.seconds = stopwatch.seconds();
  logger.info("simplify: " + std::to_string(report.input_triangle_count) + " -> " + std::to_string(report.output_triangle_count) +
              " triangles at hausdorff " + std::to_string(epsilon) + " mm");
  return report;
}

}  // namespace anatomesh
