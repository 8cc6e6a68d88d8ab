# Non-shrinking Taubin lambda|mu smoothing (METHOD.md §1); the exact self-intersection finder of
# verification tells it where smoothing made the surface cross itself, to undo it there.
add_library(anatomesh_smoothing src/taubin_smoothing.cpp)
target_include_directories(anatomesh_smoothing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anatomesh_smoothing PUBLIC anatomesh_core PRIVATE anatomesh_verification TBB::tbb anatomesh_warnings)
