# Benchmarks: programs that print tables of measured figures (never asserted in tests).
add_executable(simplify_table simplify_table.cpp)
target_link_libraries(simplify_table PRIVATE anatomesh_simplification anatomesh_verification anatomesh_mesh_io anatomesh_extraction anatomesh_image_io anatomesh_smoothing anatomesh_warnings)
