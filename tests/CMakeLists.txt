# One GoogleTest executable per *_test.cpp, mirroring the source folders.
find_package(GTest 1.12 REQUIRED)
include(GoogleTest)

# Sanitizer builds run several times slower: give each test the time
# scripts/sanitize.sh gives ctest.
set(_test_timeout_s 300)
if(DUALHEADING_SANITIZE)
  set(_test_timeout_s 1200)
endif()

file(GLOB_RECURSE _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER _tests EXCLUDE REGEX "/consumer/")
foreach(_src ${_tests})
  file(RELATIVE_PATH _rel ${CMAKE_CURRENT_SOURCE_DIR} ${_src})
  get_filename_component(_dir ${_rel} DIRECTORY)
  get_filename_component(_name ${_src} NAME_WE)
  set(_target ${_dir}_${_name})
  add_executable(${_target} ${_src} ${CMAKE_CURRENT_SOURCE_DIR}/test_paths.h)
  set_target_properties(${_target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_include_directories(${_target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${_target} PRIVATE
    DUALHEADING_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    DUALHEADING_CLI="$<TARGET_FILE:dualheading>"
    DUALHEADING_TEST_TMP="${CMAKE_BINARY_DIR}/test_tmp")
  target_link_libraries(${_target} PRIVATE dualheading::nav dualheading::solver dualheading::io
    dualheading::plot
    Ceres::ceres GTest::gtest_main GTest::gmock)
  if(_dir STREQUAL "apps")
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

# The Python module's unittest files (tests/apps/python/*_test.py), one ctest
# each, run by the interpreter the module was built for.
if(DUALHEADING_BUILD_PYTHON)
  file(GLOB _python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/python/*_test.py)
  foreach(_src ${_python_tests})
    get_filename_component(_name ${_src} NAME_WE)
    add_test(NAME apps_python_${_name}
      COMMAND ${Python3_EXECUTABLE} -m unittest -v ${_name}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/apps/python)
    set_tests_properties(apps_python_${_name} PROPERTIES TIMEOUT ${_test_timeout_s}
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;DUALHEADING_DATA_DIR=${PROJECT_SOURCE_DIR}/data;DUALHEADING_CLI=$<TARGET_FILE:dualheading>;DUALHEADING_TEST_TMP=${CMAKE_BINARY_DIR}/test_tmp")
  endforeach()
endif()
