// ZeroBaselineCheck: one antenna split to both receivers (baseline 0), so
// every double difference must be an integer. Accumulates, per system and
// signal, the fractional DD residuals over a log and counts half-cycle
// residuals (near +-0.5 cycles: one receiver's phase off by half a cycle).
#pragma once

#include <map>
#include <string>

#include "dualheading/solver/dd/dd_system.h"

namespace dualheading::solver {

class ZeroBaselineCheck {
 public:
  struct Options {
    // |fraction| above this is a half-cycle residual [cycles].
    double half_cycle_threshold_cycles = 0.35;
    // |fraction| above this (and below the half-cycle threshold) is an outlier.
    double outlier_threshold_cycles = 0.1;
  };

  struct SignalStats {
    long count = 0;
    double sum_cycles = 0.0, sum_sq_cycles2 = 0.0, max_abs_cycles = 0.0;
    long half_cycle = 0;
    long outliers = 0;
    double Mean_cycles() const { return count ? sum_cycles / count : 0.0; }
    double Rms_cycles() const;
  };

  ZeroBaselineCheck() = default;
  explicit ZeroBaselineCheck(const Options& options) : options_(options) {}

  // Adds one epoch's double differences (b = 0).
  void Add(const DdSystem& system);

  long epochs() const { return epochs_; }
  // Keyed "G 1C", "E 7Q", ...
  const std::map<std::string, SignalStats>& stats() const { return stats_; }
  // Table of the statistics, one line per system and signal, in cycles and mm.
  std::string Report() const;
  // True when no half-cycle residual or outlier was seen.
  bool AllInteger() const;

 private:
  Options options_;
  long epochs_ = 0;
  std::map<std::string, SignalStats> stats_;
  std::map<std::string, double> wavelength_m_;
};

}  // namespace dualheading::solver
