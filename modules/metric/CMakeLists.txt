# Curvature, the geometric metric and its gradation (METHOD.md §3); Eigen stays in the .cpp files.
add_library(anatomesh_metric src/curvature.cpp src/geometric_metric.cpp)
target_include_directories(anatomesh_metric PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anatomesh_metric
  PUBLIC anatomesh_core anatomesh_mesh_io
  PRIVATE anatomesh_features Eigen3::Eigen TBB::tbb anatomesh_warnings)
