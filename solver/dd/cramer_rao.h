// CramerRao: the single-epoch Cramer-Rao bound of heading and pitch from one
// DD system with known integers and known baseline length, plus the
// heading/pitch <-> baseline conversions every part of the solver shares.
//   b = L (cos p sin y, cos p cos y, sin p),  J = H db/d(y, p),
//   C = (J^T Q^-1 J)^-1.
// A fixed solution's heading error should sit at this bound.
#pragma once

#include <Eigen/Core>

#include "dualheading/solver/dd/dd_system.h"

namespace dualheading::solver {

class CramerRao {
 public:
  struct Result {
    bool valid = false;              // false if the Fisher matrix is singular
    double sigma_heading_deg = 0.0;  // sqrt of the bound's diagonal
    double sigma_pitch_deg = 0.0;
    Eigen::Matrix2d covariance_deg2 = Eigen::Matrix2d::Zero();  // (heading, pitch)
  };

  static Result Compute(const DdSystem& system, const Eigen::Vector3d& b_enu_m);

  // Heading in [0, 360) clockwise from north and pitch (up positive) of b.
  static double HeadingDeg(const Eigen::Vector3d& b_enu_m);
  static double PitchDeg(const Eigen::Vector3d& b_enu_m);
  // d(heading, pitch)/db in rad per metre; independent of how b is scaled
  // along itself, so it also maps a unit-vector covariance.
  static Eigen::Matrix<double, 2, 3> HeadingPitchJacobian(const Eigen::Vector3d& b_enu_m);
};

}  // namespace dualheading::solver
