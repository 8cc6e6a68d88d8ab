# The VTP test writes its polylines with VTK directly (mesh_io writes triangle surfaces only).
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
anatomesh_add_test(contours_tests
  SOURCES contours_test.cpp slice_interpolation_test.cpp
  LIBRARIES anatomesh_contours anatomesh_extraction anatomesh_verification anatomesh_phantoms ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS contours_tests MODULES ${VTK_LIBRARIES})
