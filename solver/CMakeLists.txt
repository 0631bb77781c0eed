# solver: GNSS computation from ephemeris to a validated heading.
dualheading_add_library(solver)
target_link_libraries(dualheading_solver PUBLIC dualheading::io Eigen3::Eigen
  PRIVATE Ceres::ceres ${NLOPT_LIBRARIES} GeographicLib::GeographicLib OpenMP::OpenMP_CXX)
