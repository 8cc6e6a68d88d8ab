# Slice contours (text and VTP polylines) joined into a closed surface, and thick-slice stacks
# interpolated between slices: both through a signed distance field iso-surfaced by extraction.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)

add_library(anatomesh_contours
  src/contour_io.cpp
  src/contour_surface.cpp
  src/distance_transform.cpp
  src/slice_interpolation.cpp)
target_include_directories(anatomesh_contours PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anatomesh_contours
  PUBLIC anatomesh_core anatomesh_extraction
  PRIVATE anatomesh_warnings TBB::tbb ${VTK_LIBRARIES})
# Without the module initialisation VTK's object factories are empty (segfault on first use).
vtk_module_autoinit(TARGETS anatomesh_contours MODULES ${VTK_LIBRARIES})
