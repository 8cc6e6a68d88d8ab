# A real point cloud: the ten Stanford bunny range scans, registered and merged (362k points, no
# normals, coordinates in metres).  Scaled to millimetres, thinned to one point per 1 mm cell,
# reconstructed by CGAL's advancing front with triangles at most 6 spacings around, then smoothed.
#
# Why 6 spacings: after the 1 mm grid the scans are dense everywhere they saw the bunny, so a
# triangle longer than about two spacings spans a gap the scanner left (the base, which sat on
# the turntable).  Measured against the zipper surface built from
# the same scans (two-sided Hausdorff, % of the 250 mm diagonal): 15, 12 and 10 spacings 1.39%,
# 8 1.22%, 6 0.89%; holes 186 -> 189.
#
# The surface stays open where the scanner saw nothing: the zipper itself leaves the base open, with holes
# up to 8.6 mm in inradius, so no closed surface can be within 1% of it.  For a closed surface
# that can be volume-meshed, set `fill_holes: true` (measured: 3.5% from the zipper, all of it on
# the filled base).  The path assumes the shared data folder beside the repository.
name: bunny_points
input: ../../shared/data/pointclouds/bunny_scans_merged_points.ply
input_kind: points
stages: [surface, smooth]
reconstruct:
  method: advancing-front
  scale: 1000
  grid_cell: 1.0
  max_perimeter: 6
  fill_holes: false
smooth:
  iterations: 10
output:
  surface_files: [surface.vtp, surface.ply]
