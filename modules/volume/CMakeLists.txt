# Tetrahedral meshing of a closed, labelled surface with TetGen; the only module that sees TetGen.
# TetGen has no CMake package: find its header and library and wrap them in an imported target.
# TETLIBRARY declares the tetrahedralize(char*, ...) overload (and makes TetGen throw, not exit).
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY tet REQUIRED)
if(NOT TARGET anatomesh::tetgen)
  add_library(anatomesh::tetgen UNKNOWN IMPORTED)
  set_target_properties(anatomesh::tetgen PROPERTIES
    IMPORTED_LOCATION ${TETGEN_LIBRARY}
    INTERFACE_SYSTEM_INCLUDE_DIRECTORIES ${TETGEN_INCLUDE_DIR}
    INTERFACE_COMPILE_DEFINITIONS TETLIBRARY)
endif()

add_library(anatomesh_volume
  src/tetrahedralize.cpp
  src/region_labels.cpp
  src/tetgen_process.cpp
  src/size_field.cpp
  src/cap_open_ends.cpp
  src/sliver_repair.cpp)
target_include_directories(anatomesh_volume PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anatomesh_volume
  PUBLIC anatomesh_core anatomesh_verification  # VolumeReport holds a TetQualityReport
  PRIVATE anatomesh::tetgen anatomesh_warnings)
