# Tests of the mesh file formats: round trips, hand-written files, errors and the real surfaces.
anatomesh_add_test(mesh_io_tests
  SOURCES
    surface_io_test.cpp
    volume_io_test.cpp
    solution_io_test.cpp
    atomic_file_test.cpp
    openfoam_test.cpp
  LIBRARIES anatomesh_mesh_io)
