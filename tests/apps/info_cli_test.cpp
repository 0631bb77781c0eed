// Runs the built `dualheading info` on the bundled logs and checks exit codes
// and key content of the text and JSON output.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <string>

#include "test_paths.h"

namespace dualheading {
namespace {

struct CliRun {
  int exit_code = -1;
  std::string out;
};

CliRun RunCli(const std::string& args) {
  CliRun r;
  const std::string cmd = test::CliPath() + " " + args;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof(buf), p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

const std::string kBase = test::DataPath("real/septentrio_static_1m/base.obs");
const std::string kRover = test::DataPath("real/septentrio_static_1m/rover.obs");

TEST(InfoCli, BothSampleLogs) {
  const CliRun r = RunCli("info " + kBase + " " + kRover);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("base.obs"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rover.obs"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("RINEX 3.04"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("SEPT MOSAIC-X5"), std::string::npos) << r.out;
  // Once per file.
  const std::string epochs = "epochs             301";
  const auto first = r.out.find(epochs);
  ASSERT_NE(first, std::string::npos) << r.out;
  EXPECT_NE(r.out.find(epochs, first + 1), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1.000 s (1 Hz)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("first epoch        2024-06-24 08:20:00.000"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("GLONASS (R)"), std::string::npos) << r.out;
}

TEST(InfoCli, Json) {
  const CliRun r = RunCli("info --json " + kBase);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("\"epochs\": 301"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"rate_hz\": 1.0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"gap_count\": 0"), std::string::npos) << r.out;
}

TEST(InfoCli, Rinex2WithEvents) {
  const CliRun r = RunCli("info " + test::DataPath("rinex2/07590920.05o"));
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("epochs             120"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("events             3"), std::string::npos) << r.out;
}

TEST(InfoCli, MissingFileExits2) {
  const std::string missing = test::TmpPath("no_such_file.obs");
  const CliRun r = RunCli("info " + missing + " 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find(missing + ":0:"), std::string::npos) << r.out;
}

TEST(InfoCli, ReadableAndMissingFileStillReportsTheReadableOne) {
  const CliRun r =
      RunCli("info " + kBase + " " + test::TmpPath("no_such_file.obs") + " 2>/dev/null");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("epochs             301"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace dualheading
