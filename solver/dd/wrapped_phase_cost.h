// WrappedPhaseCost: the ambiguity-free cost of a baseline candidate,
//   c(b) = || W wrap(dd - H b) ||^2,  W = L^-1, Q = L L^T,
// with wrap() to [-0.5, 0.5) cycles. Its minima on the sphere |b| = L are the
// integer candidates; shared by every global search so they compare fairly.
#pragma once

#include <Eigen/Core>

#include "dualheading/solver/dd/dd_system.h"

namespace dualheading::solver {

class WrappedPhaseCost {
 public:
  explicit WrappedPhaseCost(const DdSystem& system);

  double operator()(const Eigen::Vector3d& b_enu_m) const;
  // The integer vector nearest to dd - H b.
  Eigen::VectorXd NearestIntegers(const Eigen::Vector3d& b_enu_m) const;
  // Unit vector in ENU of azimuth (clockwise from north) and elevation.
  static Eigen::Vector3d Direction(double azimuth_rad, double elevation_rad);

  int NumRows() const { return static_cast<int>(dd_.size()); }
  const Eigen::MatrixXd& whitening() const { return whitening_; }
  const Eigen::Matrix<double, Eigen::Dynamic, 3>& h() const { return h_; }
  const Eigen::VectorXd& dd() const { return dd_; }

 private:
  Eigen::VectorXd dd_;
  Eigen::Matrix<double, Eigen::Dynamic, 3> h_;
  Eigen::MatrixXd whitening_;  // lower triangular L^-1
};

}  // namespace dualheading::solver
