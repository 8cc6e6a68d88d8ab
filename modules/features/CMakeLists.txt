# Feature detection: ridges, corners, boundaries and label interfaces, tagged on the mesh.
add_library(anatomesh_features src/detect_features.cpp)
target_include_directories(anatomesh_features PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anatomesh_features PUBLIC anatomesh_core PRIVATE anatomesh_warnings)
