# nav_experiment: the paper's simulated city-loop experiment (GaoSmoother and
# SmcNavigator on a simulated drive), used by the tests and benchmarks.
dualheading_add_library(nav_experiment)
target_link_libraries(dualheading_nav_experiment PUBLIC dualheading::nav dualheading::sim
  dualheading::solver dualheading::io)
