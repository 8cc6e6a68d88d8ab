# Iso-surface extraction from label maps and grey images (VTK flying edges), in physical coordinates.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel FiltersCore FiltersGeneral ImagingCore)

add_library(anatomesh_extraction
  src/extract_surface.cpp)
target_include_directories(anatomesh_extraction PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anatomesh_extraction
  PUBLIC anatomesh_core
  PRIVATE anatomesh_warnings ${VTK_LIBRARIES})
# Without the module initialisation VTK's object factories are empty (segfault on first use).
vtk_module_autoinit(TARGETS anatomesh_extraction MODULES ${VTK_LIBRARIES})
