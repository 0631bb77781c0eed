// AllanDeviation: curve on the integrated angle, and ARW / bias instability
// read from it.
#include "dualheading/nav/sensors/allan_deviation.h"

#include <algorithm>
#include <cmath>

#include "dualheading/io/constants.h"

namespace dualheading::nav {

bool AllanDeviationOptions::IsValid(std::string* why) const {
  if (points_per_decade < 1) {
    *why = "points_per_decade must be >= 1";
    return false;
  }
  if (!(max_tau_fraction > 0.0 && max_tau_fraction <= 0.5)) {
    *why = "max_tau_fraction must be in (0, 0.5]";
    return false;
  }
  if (!(arw_slope_tolerance > 0.0)) {
    *why = "arw_slope_tolerance must be > 0";
    return false;
  }
  return true;
}

AllanDeviation::Curve AllanDeviation::Compute(const std::vector<double>& rates, double tau0_s,
                                              const Options& options) {
  Curve curve;
  std::string why;
  if (rates.size() < 3 || !(tau0_s > 0.0) || !options.IsValid(&why)) return curve;
  // Angle theta_k = tau0 * sum_{i<k} rate_i, k = 0..n; long double keeps the
  // second differences exact enough over hours of data.
  const std::size_t n = rates.size();
  std::vector<long double> theta(n + 1, 0.0L);
  for (std::size_t i = 0; i < n; ++i) theta[i + 1] = theta[i] + static_cast<long double>(rates[i]);
  const long max_m = std::max(1L, static_cast<long>(options.max_tau_fraction * n));
  const long m_limit = static_cast<long>((n + 1 - 1) / 2);  // need n+1 - 2m >= 1
  const double step = std::pow(10.0, 1.0 / options.points_per_decade);
  long last_m = 0;
  for (double mf = 1.0; mf <= static_cast<double>(std::min(max_m, m_limit)); mf *= step) {
    const long m = static_cast<long>(std::lround(mf));
    if (m == last_m) continue;
    last_m = m;
    const std::size_t um = static_cast<std::size_t>(m);
    const std::size_t terms = n + 1 - 2 * um;
    long double sum = 0.0L;
    for (std::size_t k = 0; k < terms; ++k) {
      const long double d = theta[k + 2 * um] - 2.0L * theta[k + um] + theta[k];
      sum += d * d;
    }
    // theta is in rate*samples: sigma^2 = sum (d*tau0)^2 / (2 tau^2 terms).
    const double tau = static_cast<double>(m) * tau0_s;
    const double avar = static_cast<double>(sum / (2.0L * m * m * static_cast<long double>(terms)));
    curve.tau_s.push_back(tau);
    curve.adev.push_back(std::sqrt(avar));
    curve.clusters.push_back(m);
  }
  return curve;
}

AllanDeviation::NoiseFit AllanDeviation::Fit(const Curve& curve, const Options& options) {
  NoiseFit fit;
  const std::size_t n = curve.tau_s.size();
  if (n < 3) {
    fit.message = "curve has fewer than 3 points";
    return fit;
  }
  const auto imin = static_cast<std::size_t>(
      std::min_element(curve.adev.begin(), curve.adev.end()) - curve.adev.begin());
  fit.bis = curve.adev[imin];
  fit.tau_at_minimum_s = curve.tau_s[imin];
  fit.bias_instability = FlickerCoefficient(fit.bis);
  fit.minimum_found = imin > 0 && imin + 1 < n;
  if (!fit.minimum_found)
    fit.message = imin == 0 ? "adev rises from the first tau: no white-noise region"
                            : "adev still falls at the longest tau: record too short for a "
                              "flat minimum (bias instability is an upper bound)";

  // ARW: mean of log(sigma sqrt(tau)) over points left of the minimum whose
  // local slope (central difference in log-log) is near -1/2.
  double sum_log = 0.0;
  for (std::size_t i = 0; i <= imin; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1;
    const std::size_t b = std::min(i + 1, n - 1);
    if (a == b) continue;
    const double slope =
        std::log(curve.adev[b] / curve.adev[a]) / std::log(curve.tau_s[b] / curve.tau_s[a]);
    if (std::abs(slope + 0.5) > options.arw_slope_tolerance) continue;
    sum_log += std::log(curve.adev[i] * std::sqrt(curve.tau_s[i]));
    ++fit.arw_points;
  }
  if (fit.arw_points > 0) {
    fit.arw_found = true;
    fit.arw = std::exp(sum_log / fit.arw_points);
  } else {
    fit.arw = curve.adev[0] * std::sqrt(curve.tau_s[0]);
    if (!fit.message.empty()) fit.message += "; ";
    fit.message += "no -1/2 slope region: ARW taken from the first point";
  }
  return fit;
}

}  // namespace dualheading::nav
