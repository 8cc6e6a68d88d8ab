# One test executable per module, mirroring modules/; ctest runs them all.
set(ANATOMESH_SOURCE_DIR ${PROJECT_SOURCE_DIR})
# Real public data lives beside the project; tests that need it skip when it is absent.
set(ANATOMESH_SHARED_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data CACHE PATH "Folder of the real test data")

# anatomesh_add_test(NAME SOURCES... LIBRARIES ...)
function(anatomesh_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} anatomesh_test_support GTest::gtest_main anatomesh_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "ANATOMESH_SHARED_DATA=${ANATOMESH_SHARED_DATA_DIR}")
endfunction()

add_library(anatomesh_test_support STATIC support/test_support.cpp)
target_include_directories(anatomesh_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(anatomesh_test_support PUBLIC anatomesh_core GTest::gtest)
target_compile_definitions(anatomesh_test_support PUBLIC
  ANATOMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

file(GLOB test_directories LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(directory IN LISTS test_directories)
  if(IS_DIRECTORY ${directory} AND EXISTS ${directory}/CMakeLists.txt)
    add_subdirectory(${directory})
  endif()
endforeach()
