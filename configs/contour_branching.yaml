# Slice contours with a branching: one vessel contour per slice below z = 12 mm splitting into two
# above (configs/contours/branching.contours, the text format of docs/architecture.md), joined
# through signed distance fields into one closed genus-0 surface, smoothed and filled with
# tetrahedra.
name: contour_branching
input: contours/branching.contours
stages: [surface, smooth, volume]
contours:
  pixel_size: 0.5    # mm, raster of each slice's distance field (a tenth of the smaller vessel diameter)
smooth:
  iterations: 20
output:
  surface_files: [branching.vtp]
  volume_files: [branching.vtu]
