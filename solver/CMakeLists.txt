# solver: GNSS computation from ephemeris to a validated heading: gnss/ (ephemeris,
# SPP, atmosphere, geodesy, epoch pairing), dd/ (double differences and their
# statistics), heading/ (search, refinement, validation, tracking, pipeline).
# The simulator in sim/ is a target of its own (dualheading::sim).
dualheading_add_library(solver EXCLUDE_DIRS sim)
target_link_libraries(dualheading_solver PUBLIC dualheading::io Eigen3::Eigen
  PRIVATE Ceres::ceres ${NLOPT_LIBRARIES} GeographicLib::GeographicLib OpenMP::OpenMP_CXX)
add_subdirectory(sim)
