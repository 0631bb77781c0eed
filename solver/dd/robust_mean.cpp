// RobustMean::Of: median rejection, weighted mean, AR(1)-aware sigma.
#include "dualheading/solver/dd/robust_mean.h"

#include <algorithm>
#include <cmath>

namespace dualheading::solver {

namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return RobustMean::kNaN;
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

// Clamped to [0, 0.99]: a negative estimate from a short sample is noise and
// must not make N_eff > N.
double Lag1Correlation(const std::vector<double>& residuals) {
  if (residuals.size() < 3) return 0.0;
  double c0 = 0.0, c1 = 0.0;
  for (std::size_t i = 0; i < residuals.size(); ++i) {
    c0 += residuals[i] * residuals[i];
    if (i > 0) c1 += residuals[i] * residuals[i - 1];
  }
  if (!(c0 > 0.0)) return 0.0;
  return std::clamp(c1 / c0, 0.0, 0.99);
}

}  // namespace

RobustMean RobustMean::Of(const std::vector<double>& values, const std::vector<double>& sigmas,
                          double outlier_sigma_factor) {
  RobustMean r;
  if (values.empty() || values.size() != sigmas.size()) return r;
  const double median = Median(values);
  std::vector<double> deviations;
  for (double v : values) deviations.push_back(std::abs(v - median));
  // 1.4826 x the median absolute deviation: a normal sample's sigma.
  const double spread = 1.4826 * Median(std::move(deviations));
  std::vector<double> kept, kept_sigmas;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (std::abs(values[i] - median) > outlier_sigma_factor * std::max(spread, sigmas[i])) continue;
    kept.push_back(values[i]);
    kept_sigmas.push_back(sigmas[i]);
  }
  r.used = static_cast<int>(kept.size());
  r.outliers = static_cast<int>(values.size()) - r.used;
  double weight_sum = 0.0, weighted = 0.0;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const double w = 1.0 / (kept_sigmas[i] * kept_sigmas[i]);
    weight_sum += w;
    weighted += w * kept[i];
  }
  r.mean = weighted / weight_sum;
  std::vector<double> residuals;
  double squares = 0.0;
  for (double v : kept) {
    residuals.push_back(v - r.mean);
    squares += residuals.back() * residuals.back();
  }
  const double n = static_cast<double>(kept.size());
  const double deviation = kept.size() > 1 ? std::sqrt(squares / (n - 1.0)) : 0.0;
  r.scatter = std::max(deviation, Median(kept_sigmas));
  r.lag1_correlation = Lag1Correlation(residuals);
  r.effective_samples = std::max(1.0, n * (1.0 - r.lag1_correlation) / (1.0 + r.lag1_correlation));
  r.sigma = r.scatter / std::sqrt(r.effective_samples);
  return r;
}

}  // namespace dualheading::solver
