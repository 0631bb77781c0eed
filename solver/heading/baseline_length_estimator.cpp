// BaselineLengthEstimator: length-free fixes per epoch, robust statistics over them.
#include "dualheading/solver/heading/baseline_length_estimator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dualheading/solver/dd/robust_mean.h"
#include "dualheading/solver/heading/free_length_fit.h"

namespace dualheading::solver {

bool BaselineLengthEstimator::Options::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  std::string why;
  if (lambda.constrain_length) return fail("lambda.constrain_length must be false");
  if (!lambda.IsValid(&why)) return fail("lambda: " + why);
  if (!validation.IsValid(&why)) return fail("validation: " + why);
  if (!(outlier_sigma_factor >= 1.0 && outlier_sigma_factor <= 100.0))
    return fail("outlier_sigma_factor must lie in [1, 100]");
  if (min_epochs < 1) return fail("min_epochs must be >= 1");
  if (!(max_sigma_m > 0.0 && std::isfinite(max_sigma_m))) return fail("max_sigma_m must be > 0");
  return true;
}

std::string BaselineLengthEstimator::Result::Brief() const {
  char text[200];
  std::snprintf(text, sizeof text, "%.4f +- %.4f m from %d of %d epochs (%d outliers)", length_m,
                sigma_m, epochs_used, epochs_seen, outliers);
  return text;
}

BaselineLengthEstimator::BaselineLengthEstimator() : BaselineLengthEstimator(Options{}) {}
BaselineLengthEstimator::BaselineLengthEstimator(const Options& options) : options_(options) {}

bool BaselineLengthEstimator::Add(const DdSystem& system) {
  ++epochs_seen_;
  if (system.rows.size() < 4) return false;
  const LambdaHeading::Result lambda = LambdaHeading::Solve(system, options_.lambda);
  if (!lambda.fixed) return false;
  const FreeLengthFit fit = FreeLengthFit::Compute(system, lambda.integers);
  if (!AmbiguityValidation::FreeLengthMeaningful(fit, options_.validation)) return false;
  samples_.push_back({fit.length_m, fit.sigma_m});
  return true;
}

void BaselineLengthEstimator::AddSample(double length_m, double sigma_m) {
  ++epochs_seen_;
  if (std::isfinite(length_m) && std::isfinite(sigma_m) && sigma_m > 0.0)
    samples_.push_back({length_m, sigma_m});
}

BaselineLengthEstimator::Result BaselineLengthEstimator::Estimate() const {
  return FromSamples(samples_, options_, epochs_seen_);
}

BaselineLengthEstimator::Result BaselineLengthEstimator::FromSamples(
    const std::vector<Sample>& samples, const Options& options, int epochs_seen) {
  Result r;
  r.epochs_seen = std::max(epochs_seen, static_cast<int>(samples.size()));
  r.epochs_fixed = static_cast<int>(samples.size());
  if (samples.empty()) {
    r.message = "no epoch of " + std::to_string(r.epochs_seen) +
                " had a length-free fix (float + LAMBDA ratio test and chi^2 of the fit)";
    return r;
  }
  std::vector<double> lengths, sigmas;
  for (const auto& s : samples) {
    lengths.push_back(s.length_m);
    sigmas.push_back(s.sigma_m);
  }
  const RobustMean mean = RobustMean::Of(lengths, sigmas, options.outlier_sigma_factor);
  r.epochs_used = mean.used;
  r.outliers = mean.outliers;
  r.length_m = mean.mean;
  r.sigma_m = mean.sigma;
  r.spread_m = mean.scatter;
  r.lag1_correlation = mean.lag1_correlation;
  r.effective_epochs = mean.effective_samples;
  if (r.epochs_used < options.min_epochs) {
    r.message = "only " + std::to_string(r.epochs_used) + " of " + std::to_string(r.epochs_seen) +
                " epochs had a length-free fix, " + std::to_string(options.min_epochs) + " needed";
    return r;
  }
  if (r.sigma_m > options.max_sigma_m) {
    char text[160];
    std::snprintf(text, sizeof text, "the length-free fixes scatter too much (%.4f m, limit %g m)",
                  r.sigma_m, options.max_sigma_m);
    r.message = text;
    return r;
  }
  r.ok = true;
  r.message = r.Brief();
  return r;
}

}  // namespace dualheading::solver
