// RobustMean: the mean of a time series of per-epoch estimates (a baseline
// length, a mounting angle) with a sigma that stays honest when the epochs
// are neither independent nor all right:
//   1. outliers: |x_i - median| > outlier_sigma_factor * max(robust spread,
//      sigma_i) are set aside (a wrong integer set, a turn in a straight run);
//   2. mean = inverse-variance weighted mean of the rest;
//   3. sigma of the mean = scatter / sqrt(N_eff), the scatter the epochs'
//      sample deviation (at least their median formal sigma) and
//      N_eff = N (1 - rho) / (1 + rho), rho the lag-1 autocorrelation of the
//      residuals (an AR(1) model): multipath and geometry change over tens of
//      seconds, so 300 epochs at 1 Hz are not 300 independent measurements.
#pragma once

#include <limits>
#include <vector>

namespace dualheading::solver {

struct RobustMean {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double mean = kNaN;
  double sigma = kNaN;             // of the mean
  double scatter = kNaN;           // of one epoch
  double lag1_correlation = 0.0;   // rho, clamped to [0, 0.99]
  double effective_samples = 0.0;  // N_eff
  int used = 0;                    // samples after the rejection
  int outliers = 0;

  // `values` in time order with their formal sigmas (> 0, same size).
  static RobustMean Of(const std::vector<double>& values, const std::vector<double>& sigmas,
                       double outlier_sigma_factor);
};

}  // namespace dualheading::solver
