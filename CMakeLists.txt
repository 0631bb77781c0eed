# dualheading: absolute heading from two GNSS antennas on one rigid mount.
cmake_minimum_required(VERSION 3.22)
project(dualheading VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DUALHEADING_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DUALHEADING_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(DUALHEADING_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(DUALHEADING_FUZZ "Build the libFuzzer harnesses in tests/fuzz (clang; scripts/fuzz.sh)" OFF)
# The Python module (apps/python) needs pybind11 and numpy for one interpreter:
# Debian's /usr/bin/python3 by default (its python3-numpy, pybind11-dev), not
# whichever python3 comes first on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Interpreter the Python module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
find_package(pybind11 CONFIG QUIET)
if(DUALHEADING_SANITIZE)
  # The interpreter is not built with ASan: the module could not be imported.
  set(_dualheading_python_default OFF)
  message(STATUS "Python module off under DUALHEADING_SANITIZE")
elseif(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
  set(_dualheading_python_default ON)
else()
  set(_dualheading_python_default OFF)
  message(STATUS "Python module off: needs pybind11 and numpy for ${Python3_EXECUTABLE} "
    "(Debian: pybind11-dev python3-numpy python3-dev)")
endif()
option(DUALHEADING_BUILD_PYTHON "Build the dualheading Python module (apps/python)"
  ${_dualheading_python_default})
option(DUALHEADING_STATIC_DEPS
  "Link Ceres' SuiteSparse/BLAS/LAPACK/glog chain, GeographicLib and libstdc++ statically (faster start-up)"
  ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# A rebuild after a small change (or in a second build tree) reuses the objects
# ccache already holds; without ccache nothing changes.
find_program(DUALHEADING_CCACHE ccache)
if(DUALHEADING_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${DUALHEADING_CCACHE})
endif()

include(GNUInstallDirs)
include(cmake/FindDependencies.cmake)
if(DUALHEADING_STATIC_DEPS)
  include(cmake/StaticDeps.cmake)
else()
  function(dualheading_static_runtime target)
  endfunction()
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
# Our matrices are small: Eigen's own OpenMP threading of products only adds
# thread start-up and contention (the grid search parallelises explicitly).
add_compile_definitions(EIGEN_DONT_PARALLELIZE)
if(DUALHEADING_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen turns its hand-made aligned malloc on under ASan (__SANITIZE_ADDRESS__), but the
  # Debian Ceres library was built with plain malloc/free: the linker mixes both copies of
  # Eigen's inline allocators and ASan reports bad-free inside ceres::Covariance. Keep ours
  # the same as Ceres' (glibc malloc is 16-byte aligned on x86-64).
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

# Adds one library target dualheading::<name> built from every .cpp in its
# folder but those after EXCLUDE, or only from those after SOURCES; its headers
# (those of its sources in the SOURCES form) install under
# include/dualheading/<folder>/.
function(dualheading_add_library name)
  cmake_parse_arguments(PARSE_ARGV 1 _arg "" "" "SOURCES;EXCLUDE")
  set(_dir ${CMAKE_CURRENT_SOURCE_DIR})
  if(_arg_SOURCES)
    list(TRANSFORM _arg_SOURCES PREPEND ${_dir}/ OUTPUT_VARIABLE _sources)
    list(TRANSFORM _sources REPLACE "\\.cpp$" ".h" OUTPUT_VARIABLE _headers)
  else()
    file(GLOB _sources CONFIGURE_DEPENDS ${_dir}/*.cpp)
    file(GLOB _headers CONFIGURE_DEPENDS ${_dir}/*.h)
    foreach(_excluded ${_arg_EXCLUDE})
      string(REGEX REPLACE "\\.cpp$" ".h" _excluded_header ${_excluded})
      list(REMOVE_ITEM _sources ${_dir}/${_excluded})
      list(REMOVE_ITEM _headers ${_dir}/${_excluded_header})
    endforeach()
  endif()
  get_filename_component(_folder ${_dir} NAME)
  add_library(dualheading_${name} ${_sources} ${_headers})
  add_library(dualheading::${name} ALIAS dualheading_${name})
  set_target_properties(dualheading_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME dualheading_${name})
  target_include_directories(dualheading_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/dualheading>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # Consumers compile our headers as C++20 without setting a standard themselves.
  target_compile_features(dualheading_${name} PUBLIC cxx_std_20)
  install(FILES ${_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dualheading/${_folder})
  # One export set per component: find_package(dualheading COMPONENTS io)
  # loads io's targets alone and finds only io's dependencies.
  install(TARGETS dualheading_${name} EXPORT dualheading_${name}Targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT dualheading_${name}Targets NAMESPACE dualheading::
    DESTINATION ${DUALHEADING_CONFIG_DIR})
endfunction()

# dualheading/version.h, beside the io headers (every component has io).
set(DUALHEADING_CONFIG_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/dualheading)
configure_file(cmake/version.h.in ${PROJECT_BINARY_DIR}/include/dualheading/version.h @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/include/dualheading/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dualheading)

add_subdirectory(io)
add_subdirectory(solver)
add_subdirectory(nav)
add_subdirectory(apps)
if(DUALHEADING_BUILD_PYTHON)
  if(NOT pybind11_FOUND OR NOT Python3_NumPy_FOUND)
    message(FATAL_ERROR "DUALHEADING_BUILD_PYTHON needs pybind11 and numpy for ${Python3_EXECUTABLE}")
  endif()
  add_subdirectory(apps/python)
endif()

if(DUALHEADING_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DUALHEADING_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(DUALHEADING_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(CMakePackageConfigHelpers)
set(_cfgdir ${DUALHEADING_CONFIG_DIR})
configure_package_config_file(cmake/dualheadingConfig.cmake.in
  ${CMAKE_BINARY_DIR}/dualheadingConfig.cmake INSTALL_DESTINATION ${_cfgdir})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/dualheadingConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/dualheadingConfig.cmake
  ${CMAKE_BINARY_DIR}/dualheadingConfigVersion.cmake
  cmake/FindDependencies.cmake DESTINATION ${_cfgdir})
