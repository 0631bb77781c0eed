# The GoogleTest suite, mirroring the source folders.
find_package(GTest 1.12 REQUIRED)
include(GoogleTest)

# Sanitizer builds run several times slower: give each test the time
# scripts/sanitize.sh gives ctest.
set(_test_timeout_s 300)
if(DUALHEADING_SANITIZE)
  set(_test_timeout_s 1200)
endif()

# One GoogleTest executable per test folder (tests/io/rinex → io_rinex_tests),
# each *_test.cpp of the folder a translation unit of it: a hundred links of
# the static libraries were a third of the suite's build. ctest still runs
# every test case on its own (gtest_discover_tests). The GoogleTest, GoogleMock
# and Eigen headers are precompiled once and reused by every test target.
file(GLOB_RECURSE _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER _tests EXCLUDE REGEX "/consumer/")
set(_test_dirs "")
foreach(_src ${_tests})
  file(RELATIVE_PATH _rel ${CMAKE_CURRENT_SOURCE_DIR} ${_src})
  get_filename_component(_dir ${_rel} DIRECTORY)
  list(APPEND _test_dirs ${_dir})
endforeach()
list(REMOVE_DUPLICATES _test_dirs)
list(SORT _test_dirs)
set(_pch_target "")
foreach(_dir ${_test_dirs})
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/*_test.cpp)
  string(REPLACE "/" "_" _target "${_dir}_tests")
  add_executable(${_target} ${_srcs})
  set_target_properties(${_target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  # "test_paths.h", "nav/fusion/gao_simulation_fixture.h" from tests/; "apps/..." from the root.
  target_include_directories(${_target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${_target} PRIVATE
    DUALHEADING_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    DUALHEADING_CLI="$<TARGET_FILE:dualheading>"
    DUALHEADING_TEST_TMP="${CMAKE_BINARY_DIR}/test_tmp")
  target_link_libraries(${_target} PRIVATE dualheading::nav_experiment dualheading::nav
    dualheading::sim dualheading::solver dualheading::io dualheading::plot
    Ceres::ceres GTest::gtest_main GTest::gmock)
  if(_pch_target STREQUAL "")
    target_precompile_headers(${_target} PRIVATE <gtest/gtest.h> <gmock/gmock.h> <Eigen/Core>
      <Eigen/Dense> <string> <vector> <filesystem>)
    set(_pch_target ${_target})
  else()
    target_precompile_headers(${_target} REUSE_FROM ${_pch_target})
  endif()
  if(_dir MATCHES "^apps")
    add_dependencies(${_target} dualheading)
  endif()
  gtest_discover_tests(${_target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${_test_timeout_s})
endforeach()
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test_tmp)

# The installed package works for a stranger's project: install into a scratch
# prefix, then configure, build and run tests/consumer against it.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${CMAKE_BINARY_DIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600)
