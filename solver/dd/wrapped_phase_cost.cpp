// WrappedPhaseCost evaluation.
#include "dualheading/solver/dd/wrapped_phase_cost.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace dualheading::solver {

WrappedPhaseCost::WrappedPhaseCost(const DdSystem& system) {
  const int n = system.NumRows();
  dd_.resize(n);
  h_.resize(n, 3);
  for (int i = 0; i < n; ++i) {
    dd_(i) = system.rows[i].dd_cycles;
    h_.row(i) = system.rows[i].h_enu_cpm.transpose();
  }
  if (n == 0) return;
  const Eigen::LLT<Eigen::MatrixXd> llt(system.covariance_cycles2);
  const Eigen::MatrixXd l = llt.matrixL();
  whitening_ = l.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(n, n));
}

double WrappedPhaseCost::operator()(const Eigen::Vector3d& b_enu_m) const {
  Eigen::VectorXd r = dd_ - h_ * b_enu_m;
  for (int i = 0; i < r.size(); ++i) r(i) -= std::round(r(i));
  return (whitening_.triangularView<Eigen::Lower>() * r).squaredNorm();
}

Eigen::VectorXd WrappedPhaseCost::NearestIntegers(const Eigen::Vector3d& b_enu_m) const {
  return (dd_ - h_ * b_enu_m).array().round().matrix();
}

Eigen::Vector3d WrappedPhaseCost::Direction(double azimuth_rad, double elevation_rad) {
  const double ce = std::cos(elevation_rad);
  return {ce * std::sin(azimuth_rad), ce * std::cos(azimuth_rad), std::sin(elevation_rad)};
}

}  // namespace dualheading::solver
