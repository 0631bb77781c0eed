// UnwrapHeadingSeries and UnwrapAngles.
#include "dualheading/io/heading_unwrap.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dualheading/io/angles.h"
#include "dualheading/io/constants.h"

namespace dualheading::io {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Whole turns so that the median of the finite values lies in [0, 360).
void CenterMedian(std::vector<double>* values) {
  std::vector<double> finite;
  for (double v : *values)
    if (std::isfinite(v)) finite.push_back(v);
  if (finite.empty()) return;
  std::nth_element(finite.begin(), finite.begin() + finite.size() / 2, finite.end());
  const double shift = 360.0 * std::floor(finite[finite.size() / 2] / 360.0);
  for (double& v : *values) v -= shift;
}

std::vector<double> ContinuityUnwrap(const std::vector<double>& angles_deg) {
  std::vector<double> out(angles_deg.size(), kNaN);
  double prev = kNaN;
  for (std::size_t i = 0; i < angles_deg.size(); ++i) {
    const double h = angles_deg[i];
    if (!std::isfinite(h)) continue;
    out[i] = std::isfinite(prev) ? prev + Wrap180_deg(h - prev) : h;
    prev = out[i];
  }
  return out;
}

}  // namespace

std::vector<double> UnwrapAngles(const std::vector<double>& angles_deg) {
  std::vector<double> out = ContinuityUnwrap(angles_deg);
  CenterMedian(&out);
  return out;
}

std::vector<double> UnwrapHeadingSeries(const std::vector<HeadingRecord>& records) {
  const std::size_t n = records.size();
  std::vector<double> fixed_only(n, kNaN), solved(n, kNaN);
  for (std::size_t i = 0; i < n; ++i) {
    if (records[i].status == HeadingStatus::kNone) continue;
    solved[i] = records[i].heading_deg;
    if (records[i].status == HeadingStatus::kFixed) fixed_only[i] = records[i].heading_deg;
  }
  std::vector<double> out = ContinuityUnwrap(fixed_only);
  // The unwrapped fixed heading in force at each epoch: the last before it,
  // else the first after it.
  std::vector<double> reference(n, kNaN);
  double last = kNaN;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isfinite(out[i])) last = out[i];
    reference[i] = last;
  }
  double next = kNaN;
  for (std::size_t i = n; i-- > 0;) {
    if (std::isfinite(out[i])) next = out[i];
    if (!std::isfinite(reference[i])) reference[i] = next;
  }
  double sin_sum = 0.0, cos_sum = 0.0;
  for (double h : solved)
    if (std::isfinite(h)) {
      sin_sum += std::sin(h * kDegToRad);
      cos_sum += std::cos(h * kDegToRad);
    }
  const double mean_deg = std::atan2(sin_sum, cos_sum) * kRadToDeg;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isfinite(out[i]) || !std::isfinite(solved[i])) continue;
    const double ref = std::isfinite(reference[i]) ? reference[i] : mean_deg;
    out[i] = ref + Wrap180_deg(solved[i] - ref);
  }
  CenterMedian(&out);
  return out;
}

}  // namespace dualheading::io
