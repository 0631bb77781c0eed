// CeresLogCapture: a glog LogSink that keeps messages, with glog's own stderr
// and file output switched off.
#include "dualheading/nav/fusion/ceres_log.h"

#include <glog/logging.h>

#include <mutex>

namespace dualheading::nav {

class CeresLogCapture::Sink : public google::LogSink {
 public:
  void send(google::LogSeverity severity, const char* /*full_filename*/, const char* base_filename,
            int line, const google::LogMessageTime& /*time*/, const char* message,
            size_t message_len) override {
    if (severity < google::GLOG_WARNING) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    ++count_;
    if (static_cast<int>(kept_.size()) < kMaxKept)
      kept_.push_back(std::string(base_filename) + ":" + std::to_string(line) + ": " +
                      std::string(message, message_len));
  }
  mutable std::mutex mutex_;
  std::vector<std::string> kept_;
  int count_ = 0;
};

namespace {
void QuietGlogOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("dualheading");
    FLAGS_logtostderr = false;
    FLAGS_alsologtostderr = false;
    FLAGS_stderrthreshold = google::GLOG_FATAL;  // a FATAL aborts anyway
    FLAGS_minloglevel = google::GLOG_WARNING;    // INFO is Ceres' chatter
    // No log files: an empty destination disables a severity's file.
    for (int s = google::GLOG_INFO; s < google::NUM_SEVERITIES; ++s)
      google::SetLogDestination(s, "");
  });
}
}  // namespace

CeresLogCapture::CeresLogCapture() : sink_(std::make_unique<Sink>()) {
  QuietGlogOnce();
  google::AddLogSink(sink_.get());
}

CeresLogCapture::~CeresLogCapture() { google::RemoveLogSink(sink_.get()); }

std::vector<std::string> CeresLogCapture::messages() const {
  const std::lock_guard<std::mutex> lock(sink_->mutex_);
  return sink_->kept_;
}

int CeresLogCapture::count() const {
  const std::lock_guard<std::mutex> lock(sink_->mutex_);
  return sink_->count_;
}

}  // namespace dualheading::nav
