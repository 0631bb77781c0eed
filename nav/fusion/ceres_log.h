// CeresLogCapture: Ceres reports through glog, which writes straight to
// stderr ("WARNING: Logging before InitGoogleLogging() is written to STDERR",
// then a raw covariance_impl.cc line) or to files under /tmp once
// initialised. While a capture is alive, glog writes nowhere and every
// message of severity WARNING or above is kept here instead, so the
// estimators can count them and put them in their Summary in their own words.
// Glog is initialised once per process (program name "dualheading") if no one
// else did.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace dualheading::nav {

class CeresLogCapture {
 public:
  CeresLogCapture();
  ~CeresLogCapture();
  CeresLogCapture(const CeresLogCapture&) = delete;
  CeresLogCapture& operator=(const CeresLogCapture&) = delete;

  // Messages captured so far, "file:line: text", at most kMaxKept kept.
  std::vector<std::string> messages() const;
  int count() const;  // all captured messages, kept or not
  static constexpr int kMaxKept = 20;

 private:
  class Sink;
  std::unique_ptr<Sink> sink_;
};

}  // namespace dualheading::nav
