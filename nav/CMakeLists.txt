# nav: fusion of gyro, wheel odometry and GNSS heading: sensors/ (IMU and wheel
# models and calibration, Allan deviation), fusion/ (gyro-aided heading, the
# factor-chain smoother, SMC comparator, error budget). The simulated paper
# experiment in experiment/ is a target of its own (it needs dualheading::sim).
dualheading_add_library(nav EXCLUDE_DIRS experiment)
target_link_libraries(dualheading_nav PUBLIC dualheading::solver dualheading::io Eigen3::Eigen
  PRIVATE Ceres::ceres)
add_subdirectory(experiment)
