# nav: fusion of gyro, wheel odometry and GNSS heading.
dualheading_add_library(nav)
target_link_libraries(dualheading_nav PUBLIC dualheading::solver dualheading::io Eigen3::Eigen
  PRIVATE Ceres::ceres)
