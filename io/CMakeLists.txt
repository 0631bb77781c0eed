# io: file formats in and out, and the GNSS value types they carry.
dualheading_add_library(io)
# cairo renders plot.cpp only (PNG and SVG). Static builds export it by its
# plain library name so the installed package needs no pkg-config target.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
target_link_libraries(dualheading_io PRIVATE $<BUILD_INTERFACE:PkgConfig::CAIRO>
  $<INSTALL_INTERFACE:cairo>)
find_package(nlohmann_json 3 REQUIRED)
# Header-only and used only inside scenario_json.cpp: BUILD_INTERFACE keeps it
# out of the installed package's link interface (consumers need not have it).
target_link_libraries(dualheading_io PUBLIC Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
