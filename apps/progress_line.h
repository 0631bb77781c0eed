// ProgressLine: one line on standard error, rewritten in place with '\r',
// for long batch runs: epochs done, how many fixed, epochs per second, the
// GPST time reached and, when the system tells (Linux /proc/self/fdinfo),
// the share of the input files read so far. Drawn only when standard error is a terminal, at
// most every Options::min_interval_s, so a redirected stderr (a log file,
// the tests) never gets carriage returns.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "dualheading/io/gnss_time.h"

namespace dualheading::apps {

class ProgressLine {
 public:
  struct Options {
    // Shortest time between two redraws [s]: ~2 per second.
    double min_interval_s = 0.5;
    // Regular files whose read position gives the share done ("% read");
    // read ahead by the readers' threads, so it leads the epochs a little.
    std::vector<std::string> inputs;
  };

  // Whether a run should draw one: standard error is a terminal, or the
  // environment variable DUALHEADING_PROGRESS is "1" (tests; "0" turns the
  // line off on a terminal too).
  static bool Wanted();

  // `enabled` false: every call does nothing.
  ProgressLine(std::FILE* out, bool enabled, const Options& options);
  ProgressLine(std::FILE* out, bool enabled) : ProgressLine(out, enabled, Options()) {}
  ~ProgressLine() { Finish(); }

  // After each epoch: draws the first, then redraws when min_interval_s has
  // passed since the last.
  void Update(long epochs, long fixed, const io::GnssTime& time);
  // Ends the line (newline) if one was drawn; later calls do nothing.
  void Finish();
  long redraws() const { return redraws_; }

 private:
  using Clock = std::chrono::steady_clock;
  std::FILE* out_;
  bool enabled_;
  Options options_;
  Clock::time_point start_, last_draw_;
  long long total_bytes_ = 0;  // of Options::inputs
  long redraws_ = 0;
};

}  // namespace dualheading::apps
