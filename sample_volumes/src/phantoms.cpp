// Analytic phantoms: signed distances of the shapes, their sampling on a rotated grid, and their volume/area facts.
//
// The smooth union is Quilez's polynomial smooth minimum, smin(a, b, k) = min(a, b) - k h^2 / 4
// with h = max(k - |a - b|, 0) / k: C1, and equal to min(a, b) once the two distances differ by
// more than k, so each piece keeps its exact distance away from the blends.
#include "anatomesh/phantoms/phantoms.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <random>
#include <string>
#include <tuple>

#include "anatomesh/core/error.h"

namespace anatomesh {
namespace {

constexpr double kPi = std::numbers::pi;

// --- shape dimensions, as fractions of size_mm ---------------------------------------------------
constexpr double kSphereRadius = 0.35;
constexpr double kTorusMajor = 0.28;
constexpr double kTorusMinor = 0.10;
constexpr double kShellRadius = 0.38;
constexpr double kCoreRadius = 0.20;
constexpr double kParentRadius = 0.09;
constexpr double kBifurcationHeight = -0.08;   // z of the bifurcation point
constexpr double kDaughterAngleDeg = 45.0;     // from the parent axis
constexpr double kAneurysmRadius = 0.12;
// Dome centre above the bifurcation point: the dome sinks 0.03 s into the crotch (its bottom at
// 0.07 s, the daughters' walls meet at 0.10 s), so sac and vessels overlap in one patch and the
// union stays genus 0 under any rotation, while most of the sac stands clear as a dome on a neck.
constexpr double kAneurysmOffset = 0.19;
constexpr double kVesselBlend = 0.04;    // smooth-min width where the daughters leave the parent
constexpr double kAneurysmBlend = 0.03;  // and where the sac meets the vessels (rounds the neck)
// Vessel segments run 1.0 s from the centre: out of the field of view (corner at 0.87 s) however it is rotated.
constexpr double kVesselReach = 1.0;

double smooth_min(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - 0.25 * k * h * h;
}

double capsule_distance(const Vector3& p, const Vector3& a, const Vector3& b, double radius) {
  const Vector3 ab = b - a;
  const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
  return distance(p, a + t * ab) - radius;
}

double bifurcation_distance(const Vector3& p_mm, double size) {
  const Vector3 p = p_mm / size;  // unit shape, scaled back below
  const double daughter_radius = kParentRadius / std::cbrt(2.0);  // Murray: r_p^3 = 2 r_d^3
  const Vector3 bifurcation{0.0, 0.0, kBifurcationHeight};
  const double angle = kDaughterAngleDeg * kPi / 180.0;
  const Vector3 left{-std::sin(angle), 0.0, std::cos(angle)};
  const Vector3 right{std::sin(angle), 0.0, std::cos(angle)};
  const double parent = capsule_distance(p, {0.0, 0.0, -kVesselReach}, bifurcation, kParentRadius);
  const double daughter_left = capsule_distance(p, bifurcation, bifurcation + kVesselReach * left, daughter_radius);
  const double daughter_right = capsule_distance(p, bifurcation, bifurcation + kVesselReach * right, daughter_radius);
  const double vessels = smooth_min(smooth_min(parent, daughter_left, kVesselBlend), daughter_right, kVesselBlend);
  const double sac = distance(p, bifurcation + Vector3{0.0, 0.0, kAneurysmOffset}) - kAneurysmRadius;
  return size * smooth_min(vessels, sac, kAneurysmBlend);
}

// The label at p, and the nearest label boundary: its unsigned distance and the label across it.
struct Classification {
  std::int32_t label = 0;
  std::int32_t label_across = 0;
  double boundary_distance = 0.0;
};

Classification classify(const PhantomOptions& options, const Vector3& p) {
  const double s = options.size_mm;
  if (options.shape == PhantomShape::kNestedSpheres) {
    const double r = norm(p);
    const double to_shell = r - kShellRadius * s;
    const double to_core = r - kCoreRadius * s;
    if (std::abs(to_core) < std::abs(to_shell)) {
      return to_core < 0.0 ? Classification{2, 1, -to_core} : Classification{1, 2, to_core};
    }
    return to_shell < 0.0 ? Classification{1, 0, -to_shell} : Classification{0, 1, to_shell};
  }
  const double d = phantom_signed_distance(options, p);
  return d < 0.0 ? Classification{1, 0, -d} : Classification{0, 1, d};
}

void check_options(const PhantomOptions& options) {
  if (!(options.size_mm > 0.0) || !std::isfinite(options.size_mm)) {
    throw Error("phantom: size_mm is " + std::to_string(options.size_mm) + "; it must be positive");
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (!(options.spacing[axis] > 0.0) || !std::isfinite(options.spacing[axis])) {
      throw Error("phantom: spacing along axis " + std::to_string(axis) + " is " + std::to_string(options.spacing[axis]) +
                  " mm; it must be positive");
    }
  }
  if (!(options.noise >= 0.0 && options.noise <= 1.0)) {
    throw Error("phantom: noise is " + std::to_string(options.noise) + "; it is a probability in [0, 1]");
  }
  if (!std::isfinite(options.rotation_deg)) throw Error("phantom: rotation_deg is not finite");
}

// Rotation about (1,1,1)/sqrt(3) (Rodrigues), then the optional flip of the third column.
std::array<double, 9> direction_matrix(const PhantomOptions& options) {
  const double angle = options.rotation_deg * kPi / 180.0;
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  const double k = 1.0 / std::sqrt(3.0);
  const double t = (1.0 - c) * k * k;
  std::array<double, 9> d{c + t,      t - s * k, t + s * k,   //
                          t + s * k,  c + t,     t - s * k,   //
                          t - s * k,  t + s * k, c + t};
  if (options.flip_k) {
    for (int row = 0; row < 3; ++row) d[static_cast<std::size_t>(3 * row + 2)] = -d[static_cast<std::size_t>(3 * row + 2)];
  }
  return d;
}

std::array<std::size_t, 3> grid_size(const PhantomOptions& options) {
  std::array<std::size_t, 3> size{};
  double voxels = 1.0;
  for (int axis = 0; axis < 3; ++axis) {
    const double count = std::max(2.0, std::round(options.size_mm / options.spacing[axis]));
    voxels *= count;
    size[static_cast<std::size_t>(axis)] = static_cast<std::size_t>(count);
  }
  if (voxels > static_cast<double>(1u << 30)) {
    throw Error("phantom: " + std::to_string(voxels) + " voxels (size_mm " + std::to_string(options.size_mm) +
                " over the spacing) is more than 2^30; use a coarser spacing");
  }
  return size;
}

// Field-of-view extent along each index axis, mm.
Vector3 field_of_view(const PhantomOptions& options) {
  const auto size = grid_size(options);
  return {static_cast<double>(size[0]) * options.spacing.x, static_cast<double>(size[1]) * options.spacing.y,
          static_cast<double>(size[2]) * options.spacing.z};
}

// Physical point of a box-frame point u (box axes = direction columns, centred on the origin).
Vector3 box_to_physical(const std::array<double, 9>& d, const Vector3& u) {
  return {d[0] * u.x + d[1] * u.y + d[2] * u.z, d[3] * u.x + d[4] * u.y + d[5] * u.z,
          d[6] * u.x + d[7] * u.y + d[8] * u.z};
}

// Cosine-smoothed Heaviside and delta of half-width eps: their second moments give an
// O(eps^2) smoothing error that Richardson extrapolation removes.
double smooth_heaviside(double t, double eps) {
  if (t <= -eps) return 0.0;
  if (t >= eps) return 1.0;
  return 0.5 * (1.0 + t / eps + std::sin(kPi * t / eps) / kPi);
}
double smooth_delta(double t, double eps) {
  if (std::abs(t) >= eps) return 0.0;
  return 0.5 * (1.0 + std::cos(kPi * t / eps)) / eps;
}
double richardson(double fine, double coarse) { return (4.0 * fine - coarse) / 3.0; }

struct Topology {
  int genus;
  int components;
  std::vector<int> labels;
};

Topology shape_topology(PhantomShape shape) {
  switch (shape) {
    case PhantomShape::kSphere: return {0, 1, {1}};
    case PhantomShape::kTorus: return {1, 1, {1}};
    case PhantomShape::kBifurcationAneurysm: return {0, 1, {1}};
    case PhantomShape::kNestedSpheres: return {0, 1, {1, 2}};
  }
  return {0, 1, {1}};
}

}  // namespace

double phantom_signed_distance(const PhantomOptions& options, const Vector3& p) {
  const double s = options.size_mm;
  switch (options.shape) {
    case PhantomShape::kSphere: return norm(p) - kSphereRadius * s;
    case PhantomShape::kTorus: {
      const double ring = std::hypot(p.x, p.y) - kTorusMajor * s;
      return std::hypot(ring, p.z) - kTorusMinor * s;
    }
    case PhantomShape::kBifurcationAneurysm: return bifurcation_distance(p, s);
    case PhantomShape::kNestedSpheres: return norm(p) - kShellRadius * s;
  }
  return 0.0;
}

std::int32_t phantom_label(const PhantomOptions& options, const Vector3& physical_point) {
  return classify(options, physical_point).label;
}

Image make_phantom(const PhantomOptions& options) {
  check_options(options);
  Image image;
  image.size = grid_size(options);
  image.spacing = options.spacing;
  image.direction = direction_matrix(options);
  const Vector3 extent = field_of_view(options);
  // Voxel 0's centre sits half a voxel inside the box corner at -extent/2 (box frame).
  const Vector3 first_centre = 0.5 * options.spacing - 0.5 * extent;
  image.origin = box_to_physical(image.direction, first_centre);
  image.values.resize(image.voxel_count());

  std::mt19937 random(options.seed);
  const double band = std::max({options.spacing.x, options.spacing.y, options.spacing.z});
  // 2^-32 resolution is plenty for a probability, and unlike std::uniform_real_distribution
  // the sequence is the same with every standard library.
  const double threshold = options.noise * 4294967296.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < image.size[2]; ++k) {
    for (std::size_t j = 0; j < image.size[1]; ++j) {
      for (std::size_t i = 0; i < image.size[0]; ++i, ++n) {
        const Vector3 p = image.index_to_physical({static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)});
        const Classification c = classify(options, p);
        std::int32_t label = c.label;
        if (options.noise > 0.0 && c.boundary_distance < band && static_cast<double>(random()) < threshold) {
          label = c.label_across;
        }
        image.values[n] = static_cast<float>(label);
      }
    }
  }
  return image;
}

