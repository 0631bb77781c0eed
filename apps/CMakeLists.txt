# apps: the dualheading command line; parses arguments and calls the libraries.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
file(GLOB _app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(dualheading ${_app_sources})
target_compile_definitions(dualheading PRIVATE DUALHEADING_VERSION="${PROJECT_VERSION}")
target_link_libraries(dualheading PRIVATE dualheading::nav dualheading::solver dualheading::io
  CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS dualheading RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
