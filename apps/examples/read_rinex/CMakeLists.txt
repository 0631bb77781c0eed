# read_rinex needs only the io component: no Ceres, NLopt or OpenMP.
cmake_minimum_required(VERSION 3.22)
project(read_rinex LANGUAGES CXX)
find_package(dualheading 0.1 REQUIRED COMPONENTS io)
add_executable(read_rinex main.cpp)
target_link_libraries(read_rinex PRIVATE dualheading::io)
