# Mesh file formats: surfaces (STL, OBJ, PLY, OFF, VTP/VTK, Medit), volumes (VTU, Medit, Gmsh
# MSH 4.1, OpenFOAM polyMesh) and Medit .sol solutions.  VTK is confined to src/vtk_io.cpp and linked PRIVATE.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOLegacy IOGeometry IOPLY)

add_library(anatomesh_mesh_io
  src/atomic_file.cpp
  src/text_io.cpp
  src/surface_io.cpp
  src/volume_io.cpp
  src/stl_io.cpp
  src/obj_io.cpp
  src/off_io.cpp
  src/ply_io.cpp
  src/medit_io.cpp
  src/gmsh_io.cpp
  src/openfoam_io.cpp
  src/preflight_io.cpp
  src/legacy_vtk_io.cpp
  src/vtk_io.cpp)
target_include_directories(anatomesh_mesh_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anatomesh_mesh_io
  PUBLIC anatomesh_core
  PRIVATE anatomesh_warnings ${VTK_LIBRARIES})
# Without the autoinit the VTK factories are not registered and the readers crash.
vtk_module_autoinit(TARGETS anatomesh_mesh_io MODULES ${VTK_LIBRARIES})
