// VarianceFactorEstimator: the a-posteriori variance factor sigma0^2 =
// SSR / dof of the double-difference phase model, accumulated over validated
// fixes. The DD covariance is built from a nominal zenith phase sigma (3 mm by
// default); real receivers on a short baseline are often several times
// better, so the formal heading sigma would overstate the error (4.2x for GPS
// L1 on the bundled Septentrio pair). Scaling the reported covariance by the
// measured factor brings sigma near the error without the user tuning
// --phase-sigma-m.
//
// Time-correlated errors (multipath with a correlation time of tens of
// seconds, or the nearly constant multipath of a static pair) make
// consecutive epochs' SSR alike: the window then holds far fewer independent
// degrees of freedom than it counts, and the point estimate SSR / dof can be
// far too small by chance or because a slow error hides in it. The factor
// applied is therefore an upper confidence bound: the lag-1 autocorrelation
// rho of the per-epoch SSR / dof (an AR(1) model of that series) gives the
// effective dof, dof * (1 - rho) / (1 + rho), and the factor is SSR /
// chi^2_q(dof_eff) * dof_eff / dof (q = confidence_quantile). White noise
// keeps rho near 0 and the bound near the point estimate (a 1 mm receiver
// gets its sigma); slow multipath shrinks dof_eff and keeps sigma up. The
// bound never exceeds 1 while the estimate is below 1: weak evidence of a
// quiet receiver leaves the nominal model, it does not inflate it.
#pragma once

#include "dualheading/solver/heading/heading_fix.h"

namespace dualheading::solver {

class VarianceFactorEstimator {
 public:
  struct Options {
    bool enabled = true;
    // Exponential forgetting: old epochs weigh exp(-1) after this many
    // fixes: several multipath correlation times (20-40 s at 1 Hz), so that
    // the window holds more than one excursion of each satellite.
    double memory_epochs = 200.0;
    // Accumulated degrees of freedom before the factor is applied; until
    // then it is 1 (one epoch of 5-10 DDs gives a factor good to only
    // ~50%).
    double min_dof = 30.0;
    // Lower-tail probability of the chi^2 bound on the effective dof (0.1:
    // the factor is exceeded by the true one in 10% of windows); 0.5 gives
    // the point estimate.
    double confidence_quantile = 0.1;
    // Floor of the effective dof in that bound (a few epochs cannot tell
    // their correlation: the bound is then at most ~2x the estimate).
    double min_effective_dof = 10.0;
    // Bounds on sigma0^2: sigma shrinks at most ~3.2x (a 1 mm receiver under
    // the default 3 mm model needs 3x); the upper bound keeps one bad stretch
    // from making sigma absurd.
    double min_factor = 0.1;
    double max_factor = 25.0;
    // A fix of m rows is floored at max(min_factor, this / m) instead: an
    // error that the fit absorbs (a share of ~2 / m of a satellite's error at
    // m rows) cannot show in the residuals, and with few rows that share is
    // large (on the bundled pair Galileo E1 alone, 5 rows, has a 0.27 deg bias
    // over 5 minutes with an SSR / dof of 0.07). 1.25: 0.25 at 5 rows, the
    // plain floor from 13 rows on.
    double min_factor_rows = 1.25;

    bool IsValid(std::string* error) const;
  };

  VarianceFactorEstimator() : VarianceFactorEstimator(Options()) {}
  explicit VarianceFactorEstimator(const Options& options) : options_(options) {}

  // A validated fix's chi^2 and its degrees of freedom (rows minus
  // estimated parameters); fixes with dof <= 0 carry no information.
  void Add(double ssr, int dof);
  // sigma0^2 to multiply the formal covariance with (1 while too little is known).
  double factor() const;
  // SSR / dof of the window (no confidence bound, no clamps).
  double point_estimate() const;
  // Lag-1 autocorrelation of the per-epoch SSR / dof in [0, 0.999].
  double autocorrelation() const;
  // dof of the window corrected for that autocorrelation.
  double effective_dof() const;
  double accumulated_dof() const { return dof_sum_; }
  // Adds a fixed `fix` (dof from its rows and `estimated_parameters`), then
  // scales its covariance (and Cramer-Rao sigmas, by the square root) by the
  // current factor, floored for its row count (min_factor_rows). Float fixes
  // are scaled but not added: their integers are not trusted. Returns the
  // factor applied (1 when nothing was scaled).
  double AddAndScale(HeadingFix* fix, int estimated_parameters);

 private:
  Options options_;
  double ssr_sum_ = 0.0;
  double dof_sum_ = 0.0;
  // Forgetting-weighted moments of s = SSR / dof per epoch and of s_k s_k-1.
  double weight_ = 0.0, s_sum_ = 0.0, s2_sum_ = 0.0;
  double pair_weight_ = 0.0, pair_sum_ = 0.0;
  double last_s_ = -1.0;
};

}  // namespace dualheading::solver
