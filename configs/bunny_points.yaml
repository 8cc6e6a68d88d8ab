# A real point cloud: the ten Stanford bunny range scans, registered and merged (362k points, no
# normals, coordinates in metres).  Scaled to millimetres, thinned to one point per 1 mm cell,
# reconstructed by CGAL's advancing front with triangles at most 15 spacings around (no long
# triangles bridging the ears or the unscanned base), its holes filled so that the surface
# closes, then smoothed.  The path assumes the shared data folder beside the repository.
name: bunny_points
input: ../../shared/data/pointclouds/bunny_scans_merged_points.ply
input_kind: points
stages: [surface, smooth]
reconstruct:
  method: advancing-front
  scale: 1000
  grid_cell: 1.0
  max_perimeter: 15
  fill_holes: true
smooth:
  iterations: 10
output:
  surface_files: [surface.vtp, surface.ply]
