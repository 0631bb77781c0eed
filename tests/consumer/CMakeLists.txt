# A stranger's project: finds the installed dualheading and links the solver.
cmake_minimum_required(VERSION 3.22)
project(dualheading_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(dualheading REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE dualheading::solver)
