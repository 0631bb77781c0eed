# The installed package works for a stranger's project. Two steps:
#   -DSTEP=install: installs the build tree into PREFIX (a scratch folder);
#   -DSTEP=consumer: configures and builds the CMake project in PROJECT_DIR
#     against PREFIX with CONFIGURE_ARGS, runs its program PROGRAM with ARGS
#     and fails unless it exits 0 and its output matches every EXPECT regex.
# Optional: README + VERBATIM: README must hold the file VERBATIM verbatim.
cmake_minimum_required(VERSION 3.22)
if(STEP STREQUAL "install")
  file(REMOVE_RECURSE ${PREFIX})
  execute_process(COMMAND ${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${PREFIX}
    RESULT_VARIABLE rc OUTPUT_QUIET)
  if(rc)
    message(FATAL_ERROR "install failed: ${rc}")
  endif()
  return()
endif()

if(VERBATIM)
  file(READ ${VERBATIM} _example)
  file(READ ${README} _readme)
  string(FIND "${_readme}" "${_example}" _at)
  if(_at EQUAL -1)
    message(FATAL_ERROR "${README} does not hold ${VERBATIM} verbatim")
  endif()
endif()

get_filename_component(_name ${PROJECT_DIR} NAME)
set(_build ${BINARY_DIR}/consumer_build/${_name})
file(REMOVE_RECURSE ${_build})
separate_arguments(_configure_args UNIX_COMMAND "${CONFIGURE_ARGS}")
execute_process(COMMAND ${CMAKE_COMMAND} -S ${PROJECT_DIR} -B ${_build}
  -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_BUILD_TYPE=Release ${_configure_args}
  RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "${_name}: configure failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${_build} -j2 RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "${_name}: build failed: ${rc}")
endif()
separate_arguments(_args UNIX_COMMAND "${ARGS}")
execute_process(COMMAND ${_build}/${PROGRAM} ${_args} RESULT_VARIABLE rc OUTPUT_VARIABLE out
  ERROR_VARIABLE err)
message(STATUS "${out}${err}")
if(rc)
  message(FATAL_ERROR "${_name}: ${PROGRAM} exited with ${rc}")
endif()
foreach(_regex IN LISTS EXPECT)
  if(NOT out MATCHES "${_regex}")
    message(FATAL_ERROR "${_name}: output does not match '${_regex}'")
  endif()
endforeach()
