# A real scan: the VTK carotid bifurcation (grey values), thresholded at 190 and reduced to its
# largest component. The path assumes the shared data folder beside the repository.
name: carotid
input: ../../shared/data/volumes/vtkdata_carotid.vtk
surface:
  threshold: 190
  inside: above
  largest_component: true
smooth:
  iterations: 40
volume:
  quality: 1.6
