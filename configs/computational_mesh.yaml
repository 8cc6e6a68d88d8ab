# The paper's whole surface chain on the demo phantom (Frey 2004 §3-5): the geometric mesh within
# ε of the smoothed surface, then the computational mesh — a unit mesh for the geometric metric
# over the G1 support — within ε of the geometric mesh, then tetrahedra sized by that metric.
# report.json carries Table I and Table II figures and every promise measured independently.
name: bifurcation_computational_mesh
phantom:
  shape: bifurcation_aneurysm
stages: [surface, smooth, simplify, remesh, volume]
simplify:
  hausdorff_relative: 0.001   # 0.1% of the bounding-box diagonal
  # A geometric mesh made to be remeshed: a tighter normal cone than the default 30 degrees keeps
  # it closer to the smoothed surface, a better support (on the phantom: 1,830 -> 2,246 triangles,
  # the computational mesh's worst triangle 0.367 -> 0.415; docs/benchmarks.md).
  normal_angle_deg: 20
  # simplify.min_quality is 0.5 here without being given: a case that remeshes gets the higher
  # shape floor (no long needles for the support to twist over; docs/config.md).
remesh:
  hausdorff_relative: 0.001   # the computational mesh within 0.1% of the geometric mesh
  gradation: 1.3
  anisotropic: false
  ridge_angle_deg: 45
  iterations: 10
output:
  surface_files: [computational.vtp]
  volume_files: [volume.vtu, volume.msh]
