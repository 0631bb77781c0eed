// VarianceFactorEstimator: the a-posteriori variance factor sigma0^2 =
// SSR / dof of the double-difference phase model, accumulated over validated
// fixes. The DD covariance is built from a nominal zenith phase sigma (3 mm by
// default); real receivers on a short baseline are often several times
// better, so the formal heading sigma would overstate the error (4.2x for GPS
// L1 on the bundled Septentrio pair). Scaling the reported covariance by the
// measured factor (bounded, see min_factor) brings sigma near the error
// without the user tuning --phase-sigma-m.
#pragma once

#include "dualheading/solver/heading/heading_fix.h"

namespace dualheading::solver {

class VarianceFactorEstimator {
 public:
  struct Options {
    bool enabled = true;
    // Exponential forgetting: old epochs weigh exp(-1) after this many
    // fixes, so the factor follows slowly changing multipath.
    double memory_epochs = 100.0;
    // Accumulated degrees of freedom before the factor is applied; until
    // then it is 1 (one epoch of 5-10 DDs gives a factor good to only
    // ~50%).
    double min_dof = 30.0;
    // Bounds on sigma0^2. The residuals of one epoch show white noise only:
    // multipath that changes slowly (a static antenna pair) biases every
    // epoch's heading alike and is invisible to SSR / dof, so the factor may
    // shrink sigma by at most 2x (on the bundled pair, Galileo E1 alone has a
    // 0.27 deg bias over 5 minutes with an SSR / dof of 0.07). The upper
    // bound keeps one bad stretch from making sigma absurd.
    double min_factor = 0.25;
    double max_factor = 25.0;
  };

  VarianceFactorEstimator() : VarianceFactorEstimator(Options()) {}
  explicit VarianceFactorEstimator(const Options& options) : options_(options) {}

  // A validated fix's chi^2 and its degrees of freedom (rows minus
  // estimated parameters); fixes with dof <= 0 carry no information.
  void Add(double ssr, int dof);
  // sigma0^2 to multiply the formal covariance with (1 while too little is known).
  double factor() const;
  double accumulated_dof() const { return dof_sum_; }
  // Adds a fixed `fix` (dof from its rows and `estimated_parameters`), then
  // scales its covariance (and Cramer-Rao sigmas, by the square root) by the
  // current factor. Float fixes are scaled but not added: their integers are
  // not trusted.
  void AddAndScale(HeadingFix* fix, int estimated_parameters);

 private:
  Options options_;
  double ssr_sum_ = 0.0;
  double dof_sum_ = 0.0;
};

}  // namespace dualheading::solver
