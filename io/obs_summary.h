// ObsSummary: what an observation log contains (time span, rate, gaps,
// satellites and signals per system, loss-of-lock counts), accumulated one
// epoch at a time so that arbitrarily long logs need constant memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "dualheading/io/obs_epoch.h"

namespace dualheading::io {

class ObsSummary {
 public:
  struct Options {
    // An interval longer than gap_factor x the nominal interval is a gap.
    double gap_factor = 1.5;
    // How many of the largest gaps are kept for the report.
    std::size_t max_gaps_listed = 5;
  };
  // Descriptive facts about the source, set by the caller from its header.
  struct Source {
    std::string name;      // file name
    std::string format;    // "RINEX 3.04"
    std::string receiver;  // "SEPT MOSAIC-X5 4.14.4"
    std::string marker;
    double header_interval_s = 0.0;  // 0 if the file states none
  };
  struct Gap {
    GnssTime start;  // epoch before the gap
    double duration_s = 0.0;
  };
  struct SystemStats {
    std::set<SatId> satellites;
    std::set<Signal> signals;
    std::size_t phase_obs = 0;         // phase observations seen
    std::size_t slip_flags = 0;        // phase observations with LLI bit 0
    std::size_t half_cycle_flags = 0;  // phase observations with LLI bit 1
  };

  ObsSummary() = default;
  explicit ObsSummary(const Options& options) : options_(options) {}

  void SetSource(const Source& source) { source_ = source; }
  void Add(const ObsEpoch& epoch);
  void SetWarnings(std::size_t count) { warnings_ = count; }
  void SetEvents(std::size_t count) { events_ = count; }

  const Source& source() const { return source_; }
  std::size_t epoch_count() const { return epochs_; }
  std::optional<GnssTime> first() const { return first_; }
  std::optional<GnssTime> last() const { return last_; }
  double Span_s() const { return first_ ? *last_ - *first_ : 0.0; }
  // Median spacing of consecutive epochs (ms resolution); 0 with < 2 epochs.
  double MedianInterval_s() const;
  // The header interval if given, else the median.
  double NominalInterval_s() const;
  double Rate_hz() const;
  std::size_t GapCount() const;
  std::vector<Gap> LargestGaps() const;  // only those counted as gaps, largest first
  const std::map<GnssSystem, SystemStats>& systems() const { return systems_; }
  std::size_t warnings() const { return warnings_; }
  std::size_t events() const { return events_; }

  // Human-readable multi-line report.
  std::string Report() const;

 private:
  Options options_;
  Source source_;
  std::size_t epochs_ = 0;
  std::optional<GnssTime> first_, last_;
  std::map<std::int64_t, std::size_t> interval_ms_histogram_;
  std::vector<Gap> largest_;  // the largest intervals seen, sorted descending
  std::map<GnssSystem, SystemStats> systems_;
  std::size_t warnings_ = 0, events_ = 0;
};

}  // namespace dualheading::io
