# Links the dependencies of our programs from static archives where Debian
# ships them: Ceres' SuiteSparse, ATLAS BLAS/LAPACK, gfortran, glog and gflags
# chain, and GeographicLib (dualheading_static_runtime adds libstdc++).
#
# Debian's Ceres is itself a static library, but its link interface names 25
# shared libraries, and every shared library is mapped and relocated by the
# dynamic loader at each start of the CLI. That start-up is a fixed cost of
# every run, and on a 300-epoch log it was a fifth of the run
# (benchmarks/results/speed.md). Only the objects that are referenced are
# taken from the archives, so the programs grow by ~3 MB.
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

# gfortran's runtime archives live in the compiler's own directory and come
# with gfortran (libgfortran-12-dev), which Ceres does not depend on; without
# them the runtime library `so_name` that libatlas3-base brings is linked.
function(_dualheading_compiler_archive_or out name so_name)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=lib${name}.a
    OUTPUT_VARIABLE _path OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(IS_ABSOLUTE "${_path}" AND EXISTS "${_path}")
    set(${out} ${_path} PARENT_SCOPE)
    return()
  endif()
  find_library(_shared_${name} NAMES ${name} ${so_name} NO_CACHE)
  set(${out} ${_shared_${name}} PARENT_SCOPE)
  set(_dualheading_static_missing "${_dualheading_static_missing} ${name}" PARENT_SCOPE)
endfunction()

# True while the target being linked is a shared library or module (the
# Python module): those cannot take archives that are not position-independent
# for that (GeographicLib's, libgfortran's TLS model), so they keep the shared
# libraries Debian links. Used in the link interfaces below.
set(_linking_shared "$<OR:$<STREQUAL:$<TARGET_PROPERTY:TYPE>,SHARED_LIBRARY>,\
$<STREQUAL:$<TARGET_PROPERTY:TYPE>,MODULE_LIBRARY>>")

# GeographicLib's archive, for programs. Only the interface target
# FindDependencies makes from Debian's Find module.
find_library(_dualheading_geographiclib NAMES libGeographicLib.a NO_CACHE)
get_target_property(_dualheading_geographiclib_type GeographicLib::GeographicLib TYPE)
if(_dualheading_geographiclib AND _dualheading_geographiclib_type STREQUAL "INTERFACE_LIBRARY")
  get_target_property(_shared GeographicLib::GeographicLib INTERFACE_LINK_LIBRARIES)
  string(JOIN ";" _shared ${_shared})
  set_property(TARGET GeographicLib::GeographicLib PROPERTY INTERFACE_LINK_LIBRARIES
    "$<${_linking_shared}:${_shared}>" "$<$<NOT:${_linking_shared}>:${_dualheading_geographiclib}>")
endif()

# libstdc++ and libgcc linked into `target` (a program): with GeographicLib
# static nothing else needs the shared libstdc++. Not under the sanitizers,
# whose runtimes expect the shared one.
function(dualheading_static_runtime target)
  if(NOT DUALHEADING_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_link_options(${target} PRIVATE -static-libstdc++ -static-libgcc)
  endif()
endfunction()

# Static CHOLMOD still needs METIS and libgomp (after the group: an earlier
# libgomp does not resolve it), and static glog needs libunwind, all three
# only shared in Debian (METIS without its -dev symlink, libunwind.a not
# position-independent); without them Ceres stays as Debian links it.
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
_dualheading_compiler_archive_or(_gfortran gfortran libgfortran.so.5)
_dualheading_compiler_archive_or(_quadmath quadmath libquadmath.so.0)
if(NOT _gfortran OR NOT _quadmath)
  message(STATUS "Ceres dependencies linked shared (no gfortran runtime found)")
  return()
endif()
list(APPEND _archives ${_gfortran} ${_quadmath})

string(JOIN "," _group ${_archives})
set(_static_interface Threads::Threads "$<LINK_GROUP:RESCAN,${_group}>" ${_dualheading_unwind}
  ${_dualheading_metis} ${OpenMP_gomp_LIBRARY} rt Eigen3::Eigen)
# Shared libraries and modules: Ceres' link interface as Debian ships it.
get_target_property(_shared_interface Ceres::ceres INTERFACE_LINK_LIBRARIES)
string(JOIN ";" _static_interface ${_static_interface})
string(JOIN ";" _shared_interface ${_shared_interface})
set_property(TARGET Ceres::ceres PROPERTY INTERFACE_LINK_LIBRARIES
  "$<${_linking_shared}:${_shared_interface}>" "$<$<NOT:${_linking_shared}>:${_static_interface}>")
if(_dualheading_static_missing)
  message(STATUS "Ceres dependencies linked shared (no static archive):${_dualheading_static_missing}")
else()
  message(STATUS "Ceres dependencies linked from static archives")
endif()
