// CeresLogCapture: a glog warning (as Ceres logs them) is kept and counted,
// and nothing reaches stderr.
#include "dualheading/nav/fusion/ceres_log.h"

#include <glog/logging.h>
#include <gtest/gtest.h>

namespace dualheading::nav {
namespace {

TEST(CeresLogCapture, WarningsAreKeptNotPrinted) {
  testing::internal::CaptureStderr();
  int count = 0;
  std::vector<std::string> messages;
  {
    const CeresLogCapture capture;
    LOG(WARNING) << "rank deficient Jacobian";
    LOG(INFO) << "chatter";
    count = capture.count();
    messages = capture.messages();
  }
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(count, 1);
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_NE(messages[0].find("rank deficient Jacobian"), std::string::npos);
  EXPECT_NE(messages[0].find("ceres_log_test.cpp:"), std::string::npos);
  EXPECT_EQ(err, "");
}

}  // namespace
}  // namespace dualheading::nav
