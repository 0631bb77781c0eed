# sim: the GNSS simulator (trajectories, scenarios, observations of both
# receivers, simulated double differences). Not part of what a navigation
# program links: `simulate`, the tests and the benchmarks use it.
dualheading_add_library(sim)
target_link_libraries(dualheading_sim PUBLIC dualheading::solver dualheading::io Eigen3::Eigen)
