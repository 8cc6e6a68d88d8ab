# Unit-mesh adaptation in a Riemannian metric over the G1 support (METHOD.md §5): the
# computational mesh.
add_library(anatomesh_remeshing src/remesh.cpp src/feature_curves.cpp src/unit_mesh_report.cpp)
target_include_directories(anatomesh_remeshing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anatomesh_remeshing
  PUBLIC anatomesh_core anatomesh_features anatomesh_metric
  PRIVATE anatomesh_support anatomesh_warnings)