PhantomFacts integrate_phantom_facts(const PhantomOptions& options, int grid_cells) {
  check_options(options);
  if (grid_cells < 16) throw Error("phantom: grid_cells is " + std::to_string(grid_cells) + "; use at least 16");
  const std::array<double, 9> d = direction_matrix(options);
  const Vector3 extent = field_of_view(options);
  const double h = std::max({extent.x, extent.y, extent.z}) / grid_cells;
  std::array<int, 3> cells{};
  Vector3 step;
  for (int axis = 0; axis < 3; ++axis) {
    cells[static_cast<std::size_t>(axis)] = std::max(16, static_cast<int>(std::lround(extent[axis] / h)));
    step[axis] = extent[axis] / cells[static_cast<std::size_t>(axis)];
  }
  const double eps_fine = 2.0 * std::max({step.x, step.y, step.z});
  const double eps_coarse = 2.0 * eps_fine;
  const auto phi = [&](const Vector3& u) { return phantom_signed_distance(options, box_to_physical(d, u)); };

  // Volume and lateral area over the box (box frame: u in [-extent/2, extent/2]).
  double volume_fine = 0.0, volume_coarse = 0.0, area_fine = 0.0, area_coarse = 0.0;
  const double cell_volume = step.x * step.y * step.z;
  for (int k = 0; k < cells[2]; ++k) {
    for (int j = 0; j < cells[1]; ++j) {
      for (int i = 0; i < cells[0]; ++i) {
        const Vector3 u{-0.5 * extent.x + (i + 0.5) * step.x, -0.5 * extent.y + (j + 0.5) * step.y,
                        -0.5 * extent.z + (k + 0.5) * step.z};
        const double value = phi(u);
        if (value <= -eps_coarse) {
          volume_fine += 1.0;
          volume_coarse += 1.0;
          continue;
        }
        if (value >= eps_coarse) continue;
        volume_fine += smooth_heaviside(-value, eps_fine);
        volume_coarse += smooth_heaviside(-value, eps_coarse);
        // |grad phi| by central differences; the rotation keeps lengths.
        const double g = 0.25 * std::min({step.x, step.y, step.z});
        const Vector3 gradient{(phi(u + Vector3{g, 0, 0}) - phi(u - Vector3{g, 0, 0})) / (2 * g),
                               (phi(u + Vector3{0, g, 0}) - phi(u - Vector3{0, g, 0})) / (2 * g),
                               (phi(u + Vector3{0, 0, g}) - phi(u - Vector3{0, 0, g})) / (2 * g)};
        const double gradient_norm = norm(gradient);
        area_fine += smooth_delta(value, eps_fine) * gradient_norm;
        area_coarse += smooth_delta(value, eps_coarse) * gradient_norm;
      }
    }
  }
  // Caps: where the shape crosses a face of the box, the closed object has a flat face there.
  double cap_fine = 0.0, cap_coarse = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3;
    const int b = (axis + 2) % 3;
    const double face_cell = step[a] * step[b];
    for (double side : {-0.5, 0.5}) {
      for (int jb = 0; jb < cells[static_cast<std::size_t>(b)]; ++jb) {
        for (int ja = 0; ja < cells[static_cast<std::size_t>(a)]; ++ja) {
          Vector3 u;
          u[axis] = side * extent[axis];
          u[a] = -0.5 * extent[a] + (ja + 0.5) * step[a];
          u[b] = -0.5 * extent[b] + (jb + 0.5) * step[b];
          const double value = phi(u);
          cap_fine += smooth_heaviside(-value, eps_fine) * face_cell;
          cap_coarse += smooth_heaviside(-value, eps_coarse) * face_cell;
        }
      }
    }
  }
  PhantomFacts facts;
  facts.volume_mm3 = richardson(volume_fine, volume_coarse) * cell_volume;
  facts.area_mm2 = richardson(area_fine, area_coarse) * cell_volume + richardson(cap_fine, cap_coarse);
  const Topology topology = shape_topology(options.shape);
  facts.genus = topology.genus;
  facts.components = topology.components;
  facts.labels = topology.labels;
  return facts;
}

