// ProgressLine: the '\r' status line of batch runs.
#include "apps/progress_line.h"

#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace dualheading::apps {

bool ProgressLine::Wanted() {
  if (const char* forced = std::getenv("DUALHEADING_PROGRESS"); forced != nullptr)
    return std::strcmp(forced, "1") == 0;
  return isatty(STDERR_FILENO) != 0;
}

ProgressLine::ProgressLine(std::FILE* out, bool enabled, const Options& options)
    : out_(out), enabled_(enabled), options_(options), start_(Clock::now()), last_draw_(start_) {}

void ProgressLine::Update(long epochs, long fixed, const io::GnssTime& time) {
  if (!enabled_) return;
  const auto now = Clock::now();
  // The first epoch is drawn at once: the run has started.
  if (redraws_ > 0 &&
      std::chrono::duration<double>(now - last_draw_).count() < options_.min_interval_s)
    return;
  last_draw_ = now;
  const double elapsed_s = std::chrono::duration<double>(now - start_).count();
  // The trailing blanks clear what a longer previous line left.
  std::fprintf(out_, "\r%ld epochs, %ld fixed, %.0f epochs/s, at %s GPST   ", epochs, fixed,
               elapsed_s > 0 ? epochs / elapsed_s : 0.0,
               time.ToString(io::TimeScale::kGps, 1).c_str());
  std::fflush(out_);
  ++redraws_;
}

void ProgressLine::Finish() {
  if (enabled_ && redraws_ > 0) std::fprintf(out_, "\n");
  enabled_ = false;
}

}  // namespace dualheading::apps
