// SatelliteNoiseModel: exponentially forgotten mean of squared normalised
// residuals per (satellite, signal).
#include "dualheading/solver/heading/satellite_noise_model.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace dualheading::solver {

bool SatelliteNoiseModel::Options::IsValid(std::string* error) const {
  auto fail = [&](const char* msg) {
    if (error) *error = msg;
    return false;
  };
  if (!(memory_s > 0.0 && memory_s <= 3600.0)) return fail("memory_s must be in (0, 3600]");
  if (!(min_weight >= 0.0 && min_weight <= 1000.0)) return fail("min_weight must be in [0, 1000]");
  if (!(max_scale >= 1.0 && max_scale <= 100.0)) return fail("max_scale must be in [1, 100]");
  if (!(significance_sigma >= 0.0 && significance_sigma <= 10.0))
    return fail("significance_sigma must be in [0, 10]");
  return true;
}

void SatelliteNoiseModel::Add(const Key& key, const io::GnssTime& time, double z2) {
  if (!std::isfinite(z2) || z2 < 0.0) return;
  auto [it, inserted] = states_.try_emplace(key);
  State& s = it->second;
  if (!inserted) {
    const double dt = time - s.time;
    const double keep = dt > 0.0 ? std::exp(-dt / options_.memory_s) : 1.0;
    s.sum_z2 *= keep;
    s.weight *= keep;
  }
  s.sum_z2 += z2;
  s.weight += 1.0;
  s.time = time;
}

void SatelliteNoiseModel::Prune(const io::GnssTime& now) {
  std::erase_if(states_,
                [&](const auto& kv) { return now - kv.second.time > 5.0 * options_.memory_s; });
}

double SatelliteNoiseModel::Significant(const State& s) const {
  // A satellite at the nominal noise scatters its mean z^2 by ~sqrt(2 / n)
  // around 1: only a clear excess changes its weight, so that a receiver that
  // matches its model is fitted exactly as before.
  const double mean_z2 = s.sum_z2 / s.weight;
  const double excess = options_.significance_sigma * std::sqrt(2.0 / s.weight);
  return mean_z2 > 1.0 + excess ? std::min(mean_z2, options_.max_scale) : 1.0;
}

double SatelliteNoiseModel::Scale(const Key& key, double fallback) const {
  const auto it = states_.find(key);
  if (it == states_.end() || it->second.weight < options_.min_weight) return fallback;
  return Significant(it->second);
}

double SatelliteNoiseModel::TypicalScale() const {
  std::vector<double> scales;
  for (const auto& [key, s] : states_)
    if (s.weight >= options_.min_weight) scales.push_back(Significant(s));
  if (scales.empty()) return 1.0;
  const auto mid = scales.begin() + static_cast<std::ptrdiff_t>(scales.size() / 2);
  std::nth_element(scales.begin(), mid, scales.end());
  return *mid;
}

}  // namespace dualheading::solver
