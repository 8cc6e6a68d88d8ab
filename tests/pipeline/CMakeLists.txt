anatomesh_add_test(pipeline_tests
  SOURCES config_test.cpp runner_test.cpp cli_test.cpp slice_input_test.cpp point_input_test.cpp
  LIBRARIES anatomesh_pipeline anatomesh_mesh_io anatomesh_image_io)
target_compile_definitions(pipeline_tests PRIVATE ANATOMESH_CLI="$<TARGET_FILE:anatomesh>")
add_dependencies(pipeline_tests anatomesh)
