# A batch over every phantom, including an image with a rotated, left-handed direction matrix and
# thick slices: the physical shapes must come out the same. Keys outside `cases` apply to all.
output_directory: anatomesh_output/phantoms
phantom:
  size: 30
  spacing: [0.75, 0.75, 0.75]
smooth:
  iterations: 30
cases:
  - name: sphere
    phantom: {shape: sphere}
  - name: torus
    phantom: {shape: torus}
  - name: nested_spheres
    phantom: {shape: nested_spheres}
  - name: sphere_rotated_thick_slices
    phantom: {shape: sphere, rotation_deg: 30, flip_k: true, spacing: [0.75, 0.75, 1.5]}
