// Label-map phantoms whose geometry is known analytically (sphere, torus, vessel bifurcation with an aneurysm, nested spheres).
//
// A phantom is an analytic shape in physical space, in mm, centred on the physical origin,
// sampled on a voxel grid whose field of view is a cube of edge ~size_mm centred on the same
// point. The grid may be anisotropic and its direction matrix rotated and flipped; voxels are
// labelled by evaluating the shape at each voxel centre's PHYSICAL position, so the same
// physical object results whatever the direction matrix, which is what lets tests prove that
// extraction honours origin, spacing and direction.
//
// Shapes, scaled by s = size_mm:
//   kSphere               radius 0.35 s, label 1.
//   kTorus                around the physical z axis, major radius 0.28 s, minor 0.1 s (genus 1), label 1.
//   kBifurcationAneurysm  a parent vessel (radius 0.09 s) along +z splitting at (0, 0, -0.08 s) into two
//                         daughters (Murray's law radius 0.09 s / 2^(1/3)) at +-45 degrees in the x-z
//                         plane, plus a saccular aneurysm (sphere radius 0.12 s) in the bifurcation apex;
//                         every piece is joined by a polynomial smooth minimum, so the surface has no
//                         crease. The vessels run out of the field of view: its faces cut them, and an
//                         extractor that pads the image closes them with flat caps. Label 1.
//   kNestedSpheres        label 1 = shell out to radius 0.38 s, label 2 = core of radius 0.2 s.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "anatomesh/core/image.h"
#include "anatomesh/core/vector3.h"

namespace anatomesh {

enum class PhantomShape { kSphere, kTorus, kBifurcationAneurysm, kNestedSpheres };

struct PhantomOptions {
  PhantomShape shape = PhantomShape::kBifurcationAneurysm;
  double size_mm = 40.0;           // edge of the cubic field of view, mm, > 0
  Vector3 spacing{0.5, 0.5, 0.5};  // voxel size, mm (anisotropic allowed); voxels per axis = round(size_mm / spacing)
  double rotation_deg = 0.0;       // rotation of the direction matrix about the axis (1,1,1), degrees
  bool flip_k = false;             // flip the third index axis (negative-determinant direction)
  double noise = 0.0;              // probability in [0,1] that a voxel within one voxel (the largest spacing)
                                   // of a label boundary takes the label across that boundary
  std::uint32_t seed = 1;          // of the noise
};

// The label map: uint-valued floats (0 outside). The field of view has n_a = round(size_mm /
// spacing_a) voxels along axis a, extends n_a * spacing_a, and is centred on the physical origin.
// Throws Error on non-positive size or spacing, noise outside [0,1], or more than 2^30 voxels.
Image make_phantom(const PhantomOptions& options);

// Signed distance (mm, negative inside) of the analytic shape at a physical point: the boundary
// of all labels > 0 together. Exact for the sphere, torus and nested spheres; for the
// bifurcation a smooth-minimum blend of exact capsule and sphere distances (exact away from the
// blends, within a few percent of the blend radius inside them), not cut by the field of view.
double phantom_signed_distance(const PhantomOptions& options, const Vector3& physical_point);

// The label the phantom gives a physical point (before noise, ignoring the field of view).
std::int32_t phantom_label(const PhantomOptions& options, const Vector3& physical_point);

// Facts about the closed object the label map samples: the shape cut by the field of view,
// the cut closed by the box faces (what a padding extractor produces).
//   volume_mm3, area_mm2: of the union of all labels > 0 (for nested spheres: the outer sphere;
//                         the shell/core interface is not counted in the area).
//   genus, components:    of that closed surface.
//   labels:               the labels > 0 the image holds, ascending.
// Sphere, torus and nested spheres are analytic (the field of view never cuts them). The
// bifurcation is integrated numerically on a 200^3 grid over the field of view with the coarea
// formula: volume = integral of a smoothed Heaviside H_eps(-phi), lateral area = integral of
// delta_eps(phi)|grad phi|, caps = 2D integrals of H_eps(-phi) over the six faces, each at
// eps = 2h and 4h and Richardson-extrapolated (the smoothing error is O(eps^2)), which agrees with
// the analytic values of the sphere and torus to 1e-5 relative. That takes ~0.3 s and is cached
// per field of view and orientation.
struct PhantomFacts {
  double volume_mm3 = 0.0;
  double area_mm2 = 0.0;
  int genus = 0;
  int components = 0;
  std::vector<int> labels;
};
PhantomFacts phantom_facts(const PhantomOptions& options);
// The numeric integration above for any shape (grid_cells per axis, >= 16), uncached: lets
// tests check the method against the analytic sphere and torus.
PhantomFacts integrate_phantom_facts(const PhantomOptions& options, int grid_cells = 200);

// "sphere", "torus", "bifurcation_aneurysm", "nested_spheres".
std::optional<PhantomShape> parse_phantom_shape(std::string_view name);
std::string phantom_shape_name(PhantomShape shape);

}  // namespace anatomesh
