# io: file formats in and out, and the GNSS value types they carry.
dualheading_add_library(io EXCLUDE plot.cpp)
find_package(nlohmann_json 3 REQUIRED)
# Header-only and used only inside scenario_json.cpp: BUILD_INTERFACE keeps it
# out of the installed package's link interface (consumers need not have it).
target_link_libraries(dualheading_io PUBLIC Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

# The figure writer is a library of its own: cairo brings 18 shared libraries
# that the dynamic loader would otherwise map at every start of every program
# linking io (a fifth of a short `solve` run). Static builds export cairo by
# its plain library name so the installed package needs no pkg-config target.
dualheading_add_library(plot SOURCES plot.cpp)
# Figures are written through io::OutputFile (checked writes, OUT.partial).
target_link_libraries(dualheading_plot PUBLIC dualheading::io)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
target_link_libraries(dualheading_plot PRIVATE $<BUILD_INTERFACE:PkgConfig::CAIRO>
  $<INSTALL_INTERFACE:cairo>)
