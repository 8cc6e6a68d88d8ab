# A real 25-label segmentation (whole frog); labels 1..29 union, largest connected component.
name: frog
input: ../../shared/data/volumes/vtkdata_frog/frogtissue.mhd
stages: [surface, smooth]
surface:
  largest_component: true
smooth:
  iterations: 30
output:
  surface_files: [frog.vtp]
