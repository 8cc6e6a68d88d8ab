anatomesh_add_test(simplification_tests SOURCES simplify_test.cpp triangle_geometry_test.cpp LIBRARIES anatomesh_simplification)
# The geometric kernels are private to the simplifier (src/); their test reads them from there.
target_include_directories(simplification_tests PRIVATE ${PROJECT_SOURCE_DIR}/modules/simplification/src)
