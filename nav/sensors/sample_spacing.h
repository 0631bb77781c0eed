// MedianSpacing_s: the sample period of a time-stamped log, the median of the
// spacings of consecutive stamps, which gaps, dropouts and jitter do not move.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "dualheading/io/csv/imu_csv.h"

namespace dualheading::nav {

// Median of time_s(samples[i]) - time_s(samples[i - 1]) [s]; 0 with fewer
// than 2 samples.
template <class Samples, class TimeOf>
double MedianSpacing_s(const Samples& samples, TimeOf time_s) {
  if (samples.size() < 2) return 0.0;
  std::vector<double> d(samples.size() - 1);
  for (std::size_t i = 1; i < samples.size(); ++i)
    d[i - 1] = time_s(samples[i]) - time_s(samples[i - 1]);
  const auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  return *mid;
}

inline double MedianSpacing_s(const std::vector<double>& times_s) {
  return MedianSpacing_s(times_s, [](double t) { return t; });
}

inline double MedianSpacing_s(const std::vector<io::ImuSample>& imu) {
  return MedianSpacing_s(imu, [](const io::ImuSample& s) { return s.time_s; });
}

}  // namespace dualheading::nav
