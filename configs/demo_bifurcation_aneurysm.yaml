# The built-in demo as a config: a Y-shaped vessel bifurcation with a saccular aneurysm, from a
# synthetic label map to tetrahedra. `anatomesh run` with no config runs the same case.
name: bifurcation_aneurysm_demo
phantom:
  shape: bifurcation_aneurysm
  size: 40          # mm, field of view
  spacing: [0.5, 0.5, 0.5]
stages: [surface, smooth, volume]
smooth:
  iterations: 50
  lambda: 0.33
  mu: -0.34
volume:
  quality: 1.5
  min_dihedral_deg: 10
output:
  surface_files: [surface.vtp, surface.stl]
  volume_files: [volume.vtu, volume.msh, volume.mesh]
