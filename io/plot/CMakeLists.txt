# plot: PNG/SVG/PDF figures. A library of its own: cairo brings 18 shared
# libraries that the dynamic loader would otherwise map at every start of
# every program linking io (a fifth of a short `solve` run). Static builds
# export cairo by its plain library name so the installed package needs no
# pkg-config target.
dualheading_add_library(plot)
# Figures are written through io::OutputFile (checked writes, OUT.partial).
target_link_libraries(dualheading_plot PUBLIC dualheading::io)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
target_link_libraries(dualheading_plot PRIVATE $<BUILD_INTERFACE:PkgConfig::CAIRO>
  $<INSTALL_INTERFACE:cairo>)
