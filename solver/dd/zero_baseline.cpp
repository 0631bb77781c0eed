// ZeroBaselineCheck accumulation and report.
#include "dualheading/solver/dd/zero_baseline.h"

#include <cmath>
#include <cstdio>

namespace dualheading::solver {

double ZeroBaselineCheck::SignalStats::Rms_cycles() const {
  return count ? std::sqrt(sum_sq_cycles2 / count) : 0.0;
}

void ZeroBaselineCheck::Add(const DdSystem& system) {
  ++epochs_;
  for (const DdRow& row : system.rows) {
    const std::string key =
        std::string(1, io::SystemLetter(row.sat.system)) + " " + row.signal.ToString();
    const double fraction = row.dd_cycles - std::round(row.dd_cycles);
    SignalStats& s = stats_[key];
    wavelength_m_[key] = row.wavelength_m;
    ++s.count;
    s.sum_cycles += fraction;
    s.sum_sq_cycles2 += fraction * fraction;
    s.max_abs_cycles = std::max(s.max_abs_cycles, std::abs(fraction));
    if (std::abs(fraction) > options_.half_cycle_threshold_cycles) {
      ++s.half_cycle;
    } else if (std::abs(fraction) > options_.outlier_threshold_cycles) {
      ++s.outliers;
    }
  }
}

bool ZeroBaselineCheck::AllInteger() const {
  for (const auto& [key, s] : stats_)
    if (s.half_cycle > 0 || s.outliers > 0) return false;
  return !stats_.empty();
}

std::string ZeroBaselineCheck::Report() const {
  std::string out;
  char line[200];
  std::snprintf(line, sizeof(line), "%-6s %8s %10s %10s %9s %9s %10s %8s\n", "signal", "DDs",
                "mean [cy]", "rms [cy]", "rms [mm]", "max [cy]", "half-cycle", "outliers");
  out += line;
  for (const auto& [key, s] : stats_) {
    std::snprintf(line, sizeof(line), "%-6s %8ld %10.4f %10.4f %9.2f %9.3f %10ld %8ld\n",
                  key.c_str(), s.count, s.Mean_cycles(), s.Rms_cycles(),
                  1e3 * s.Rms_cycles() * wavelength_m_.at(key), s.max_abs_cycles, s.half_cycle,
                  s.outliers);
    out += line;
  }
  return out;
}

}  // namespace dualheading::solver
