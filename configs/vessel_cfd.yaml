# A CFD case from a real vessel surface: the left atrium (LASC 2013 b003, via VaMPy), open at
# the mitral orifice and four pulmonary veins.  The open ends get flat caps with their own face
# ids (1 = the largest opening, the mitral orifice, then the veins by decreasing perimeter; the
# wall keeps the file's id 0), the capped surface is remeshed into a computational mesh within
# 0.1% of the bounding-box diagonal (caps and wall together, the rims kept as feature lines), the
# volume is graded inward from that mesh's metric, and the case is
# written for OpenFOAM (one patch per face id, `checkMesh -case anatomesh_output/left_atrium/openfoam`),
# Gmsh (named physical groups), VTK and Medit.  The path assumes the shared data folder beside
# the repository.
name: left_atrium
input: ../../shared/data/surfaces/vampy_lasc2013_b003_left_atrium.vtp
stages: [remesh, volume]
remesh:
  hausdorff_relative: 0.001
volume:
  cap_open_ends: true
  volume_gradation: 1.3
  quality: 1.5
  min_dihedral_deg: 10
  face_names: ["0=wall", "1=mitral_outlet", "2=vein_inlet_1", "3=vein_inlet_2", "4=vein_inlet_3", "5=vein_inlet_4"]
  region_names: ["0=blood"]
output:
  surface_files: [capped_surface.vtp]   # the computational mesh, caps included
  volume_files: [volume.vtu, volume.msh, volume.mesh]
  openfoam_directory: openfoam
