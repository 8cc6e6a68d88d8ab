# Synthetic label-map phantoms with analytically known geometry, for tests, examples and benchmarks.
add_library(anatomesh_phantoms
  src/phantoms.cpp)
target_include_directories(anatomesh_phantoms PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anatomesh_phantoms
  PUBLIC anatomesh_core
  PRIVATE anatomesh_warnings)
