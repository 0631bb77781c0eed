// Interpolate: linear interpolation of a sampled series, held constant beyond
// its ends (cumulative gyro angles and wheel distances between sample times).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace dualheading::nav {

// v at x from samples (t[i], v[i]), t sorted ascending and non-empty, the
// same size as v. Outside [t.front(), t.back()] the end value is held: a
// cumulative quantity does not change where nothing was measured.
inline double Interpolate(const std::vector<double>& t, const std::vector<double>& v, double x) {
  if (x <= t.front()) return v.front();
  if (x >= t.back()) return v.back();
  const auto it = std::upper_bound(t.begin(), t.end(), x);
  const std::size_t i = static_cast<std::size_t>(it - t.begin());
  const double a = (x - t[i - 1]) / (t[i] - t[i - 1]);
  return v[i - 1] + a * (v[i] - v[i - 1]);
}

}  // namespace dualheading::nav
