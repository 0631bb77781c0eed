// ProgressLine: the '\r' status line of batch runs.
#include "apps/progress_line.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace dualheading::apps {
namespace {

// Bytes read so far from the open descriptors of `inputs` (their file
// offsets, summed; a file open twice counts its furthest offset); -1 where
// /proc/self/fdinfo does not tell.
long long BytesRead(const std::vector<std::string>& inputs) {
  std::vector<std::pair<dev_t, ino_t>> ids;
  for (const auto& path : inputs) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode))
      ids.emplace_back(st.st_dev, st.st_ino);
  }
  std::vector<long long> furthest(ids.size(), 0);
  bool any = false;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/fd", ec)) {
    struct stat st {};
    if (::stat(entry.path().c_str(), &st) != 0) continue;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (ids[i] != std::make_pair(st.st_dev, st.st_ino)) continue;
      std::ifstream info("/proc/self/fdinfo/" + entry.path().filename().string());
      std::string key;
      long long pos = -1;
      if (info >> key >> pos && key == "pos:") {
        furthest[i] = std::max(furthest[i], pos);
        any = true;
      }
    }
  }
  if (ec || !any) return -1;
  long long sum = 0;
  for (long long f : furthest) sum += f;
  return sum;
}

}  // namespace

bool ProgressLine::Wanted() {
  if (const char* forced = std::getenv("DUALHEADING_PROGRESS"); forced != nullptr)
    return std::strcmp(forced, "1") == 0;
  return isatty(STDERR_FILENO) != 0;
}

ProgressLine::ProgressLine(std::FILE* out, bool enabled, const Options& options)
    : out_(out), enabled_(enabled), options_(options), start_(Clock::now()), last_draw_(start_) {
  for (const auto& path : options_.inputs) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode)) total_bytes_ += st.st_size;
  }
}

void ProgressLine::Update(long epochs, long fixed, const io::GnssTime& time) {
  if (!enabled_) return;
  const auto now = Clock::now();
  // The first epoch is drawn at once: the run has started.
  if (redraws_ > 0 &&
      std::chrono::duration<double>(now - last_draw_).count() < options_.min_interval_s)
    return;
  last_draw_ = now;
  const double elapsed_s = std::chrono::duration<double>(now - start_).count();
  std::string share;
  if (const long long read = total_bytes_ > 0 ? BytesRead(options_.inputs) : -1; read >= 0) {
    char buf[32];
    std::snprintf(buf, sizeof buf, ", %.0f%% read",
                  100.0 * std::min(1.0, static_cast<double>(read) / total_bytes_));
    share = buf;
  }
  // The trailing blanks clear what a longer previous line left.
  std::fprintf(out_, "\r%ld epochs, %ld fixed, %.0f epochs/s, at %s GPST%s   ", epochs, fixed,
               elapsed_s > 0 ? epochs / elapsed_s : 0.0,
               time.ToString(io::TimeScale::kGps, 1).c_str(), share.c_str());
  std::fflush(out_);
  ++redraws_;
}

void ProgressLine::Finish() {
  if (enabled_ && redraws_ > 0) std::fprintf(out_, "\n");
  enabled_ = false;
}

}  // namespace dualheading::apps
