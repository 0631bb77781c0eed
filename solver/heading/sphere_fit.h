// SphereFit: the minimum of a quadratic cost over the sphere |b| = L in
// closed form, the fit of one epoch with its integers held:
//   min_{|b| = L}  b^T A b - 2 g^T b + c,   A = H^T Q^-1 H, g = H^T Q^-1 y,
// c = y^T Q^-1 y (y = dd - N). The global minimum solves (A - mu I) b = g with
// mu < lambda_min(A) (the trust-region boundary case; secular equation
// |b(mu)| = L by bisection in A's eigenbasis). Microseconds, no Ceres
// problem: what a search over many integer vectors and epochs needs
// (MultiEpochResolver).
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace dualheading::solver {

struct SphereFit {
  bool ok = false;
  Eigen::Vector3d b = Eigen::Vector3d::Zero();  // the minimiser, |b| = L
  double ssr = 0.0;                             // the cost there (>= 0)

  // `eigen` is the decomposition of A (reused for many g of one epoch).
  static SphereFit Minimize(const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>& eigen,
                            const Eigen::Vector3d& g, double c, double length_m);
};

}  // namespace dualheading::solver
