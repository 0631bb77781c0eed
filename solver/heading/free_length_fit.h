// FreeLengthFit: one epoch's baseline from its DD rows with their integers
// held and the length left free (plain least squares, no sphere), with the
// sigma of that length. It is the length test of every fix: the sphere
// search forces |b| = --baseline-length, and a wrong length (0.35 m for a
// true 0.33 m) bends it onto a consistent but wrong heading that passes the
// ratio and chi^2 tests; the free fit of the same integers shows the length
// the data want (AmbiguityValidation's length test).
#pragma once

#include <Eigen/Core>
#include <limits>

#include "dualheading/solver/dd/dd_system.h"

namespace dualheading::solver {

struct FreeLengthFit {
  bool ok = false;  // false: fewer than 4 rows with integers, singular geometry
  Eigen::Vector3d b_enu_m = Eigen::Vector3d::Zero();
  double length_m = std::numeric_limits<double>::quiet_NaN();  // |b|
  double sigma_m = std::numeric_limits<double>::quiet_NaN();   // of |b|, nominal noise model
  double ssr = std::numeric_limits<double>::quiet_NaN();       // whitened, dof = rows - 3
  int rows = 0;

  // Rows of `system` whose entry in `integers` is finite (NaN = no integer).
  static FreeLengthFit Compute(const DdSystem& system, const Eigen::VectorXd& integers);
  // From the whitened normal equations of `rows` rows: normal = H^T Q^-1 H,
  // g = H^T Q^-1 y, c = y^T Q^-1 y (y = dd - N).
  static FreeLengthFit FromNormal(const Eigen::Matrix3d& normal, const Eigen::Vector3d& g, double c,
                                  int rows);
};

}  // namespace dualheading::solver
