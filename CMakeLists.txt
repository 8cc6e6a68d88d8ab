# anatomesh: medical scan data to simulation-ready surface and volume meshes.
cmake_minimum_required(VERSION 3.25)
# C is needed by ITK's package configuration (it runs FindHDF5).
project(anatomesh VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # Debug CGAL code runs ~20x slower; the tests are meant to run optimised.
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(ANATOMESH_BUILD_TESTS "Build the test suite" ON)
option(ANATOMESH_BUILD_BENCHMARKS "Build the benchmarks" ON)

# Warnings for our own targets only; foreign headers are included as SYSTEM.
add_library(anatomesh_warnings INTERFACE)
target_compile_options(anatomesh_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter -Wno-missing-field-initializers)

# Common dependencies found once.  ITK is found only inside modules/image_io, because
# include(${ITK_USE_FILE}) leaks include paths that shadow VTK's headers.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)

# Stages, in data-flow order; every one depends only on core and stages above it.
set(ANATOMESH_MODULES
  core mesh_io image_io extraction contours reconstruction features smoothing verification simplification
  metric support remeshing volume)
# Developers may leave modules out of a build tree while they are being rewritten.
set(ANATOMESH_SKIP_MODULES "" CACHE STRING "Modules not to configure (semicolon list)")
foreach(module IN LISTS ANATOMESH_MODULES)
  if(module IN_LIST ANATOMESH_SKIP_MODULES)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/modules/${module}/CMakeLists.txt)
    add_subdirectory(modules/${module})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sample_volumes/CMakeLists.txt)
  add_subdirectory(sample_volumes)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/CMakeLists.txt)
  add_subdirectory(pipeline)
endif()

if(ANATOMESH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(ANATOMESH_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
