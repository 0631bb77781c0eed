// `dualheading fuse --fix-gm-sigma-deg/--fix-gm-time-s` end to end: nine
// standstill fixes sharing a 0.4 deg error, then 50 s of dead reckoning.
// With the Gauss-Markov fix error the output sigma is one fix's 0.4 deg
// (white fixes: 0.13 deg); with --fix-correlation-s as well the run is
// refused as a usage error.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "apps/popen_cli.h"
#include "dualheading/io/angles.h"
#include "dualheading/io/csv/heading_csv.h"
#include "dualheading/io/csv/imu_csv.h"
#include "dualheading/io/csv/wheel_csv.h"
#include "nav/fusion/gao_simulation_fixture.h"

namespace dualheading {
namespace {

constexpr double kTow0 = 345600.0;
constexpr int kWeek = 2300;

// The sigma column of the output row at `t_s` (seconds after the start).
double SigmaAt(const std::string& path, double t_s) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    double t = 0.0, heading = 0.0, sigma = 0.0;
    char c = 0;
    std::istringstream ss(line);
    ss >> t >> c >> heading >> c >> sigma;
    if (ss && std::abs(t - kTow0 - t_s) < 1e-6) return sigma;
  }
  return -1.0;
}

TEST(FuseGmCli, GaussMarkovFixErrorGivesOneFixWorthOfSigma) {
  test::GaoSimulation sim;
  sim.duration_s = 60.0;
  sim.fix_sigma_deg = 0.02;
  sim.Generate();
  const std::string imu = test::TmpPath("fuse_gm_imu.csv"),
                    wheels = test::TmpPath("fuse_gm_wheels.csv"),
                    heading = test::TmpPath("fuse_gm_heading.csv");
  auto imu_s = sim.imu;
  for (auto& s : imu_s) s.time_s += kTow0;
  auto wheel_s = sim.wheels;
  for (auto& w : wheel_s) w.time_s += kTow0;
  std::vector<io::HeadingRecord> recs;
  for (const auto& h : sim.fixes)
    if (h.time_s < 10.0)
      recs.push_back(test::FixedHeadingRecord(kWeek, h.time_s + kTow0,
                                              io::Wrap360_deg(h.heading_deg + 0.4), 0.4));
  ASSERT_TRUE(io::ImuCsv::Write(imu, imu_s));
  ASSERT_TRUE(io::WheelCsv::Write(wheels, wheel_s));
  ASSERT_TRUE(io::HeadingCsv::Write(heading, recs));
  const std::string base =
      "fuse --imu " + imu + " --wheels " + wheels + " --heading " + heading + " --batch";
  const std::string out_gm = test::TmpPath("fuse_gm_out.csv"),
                    out_white = test::TmpPath("fuse_white_out.csv");
  const auto gm = test::RunCliCapturingStderr(
      base + " --fix-gm-sigma-deg 0.4 --fix-gm-time-s 300 --output " + out_gm);
  ASSERT_EQ(gm.exit_code, 0) << gm.err;
  const auto white = test::RunCliCapturingStderr(base + " --output " + out_white);
  ASSERT_EQ(white.exit_code, 0) << white.err;
  EXPECT_NEAR(SigmaAt(out_gm, 30.0), 0.4, 0.04);
  EXPECT_NEAR(SigmaAt(out_white, 30.0), 0.4 / 3.0, 0.02);

  const auto both = test::RunCliCapturingStderr(
      base + " --fix-gm-sigma-deg 0.4 --fix-correlation-s 10 --output " +
      test::TmpPath("fuse_gm_both.csv"));
  EXPECT_EQ(both.exit_code, 2) << both.err;
  EXPECT_NE(both.err.find("exclude each other"), std::string::npos) << both.err;
  // The causal filter has no fix-error state: refused, not silently ignored.
  const std::string causal_base =
      "fuse --imu " + imu + " --wheels " + wheels + " --heading " + heading + " --causal";
  for (const std::string option : {" --fix-gm-sigma-deg 0.4", " --fix-gm-time-s 300"}) {
    const auto causal = test::RunCliCapturingStderr(causal_base + option + " --output " +
                                                    test::TmpPath("fuse_gm_causal.csv"));
    EXPECT_EQ(causal.exit_code, 2) << option << causal.err;
    EXPECT_NE(causal.err.find("excludes"), std::string::npos) << causal.err;
  }
}

}  // namespace
}  // namespace dualheading
