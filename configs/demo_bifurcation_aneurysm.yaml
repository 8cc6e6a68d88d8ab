# The built-in demo as a config: a Y-shaped vessel bifurcation with a saccular aneurysm, from a
# synthetic label map to tetrahedra through the whole chain of the method (Frey 2004): surface,
# smoothing, geometric mesh, computational mesh, tetrahedra sized by its metric. `anatomesh run`
# with no config runs the same case (a test holds the two equal, key for key).
name: bifurcation_aneurysm_demo
phantom:
  shape: bifurcation_aneurysm
  size: 40          # mm, field of view
  spacing: [0.5, 0.5, 0.5]
stages: [surface, smooth, simplify, remesh, volume]
smooth:
  iterations: 50
  lambda: 0.33
  mu: -0.34
simplify:
  # The geometric mesh is the remesher's support: a tighter normal cone than the default 30
  # degrees keeps it closer to the smoothed surface (the computational mesh's worst triangle
  # 0.367 -> 0.415 on this phantom). min_quality is 0.5 without being given, since a remesh
  # stage follows.
  normal_angle_deg: 20
volume:
  quality: 1.5
  min_dihedral_deg: 10
output:
  surface_files: [surface.vtp, surface.stl]
  volume_files: [volume.vtu, volume.msh, volume.mesh]