PhantomFacts phantom_facts(const PhantomOptions& options) {
  check_options(options);
  const double s = options.size_mm;
  const Topology topology = shape_topology(options.shape);
  PhantomFacts facts;
  facts.genus = topology.genus;
  facts.components = topology.components;
  facts.labels = topology.labels;
  switch (options.shape) {
    case PhantomShape::kSphere: {
      const double r = kSphereRadius * s;
      facts.volume_mm3 = 4.0 / 3.0 * kPi * r * r * r;
      facts.area_mm2 = 4.0 * kPi * r * r;
      return facts;
    }
    case PhantomShape::kTorus: {
      const double major = kTorusMajor * s;
      const double minor = kTorusMinor * s;
      facts.volume_mm3 = 2.0 * kPi * kPi * major * minor * minor;
      facts.area_mm2 = 4.0 * kPi * kPi * major * minor;
      return facts;
    }
    case PhantomShape::kNestedSpheres: {
      const double r = kShellRadius * s;
      facts.volume_mm3 = 4.0 / 3.0 * kPi * r * r * r;
      facts.area_mm2 = 4.0 * kPi * r * r;
      return facts;
    }
    case PhantomShape::kBifurcationAneurysm: break;
  }
  // The integral depends on the field of view and its orientation only: cache on those.
  const Vector3 extent = field_of_view(options);
  using Key = std::tuple<double, double, double, double, bool>;
  static std::mutex mutex;
  static std::map<Key, PhantomFacts> cache;
  const Key key{extent.x, extent.y, extent.z, options.rotation_deg, options.flip_k};
  {
    std::lock_guard lock(mutex);
    if (const auto found = cache.find(key); found != cache.end()) return found->second;
  }
  PhantomOptions canonical = options;
  canonical.noise = 0.0;
  facts = integrate_phantom_facts(canonical);
  std::lock_guard lock(mutex);
  cache.emplace(key, facts);
  return facts;
}

std::optional<PhantomShape> parse_phantom_shape(std::string_view name) {
  if (name == "sphere") return PhantomShape::kSphere;
  if (name == "torus") return PhantomShape::kTorus;
  if (name == "bifurcation_aneurysm") return PhantomShape::kBifurcationAneurysm;
  if (name == "nested_spheres") return PhantomShape::kNestedSpheres;
  return std::nullopt;
}

std::string phantom_shape_name(PhantomShape shape) {
  switch (shape) {
    case PhantomShape::kSphere: return "sphere";
    case PhantomShape::kTorus: return "torus";
    case PhantomShape::kBifurcationAneurysm: return "bifurcation_aneurysm";
    case PhantomShape::kNestedSpheres: return "nested_spheres";
  }
  return "unknown";
}

}  // namespace anatomesh
