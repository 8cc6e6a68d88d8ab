# The geometric mesh of the demo phantom (Frey 2004 §3): the fewest triangles within a two-sided
# Hausdorff distance of the smoothed surface, measured independently afterwards in report.json.
name: bifurcation_geometric_mesh
phantom:
  shape: bifurcation_aneurysm
stages: [surface, smooth, simplify]
simplify:
  hausdorff_relative: 0.001   # 0.1% of the bounding-box diagonal
  normal_angle_deg: 30
  ridge_angle_deg: 45
output:
  surface_files: [geometric.vtp, geometric.mesh]
