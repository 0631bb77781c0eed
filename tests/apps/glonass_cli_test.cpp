// End-to-end GLONASS on the real Septentrio pair (two mosaic-X5, 0.9902 m,
// truth 193.028 deg / 0.555 deg from the two RTK positions): whatever the
// systems, mode and frequencies, no `fixed` heading is further than
// max(1 deg, 5 sigma) from the truth, and adding GLONASS to GECJ never costs
// fixed epochs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "io/heading_csv.h"
#include "popen_cli.h"
#include "test_paths.h"

namespace dualheading {
namespace {

constexpr double kTruthHeadingDeg = 193.028;
const std::string kDir = test::DataPath("real/septentrio_static_1m/");
const std::string kPair = "solve --base " + kDir + "base.obs --rover " + kDir + "rover.obs --nav " +
                          kDir + "base.nav --baseline-length 0.9902 --quiet";

struct Counts {
  int epochs = 0, fixed = 0, wrong = 0;
  double worst_error_deg = 0.0;
};

Counts SolveAndCount(const std::string& options, const std::string& name) {
  const std::string out = test::TmpPath(name + ".csv");
  const test::CliRun run = test::RunCli(kPair + " " + options + " --output " + out);
  // 1: no epoch got a solution (e.g. GLONASS alone while it is left out).
  EXPECT_TRUE(run.exit_code == 0 || run.exit_code == 1) << options;
  Counts c;
  for (const auto& r : io::HeadingCsv::Read(out)) {
    ++c.epochs;
    if (r.status != io::HeadingStatus::kFixed) continue;
    ++c.fixed;
    const double error = std::abs(std::remainder(r.heading_deg - kTruthHeadingDeg, 360.0));
    if (!(error <= std::max(1.0, 5.0 * r.sigma_heading_deg))) ++c.wrong;
    c.worst_error_deg = std::max(c.worst_error_deg, error);
  }
  return c;
}

// systems, mode, frequencies
using Case = std::tuple<std::string, std::string, std::string>;

class GlonassNoWrongFix : public ::testing::TestWithParam<Case> {};

TEST_P(GlonassNoWrongFix, NoFixedHeadingOffTruth) {
  const auto& [systems, mode, frequencies] = GetParam();
  const Counts c =
      SolveAndCount("--systems " + systems + " --mode " + mode + " --frequencies " + frequencies,
                    systems + "_" + mode + "_" + frequencies);
  EXPECT_GT(c.epochs, 290);
  EXPECT_EQ(c.wrong, 0) << c.fixed << " fixed, worst error " << c.worst_error_deg << " deg";
}

INSTANTIATE_TEST_SUITE_P(RealPair, GlonassNoWrongFix,
                         ::testing::Combine(::testing::Values("R", "GR", "GECJR"),
                                            ::testing::Values("instantaneous", "continuous"),
                                            ::testing::Values("single", "all")),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + std::get<1>(info.param) + "_" +
                                  std::get<2>(info.param);
                         });

// mode, frequencies
class GlonassAddsNothingWrong
    : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(GlonassAddsNothingWrong, GecjrFixesAtLeastWhatGecjFixes) {
  const auto& [mode, frequencies] = GetParam();
  const std::string common = " --mode " + mode + " --frequencies " + frequencies;
  const Counts gecj = SolveAndCount("--systems GECJ" + common, "gecj_" + mode + frequencies);
  const Counts gecjr = SolveAndCount("--systems GECJR" + common, "gecjr_" + mode + frequencies);
  EXPECT_GT(gecj.fixed, 250);
  EXPECT_GE(gecjr.fixed, gecj.fixed);
  EXPECT_EQ(gecjr.wrong, 0);
}

INSTANTIATE_TEST_SUITE_P(RealPair, GlonassAddsNothingWrong,
                         ::testing::Combine(::testing::Values("instantaneous", "continuous"),
                                            ::testing::Values("single", "all")),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + std::get<1>(info.param);
                         });

TEST(GlonassCli, LeftOutGlonassIsAWarningNamingIt) {
  const test::CliRun run = test::RunCliCapturingStderr(
      "solve --base " + kDir + "base.obs --rover " + kDir + "rover.obs --nav " + kDir +
      "base.nav --baseline-length 0.9902 --systems R --output " + test::TmpPath("r_warning.csv"));
  EXPECT_TRUE(run.exit_code == 0 || run.exit_code == 1);
  EXPECT_NE(run.err.find("GLONASS (R) left out of the integer search"), std::string::npos)
      << run.err;
  EXPECT_EQ(run.err.find("warnings 0"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace dualheading
