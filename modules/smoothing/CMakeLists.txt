# Non-shrinking Taubin lambda|mu smoothing (METHOD.md §1).
add_library(anatomesh_smoothing src/taubin_smoothing.cpp)
target_include_directories(anatomesh_smoothing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anatomesh_smoothing PUBLIC anatomesh_core PRIVATE TBB::tbb anatomesh_warnings)
