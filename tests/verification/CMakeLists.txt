# Tests of the independent checks: topology, exact self-intersections, quality, volume boundary,
# thin parts.
set(verification_test_sources
  surface_check_test.cpp self_intersection_test.cpp quality_test.cpp volume_boundary_test.cpp thickness_test.cpp)
set(verification_test_libraries anatomesh_verification)
# The real surfaces are read with mesh_io when that module is part of the build.
if(TARGET anatomesh_mesh_io)
  list(APPEND verification_test_sources real_surfaces_test.cpp)
  list(APPEND verification_test_libraries anatomesh_mesh_io)
endif()
anatomesh_add_test(verification_tests
  SOURCES ${verification_test_sources}
  LIBRARIES ${verification_test_libraries})
