// ImuArray: resample every stream onto the common time base with a forward
// cursor per sensor (output times increase), then average.
#include "dualheading/nav/sensors/imu_array.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "dualheading/nav/sensors/sample_spacing.h"

namespace dualheading::nav {
namespace {

// Time stamps closer than this are the same instant (rate grids computed as
// t0 + k / rate differ from logged stamps by rounding only).
constexpr double kSameTime_s = 1e-9;

}  // namespace

bool ImuArrayOptions::IsValid(std::string* why) const {
  const auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(output_rate_hz >= 0.0) || !std::isfinite(output_rate_hz))
    return fail("output_rate_hz must be >= 0 and finite");
  if (!(max_gap_s >= 0.0) || !std::isfinite(max_gap_s)) return fail("max_gap_s must be >= 0");
  if (!(tolerance_s >= 0.0) || !std::isfinite(tolerance_s)) return fail("tolerance_s must be >= 0");
  if (min_sensors < 1) return fail("min_sensors must be >= 1");
  return true;
}

std::string ImuArray::Summary::BriefReport() const {
  std::size_t missing = 0;
  for (const auto& s : per_sensor) missing += s.missing;
  char b[320];
  std::snprintf(b, sizeof b,
                "ImuArray: %d sensors, %zu output samples of %zu times (%zu dropped, %zu with "
                "every sensor), %zu sensor samples missing%s%s",
                sensors, output_samples, candidate_times, dropped, full, missing,
                message.empty() ? "" : ": ", message.c_str());
  return b;
}

ImuArray::Result ImuArray::Combine(const std::vector<std::vector<io::ImuSample>>& streams) const {
  Result result;
  Summary& sum = result.summary;
  sum.sensors = static_cast<int>(streams.size());
  if (!options_.IsValid(&sum.message)) return result;
  if (streams.empty()) {
    sum.message = "no IMU streams";
    return result;
  }
  if (options_.output_rate_hz == 0.0 && streams.front().empty()) {
    sum.message = "the first stream (the time base) is empty";
    return result;
  }
  if (static_cast<std::size_t>(options_.min_sensors) > streams.size()) {
    sum.message = "min_sensors exceeds the number of streams";
    return result;
  }

  sum.per_sensor.resize(streams.size());
  double t_first = std::numeric_limits<double>::infinity();
  double t_last = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < streams.size(); ++i) {
    sum.per_sensor[i].input_samples = streams[i].size();
    sum.per_sensor[i].median_interval_s = MedianSpacing_s(streams[i]);
    if (!streams[i].empty()) {
      t_first = std::min(t_first, streams[i].front().time_s);
      t_last = std::max(t_last, streams[i].back().time_s);
    }
  }
  if (!std::isfinite(t_first)) {
    sum.message = "every stream is empty";
    return result;
  }

  std::vector<double> times;
  if (options_.output_rate_hz > 0.0) {
    const auto n = static_cast<std::size_t>(
        std::floor((t_last - t_first) * options_.output_rate_hz + 1e-9) + 1);
    times.reserve(n);
    for (std::size_t k = 0; k < n; ++k)
      times.push_back(t_first + static_cast<double>(k) / options_.output_rate_hz);
  } else {
    times.reserve(streams.front().size());
    for (const auto& s : streams.front()) times.push_back(s.time_s);
  }
  sum.candidate_times = times.size();

  std::vector<double> limit(streams.size());
  for (std::size_t i = 0; i < streams.size(); ++i) {
    const double med = sum.per_sensor[i].median_interval_s;
    limit[i] = options_.resampling == Options::Resampling::kLinear
                   ? (options_.max_gap_s > 0.0 ? options_.max_gap_s : 1.5 * med)
                   : (options_.tolerance_s > 0.0 ? options_.tolerance_s : 0.5 * med);
  }

  std::vector<std::size_t> cursor(streams.size(), 0);
  std::vector<char> present(streams.size(), 0);
  result.samples.reserve(times.size());
  for (const double t : times) {
    io::ImuSample acc;
    acc.time_s = t;
    int n = 0;
    for (std::size_t i = 0; i < streams.size(); ++i) {
      const auto& s = streams[i];
      std::size_t& j = cursor[i];
      // Advance to the last sample at or before t (within the same-time slack).
      while (j + 1 < s.size() && s[j + 1].time_s <= t + kSameTime_s) ++j;
      bool have = false;
      io::ImuSample v;
      present[i] = 0;
      if (!s.empty()) {
        const io::ImuSample& a = s[j];
        const bool has_next = j + 1 < s.size();
        if (std::abs(a.time_s - t) <= kSameTime_s) {
          v = a;
          have = true;
        } else if (options_.resampling == Options::Resampling::kLinear) {
          if (a.time_s < t && has_next && s[j + 1].time_s - a.time_s <= limit[i]) {
            const io::ImuSample& b = s[j + 1];
            const double w = (t - a.time_s) / (b.time_s - a.time_s);
            v.gyro_radps = (1.0 - w) * a.gyro_radps + w * b.gyro_radps;
            v.accel_mps2 = (1.0 - w) * a.accel_mps2 + w * b.accel_mps2;
            have = true;
          }
        } else {
          // Nearest of s[j] (at or before t, unless t precedes the stream) and s[j + 1].
          const io::ImuSample* best = &a;
          if (has_next && std::abs(s[j + 1].time_s - t) < std::abs(a.time_s - t)) best = &s[j + 1];
          if (std::abs(best->time_s - t) <= limit[i]) {
            v = *best;
            have = true;
          }
        }
      }
      if (have) {
        present[i] = 1;
        acc.gyro_radps += v.gyro_radps;
        acc.accel_mps2 += v.accel_mps2;
        ++n;
      }
    }
    for (std::size_t i = 0; i < streams.size(); ++i)
      if (!present[i]) ++sum.per_sensor[i].missing;
    if (n < options_.min_sensors) {
      ++sum.dropped;
      continue;
    }
    for (std::size_t i = 0; i < streams.size(); ++i)
      if (present[i]) ++sum.per_sensor[i].used;
    acc.gyro_radps /= n;
    acc.accel_mps2 /= n;
    result.samples.push_back(acc);
    if (n == sum.sensors) ++sum.full;
  }
  sum.output_samples = result.samples.size();
  sum.usable = sum.output_samples > 0;
  if (!sum.usable && sum.message.empty()) sum.message = "no output time had enough sensors";
  return result;
}

}  // namespace dualheading::nav
