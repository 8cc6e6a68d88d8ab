# Tests of TetGen meshing: kept boundaries, regions, bounds, and failures that must not kill the process.
set(volume_test_sources tetrahedralize_test.cpp cfd_volume_test.cpp)
set(volume_test_libraries anatomesh_volume anatomesh_verification)
# The real surfaces are read with mesh_io when that module is part of the build.
if(TARGET anatomesh_mesh_io)
  list(APPEND volume_test_sources real_surfaces_test.cpp cfd_outputs_test.cpp)
  list(APPEND volume_test_libraries anatomesh_mesh_io)
endif()
anatomesh_add_test(volume_tests
  SOURCES ${volume_test_sources}
  LIBRARIES ${volume_test_libraries})
