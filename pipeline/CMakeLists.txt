# The pipeline on top of the stages: config table, runner, reports, and the anatomesh CLI.
add_library(anatomesh_pipeline
  src/config_schema.cpp
  src/config.cpp
  src/runner.cpp
  src/report.cpp
  src/sha256.cpp
  src/label_boundary_distance.cpp
  src/slice_input.cpp)
target_include_directories(anatomesh_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(anatomesh_pipeline
  PUBLIC anatomesh_core anatomesh_extraction anatomesh_contours anatomesh_reconstruction anatomesh_features anatomesh_smoothing anatomesh_simplification anatomesh_metric anatomesh_remeshing anatomesh_verification anatomesh_volume
         anatomesh_phantoms anatomesh_mesh_io nlohmann_json::nlohmann_json  # runner.h names VolumeWriteOptions
  PRIVATE anatomesh_image_io yaml-cpp anatomesh_warnings)

add_executable(anatomesh cli/main.cpp)
target_link_libraries(anatomesh PRIVATE anatomesh_pipeline anatomesh_mesh_io anatomesh_image_io CLI11::CLI11 spdlog::spdlog fmt::fmt anatomesh_warnings)
