# Hausdorff-bounded simplification into a geometric mesh (METHOD.md §2).
add_library(anatomesh_simplification src/simplify.cpp)
target_include_directories(anatomesh_simplification PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anatomesh_simplification PUBLIC anatomesh_core anatomesh_features PRIVATE anatomesh_warnings)
