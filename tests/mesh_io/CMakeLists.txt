# Tests of the mesh file formats: round trips, hand-written files, errors and the real surfaces.
anatomesh_add_test(mesh_io_tests
  SOURCES
    surface_io_test.cpp
    volume_io_test.cpp
    solution_io_test.cpp
    atomic_file_test.cpp
    openfoam_test.cpp
  LIBRARIES anatomesh_mesh_io)
# Our files read by VTK's readers: the test links VTK itself, as no module exposes it.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOGeometry IOPLY)
anatomesh_add_test(mesh_io_foreign_reader_tests SOURCES foreign_readers_test.cpp LIBRARIES anatomesh_mesh_io ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS mesh_io_foreign_reader_tests MODULES ${VTK_LIBRARIES})
