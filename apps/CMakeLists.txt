# apps: the dualheading command line; parses arguments and calls the libraries.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
file(GLOB _app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(_plot_sources ${CMAKE_CURRENT_SOURCE_DIR}/cmd_plot.cpp ${CMAKE_CURRENT_SOURCE_DIR}/plot_main.cpp)
list(REMOVE_ITEM _app_sources ${_plot_sources})

# What both programs share, compiled once.
add_library(dualheading_apps_common OBJECT cli_main.cpp log_inputs.cpp option_checks.cpp)
list(REMOVE_ITEM _app_sources ${CMAKE_CURRENT_SOURCE_DIR}/cli_main.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/log_inputs.cpp ${CMAKE_CURRENT_SOURCE_DIR}/option_checks.cpp)
target_compile_definitions(dualheading_apps_common PRIVATE DUALHEADING_VERSION="${PROJECT_VERSION}")
# apps/ headers are included as "apps/<file>.h" from the source root.
target_include_directories(dualheading_apps_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dualheading_apps_common PUBLIC dualheading::solver dualheading::io
  CLI11::CLI11)

add_executable(dualheading ${_app_sources})
target_link_libraries(dualheading PRIVATE dualheading_apps_common dualheading::nav
  dualheading::sim dualheading::solver dualheading::io CLI11::CLI11 nlohmann_json::nlohmann_json)
# `dualheading plot` runs this one (plot_forward.cpp): only it links cairo.
add_executable(dualheading-plot ${_plot_sources})
target_link_libraries(dualheading-plot PRIVATE dualheading_apps_common dualheading::plot
  dualheading::solver dualheading::io CLI11::CLI11)
add_dependencies(dualheading dualheading-plot)
dualheading_static_runtime(dualheading)
dualheading_static_runtime(dualheading-plot)
install(TARGETS dualheading dualheading-plot RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
