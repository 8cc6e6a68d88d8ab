# Checks that are independent of the algorithms whose promises they verify: topology,
# exact self-intersections, element quality, volume-versus-surface agreement, Hausdorff
# distance, thin parts' widths.  CGAL is confined to three slow translation units:
# src/exact_predicates.cpp (everything else uses its plain wrappers in src/exact_predicates.h),
# src/hausdorff.cpp and src/thickness.cpp.
find_package(CGAL 5.5 REQUIRED)

add_library(anatomesh_verification
  src/exact_predicates.cpp
  src/surface_check.cpp
  src/self_intersection.cpp
  src/quality.cpp
  src/volume_boundary.cpp
  src/winding_number.cpp
  src/hausdorff.cpp
  src/thickness.cpp)
target_include_directories(anatomesh_verification PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anatomesh_verification
  PUBLIC anatomesh_core
  PRIVATE CGAL::CGAL TBB::tbb anatomesh_warnings)
