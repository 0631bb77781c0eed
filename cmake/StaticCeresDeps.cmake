# Re-points Ceres' link interface at static archives of its dependencies.
#
# Debian's Ceres is itself a static library, but its link interface names the
# shared SuiteSparse, ATLAS BLAS/LAPACK, gfortran, glog and gflags libraries:
# 25 of the 48 libraries the dynamic loader maps and relocates at every start
# of the CLI. That start-up is a fixed cost of every run, and on a 300-epoch
# log it is a tenth of the run (benchmarks/results/speed.md). Only the objects
# Ceres references are taken from the archives, so the binaries grow by ~3 MB.
#
# Each dependency without an archive (or not position-independent, like
# Debian's libunwind.a) stays shared: metis has no archive in Debian.
# Included from the top-level CMakeLists only; the installed package config
# leaves Ceres as Debian ships it.

# Archive of `name` in the system library directories, or the shared library
# `fallback` when there is none.
function(_dualheading_archive_or out name fallback)
  find_library(_archive_${name} NAMES lib${name}.a NO_CACHE)
  if(_archive_${name})
    set(${out} ${_archive_${name}} PARENT_SCOPE)
  else()
    set(${out} ${fallback} PARENT_SCOPE)
    set(_dualheading_static_missing "${_dualheading_static_missing} ${name}" PARENT_SCOPE)
  endif()
endfunction()

# gfortran's runtime lives in the compiler's own directory.
function(_dualheading_compiler_archive_or out name fallback)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=lib${name}.a
    OUTPUT_VARIABLE _path OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(IS_ABSOLUTE "${_path}" AND EXISTS "${_path}")
    set(${out} ${_path} PARENT_SCOPE)
  else()
    set(${out} ${fallback} PARENT_SCOPE)
    set(_dualheading_static_missing "${_dualheading_static_missing} ${name}" PARENT_SCOPE)
  endif()
endfunction()

# Static CHOLMOD still needs METIS and libgomp (after the group: earlier ones
# do not resolve it), static glog libunwind, both only shared
# in Debian (METIS without its -dev symlink); without them nothing changes.
find_library(_dualheading_metis NAMES metis libmetis.so.5 NO_CACHE)
find_library(_dualheading_unwind NAMES unwind libunwind.so.8 NO_CACHE)
if(NOT _dualheading_metis OR NOT _dualheading_unwind)
  message(STATUS "Ceres dependencies linked shared (no shared metis or libunwind found)")
  return()
endif()

set(_dualheading_static_missing "")
set(_archives "")
# Dependents before their dependencies; the link group rescans them anyway.
foreach(name glog gflags spqr cholmod ccolamd camd colamd amd suitesparseconfig cxsparse lapack
    f77blas cblas atlas)
  _dualheading_archive_or(_lib ${name} ${name})
  list(APPEND _archives ${_lib})
endforeach()
foreach(name gfortran quadmath)
  _dualheading_compiler_archive_or(_lib ${name} ${name})
  list(APPEND _archives ${_lib})
endforeach()

string(JOIN "," _group ${_archives})
set_property(TARGET Ceres::ceres PROPERTY INTERFACE_LINK_LIBRARIES Threads::Threads
  "$<LINK_GROUP:RESCAN,${_group}>" ${_dualheading_unwind} ${_dualheading_metis} ${OpenMP_gomp_LIBRARY} rt
  Eigen3::Eigen)
if(_dualheading_static_missing)
  message(STATUS "Ceres dependencies linked shared (no static archive):${_dualheading_static_missing}")
else()
  message(STATUS "Ceres dependencies linked from static archives")
endif()
