anatomesh_add_test(metric_tests
  SOURCES curvature_test.cpp metric_operations_test.cpp geometric_metric_test.cpp
  LIBRARIES anatomesh_metric anatomesh_features anatomesh_mesh_io Eigen3::Eigen)
# The subcommand and the pipeline stage, through the executable.
anatomesh_add_test(metric_cli_tests
  SOURCES metric_cli_test.cpp
  LIBRARIES anatomesh_mesh_io nlohmann_json::nlohmann_json)
target_compile_definitions(metric_cli_tests PRIVATE ANATOMESH_CLI="$<TARGET_FILE:anatomesh>")
add_dependencies(metric_cli_tests anatomesh)
