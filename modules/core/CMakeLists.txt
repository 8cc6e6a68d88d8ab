# Core types every stage shares: meshes, images, metric tensors, errors, logging.
add_library(anatomesh_core
  src/surface_mesh.cpp
  src/tet_mesh.cpp
  src/image.cpp
  src/logger.cpp
  src/topology.cpp)
target_include_directories(anatomesh_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anatomesh_core PRIVATE anatomesh_warnings)
