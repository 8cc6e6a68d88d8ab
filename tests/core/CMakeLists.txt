anatomesh_add_test(core_tests SOURCES surface_mesh_test.cpp image_test.cpp tet_mesh_test.cpp topology_test.cpp LIBRARIES anatomesh_core)
