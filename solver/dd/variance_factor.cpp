// VarianceFactorEstimator: running SSR / dof with exponential forgetting and
// an AR(1)-corrected chi^2 upper bound.
#include "dualheading/solver/dd/variance_factor.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace dualheading::solver {
namespace {

// Lower-tail quantile of chi^2 with k (real) degrees of freedom, Wilson-
// Hilferty; z is the standard normal quantile of the same probability.
double Chi2QuantileWilsonHilferty(double k, double z) {
  const double a = 2.0 / (9.0 * k);
  const double c = 1.0 - a + z * std::sqrt(a);
  return c > 0.0 ? k * c * c * c : 0.0;
}

// Standard normal quantile (Acklam's rational approximation, |error| < 1.2e-9).
double NormalQuantile(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double lo = 0.02425;
  if (p < lo) {
    const double q = std::sqrt(-2.0 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  if (p > 1.0 - lo) return -NormalQuantile(1.0 - p);
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

}  // namespace

bool VarianceFactorEstimator::Options::IsValid(std::string* error) const {
  auto fail = [&](const char* msg) {
    if (error) *error = msg;
    return false;
  };
  if (!(memory_epochs > 0.0 && memory_epochs <= 1e6))
    return fail("memory_epochs must be in (0, 1e6]");
  if (!(min_dof >= 0.0 && min_dof <= 1e6)) return fail("min_dof must be in [0, 1e6]");
  if (!(confidence_quantile > 0.0 && confidence_quantile <= 0.5))
    return fail("confidence_quantile must be in (0, 0.5]");
  if (!(min_effective_dof >= 1.0 && min_effective_dof <= 1e6))
    return fail("min_effective_dof must be in [1, 1e6]");
  if (!(min_factor > 0.0 && min_factor <= max_factor))
    return fail("min_factor must be > 0 and <= max_factor");
  if (!(max_factor >= 1.0 && max_factor <= 1e4)) return fail("max_factor must be in [1, 1e4]");
  if (!(min_factor_rows >= 0.0 && min_factor_rows <= 100.0))
    return fail("min_factor_rows must be in [0, 100]");
  return true;
}

void VarianceFactorEstimator::Add(double ssr, int dof) {
  if (dof <= 0 || !std::isfinite(ssr) || ssr < 0.0) return;
  const double keep = options_.memory_epochs > 0 ? std::exp(-1.0 / options_.memory_epochs) : 0.0;
  ssr_sum_ = keep * ssr_sum_ + ssr;
  dof_sum_ = keep * dof_sum_ + dof;
  const double s = ssr / dof;
  weight_ = keep * weight_ + 1.0;
  s_sum_ = keep * s_sum_ + s;
  s2_sum_ = keep * s2_sum_ + s * s;
  pair_weight_ *= keep;
  pair_sum_ *= keep;
  if (last_s_ >= 0.0) {
    pair_weight_ += 1.0;
    pair_sum_ += s * last_s_;
  }
  last_s_ = s;
}

double VarianceFactorEstimator::point_estimate() const {
  return dof_sum_ > 0.0 ? ssr_sum_ / dof_sum_ : 1.0;
}

double VarianceFactorEstimator::autocorrelation() const {
  if (pair_weight_ < 2.0 || weight_ < 2.0) return 0.0;
  const double mean = s_sum_ / weight_;
  const double var = s2_sum_ / weight_ - mean * mean;
  if (!(var > 1e-12 * mean * mean)) return 0.0;
  return std::clamp((pair_sum_ / pair_weight_ - mean * mean) / var, 0.0, 0.999);
}

double VarianceFactorEstimator::effective_dof() const {
  const double rho = autocorrelation();
  return dof_sum_ * (1.0 - rho) / (1.0 + rho);
}

double VarianceFactorEstimator::factor() const {
  if (!options_.enabled || dof_sum_ < options_.min_dof) return 1.0;
  if (options_.confidence_quantile >= 0.5)
    return std::clamp(point_estimate(), options_.min_factor, options_.max_factor);
  const double k = std::max(options_.min_effective_dof, effective_dof());
  const double q = Chi2QuantileWilsonHilferty(k, NormalQuantile(options_.confidence_quantile));
  const double point = point_estimate();
  double bound = q > 0.0 ? point * k / q : options_.max_factor;
  if (point < 1.0) bound = std::min(bound, 1.0);
  return std::clamp(bound, options_.min_factor, options_.max_factor);
}

double VarianceFactorEstimator::AddAndScale(HeadingFix* fix, int estimated_parameters) {
  if (!options_.enabled) return 1.0;
  if (fix->status == FixStatus::kFixed) Add(fix->ssr, fix->num_rows - estimated_parameters);
  if (fix->status == FixStatus::kNone) return 1.0;
  double f = factor();
  if (f < 1.0 && fix->num_rows > 0)
    f = std::min(1.0, std::max(f, options_.min_factor_rows / fix->num_rows));
  // The bound depends on the same noise model, so it moves with the factor.
  fix->covariance_deg2 *= f;
  fix->crb_heading_deg *= std::sqrt(f);
  fix->crb_pitch_deg *= std::sqrt(f);
  return f;
}

}  // namespace dualheading::solver
