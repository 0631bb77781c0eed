# A stranger's project: finds the installed dualheading and links the solver.
# It sets no C++ standard: the dualheading targets carry cxx_std_20.
cmake_minimum_required(VERSION 3.22)
project(dualheading_consumer LANGUAGES CXX)
find_package(dualheading REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE dualheading::solver)
