anatomesh_add_test(remeshing_tests SOURCES remesh_test.cpp
  LIBRARIES anatomesh_remeshing anatomesh_metric anatomesh_simplification anatomesh_verification anatomesh_volume anatomesh_mesh_io anatomesh_features)
# The subcommand and the pipeline stage, through the executable.
anatomesh_add_test(remesh_cli_tests
  SOURCES remesh_cli_test.cpp
  LIBRARIES anatomesh_mesh_io nlohmann_json::nlohmann_json)
target_compile_definitions(remesh_cli_tests PRIVATE ANATOMESH_CLI="$<TARGET_FILE:anatomesh>")
add_dependencies(remesh_cli_tests anatomesh)
