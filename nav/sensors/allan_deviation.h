// AllanDeviation: overlapping Allan deviation of a rate series (IEEE Std
// 952-1997, eq. C.11 on the integrated angle) and reading gyro noise terms
// from the curve: angle random walk from the -1/2 slope and the bias
// instability from the flat minimum.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "dualheading/io/constants.h"

namespace dualheading::nav {

// The flicker-noise coefficient B of a bias whose Allan deviation bottoms out
// at `allan_minimum` (the "bias instability" of a data sheet, Table I):
// B = sigma_min / sqrt(2 ln2 / pi) = sigma_min / 0.664, in the same units.
inline double FlickerCoefficient(double allan_minimum) {
  return allan_minimum / std::sqrt(2.0 * std::log(2.0) / io::kPi);
}

struct AllanDeviationOptions {
  // Cluster sizes m are log-spaced with about this many per decade of tau.
  int points_per_decade = 10;
  // Largest tau as a fraction of the record length T; beyond T/10 the
  // estimate has fewer than ~10 independent clusters and scatters a lot.
  double max_tau_fraction = 0.1;
  // A curve point belongs to the angle-random-walk region when the local
  // log-log slope lies within this distance of -1/2.
  double arw_slope_tolerance = 0.15;
  bool IsValid(std::string* why) const;
};

class AllanDeviation {
 public:
  // Options live outside the class so they can be a default argument (GCC
  // rejects in-class default member initialisers of a nested type there).
  using Options = AllanDeviationOptions;

  struct Curve {
    std::vector<double> tau_s;   // averaging time m * tau0 [s]
    std::vector<double> adev;    // Allan deviation, in the units of the rates
    std::vector<long> clusters;  // cluster size m of each point
  };

  // Noise terms read from a curve. With rates in deg/s: arw in deg/s*sqrt(s)
  // = deg/s/sqrt(Hz) (multiply by 1000 for mdps/sqrt(Hz)), bis in deg/s
  // (multiply by 3600 for deg/h).
  struct NoiseFit {
    bool arw_found = false;  // points on a -1/2 slope were found
    int arw_points = 0;      // how many curve points the ARW fit used
    // N = sigma(1 s) of the fitted sigma = N / sqrt(tau) line; if no point
    // lies on the -1/2 slope, sigma at the smallest tau times sqrt(tau).
    double arw = 0.0;
    // A flat minimum exists: the smallest adev is not at the curve's ends.
    bool minimum_found = false;
    double tau_at_minimum_s = 0.0;
    double bis = 0.0;  // the Allan minimum sigma_min ("bias instability" of Table I)
    // B = sigma_min / sqrt(2 ln2 / pi) = sigma_min / 0.664, the flicker-noise
    // coefficient the error budget (nav::ErrorBudget) uses.
    double bias_instability = 0.0;
    std::string message;  // what could not be read, empty when both were
  };

  // Overlapping Allan deviation of `rates` sampled every `tau0_s`. Returns an
  // empty curve when there are fewer than 3 samples or tau0_s <= 0.
  static Curve Compute(const std::vector<double>& rates, double tau0_s,
                       const Options& options = Options());
  static NoiseFit Fit(const Curve& curve, const Options& options = Options());
};

}  // namespace dualheading::nav
