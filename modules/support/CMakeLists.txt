# The G1 geometric support: Walton–Meek edge curves and Gregory patches over the geometric mesh
# (METHOD.md §4), with point, edge and closest-point queries for the remesher.
add_library(anatomesh_support src/geometric_support.cpp src/closest_point.cpp)
target_include_directories(anatomesh_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anatomesh_support PUBLIC anatomesh_core PRIVATE anatomesh_warnings)
