# Builds heading_from_logs against an installed dualheading (CMAKE_PREFIX_PATH).
# C++20 comes from the dualheading targets; nothing to set here.
cmake_minimum_required(VERSION 3.22)
project(heading_from_logs LANGUAGES CXX)
find_package(dualheading 0.1 REQUIRED COMPONENTS solver)
add_executable(heading_from_logs main.cpp)
target_link_libraries(heading_from_logs PRIVATE dualheading::solver)
