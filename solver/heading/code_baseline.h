// CodeBaseline: the baseline from the DD pseudoranges alone (model
// rho_i = lambda_i h_i . b, no ambiguity) by weighted least squares, with its
// covariance and fit. The float solution of LambdaHeading starts from it, and
// GridSearch uses it to leave out the part of the sphere the code rules out.
#pragma once

#include <Eigen/Core>
#include <string>

#include "dualheading/solver/dd/dd_system.h"

namespace dualheading::solver {

class CodeBaseline {
 public:
  struct Result {
    bool ok = false;
    Eigen::Vector3d b_enu_m = Eigen::Vector3d::Zero();
    // (G^T Qc^-1 G)^-1 and G^T Qc^-1 G (G: rows lambda_i h_i^T) [m^2], [1/m^2].
    Eigen::Matrix3d covariance_m2 = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d information_per_m2 = Eigen::Matrix3d::Zero();
    // G^T Qc^-1 rho: the code's right-hand side of any joint normal equations.
    Eigen::Vector3d rhs_per_m = Eigen::Vector3d::Zero();
    int num_rows = 0;     // rows with a finite dd_code_m
    double ssr = 0.0;     // whitened code residuals at b, chi^2 with num_rows - 3 dof
    std::string message;  // why not ok
  };

  static Result Compute(const DdSystem& system);

  // Inverse of a symmetric positive definite matrix, or false if it is not
  // (numerically) positive definite.
  static bool InvertSpd(const Eigen::MatrixXd& m, Eigen::MatrixXd* inverse);
};

}  // namespace dualheading::solver
