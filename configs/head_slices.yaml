# A real CT slice stack: VTK's "headsq" quarter head, 93 raw int16 slices of 64x64 pixels named by
# a detached NRRD header (3.2 x 3.2 mm pixels, slices 1.5 mm apart), read as a slice stack.
# Two cases: the skull (bone, iso 1150) as a closed, smoothed surface, and the skin (iso 500)
# smoothed and down to tetrahedra. The skull's walls are one or two voxels thin: 30 Taubin
# iterations make some of their triangles cross, and smoothing puts those 15 vertices back to their
# extracted positions (smooth.prevent_self_intersections). Add volume to the skull's stages for
# its tetrahedra (measured: 329,469 tetrahedra in 198 s; the thin walls give slivers, min dihedral
# 0.28 deg). The path assumes the shared data folder beside the repository.
input: ../../shared/data/slices/vtkdata_headsq/quarter.nhdr
input_kind: slices
surface:
  inside: above
  largest_component: true
smooth:
  iterations: 30
volume:
  quality: 1.6
  # The skin's 62k triangles took 5 min of wall time (1m47 of CPU) on a loaded 2-core machine.
  timeout_seconds: 1800
cases:
  - name: head_skull
    stages: [surface, smooth]
    surface: {threshold: 1150}
    output: {surface_files: [skull.vtp, skull.stl]}
  - name: head_skin
    stages: [surface, smooth, volume]
    surface: {threshold: 500}
    output: {surface_files: [skin.vtp], volume_files: [skin.vtu]}
