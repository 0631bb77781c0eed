// GaoSmoother with heading fixes that share one error (issue 15, "honest
// sigma"): the standstill fixes at the start of the drive all carry the same
// 0.4 deg error (same antennas, same multipath, seconds apart), then the car
// dead-reckons. Averaged as independent, 9 fixes of sigma 0.4 report 0.13 deg
// and the true 0.4 deg error is outside 2 sigma; by default (one standstill,
// one error), or with fix_error_correlation_s covering the standstill, they
// count as one fix and 2 sigma covers the error through the dead reckoning.
// The Gauss-Markov error state (fix_error_gm_sigma_deg) does the same from a
// model of the error, in batch and in the causal window, which carries the
// state in its prior; so does the default's chain of equal error states.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "dualheading/io/angles.h"
#include "dualheading/nav/fusion/gao_smoother.h"
#include "nav/fusion/gao_simulation_fixture.h"

namespace dualheading::nav {
namespace {

TEST(GaoCorrelatedFixes, SharedStandstillErrorIsCoveredBySigma) {
  test::GaoSimulation sim;
  sim.fix_sigma_deg = 0.02;  // small white part; the shared error dominates
  sim.Generate();
  const double shared_deg = 0.4, fix_sigma_deg = 0.4;
  const auto fixes = sim.StandstillFixesSharing(shared_deg, fix_sigma_deg);
  ASSERT_EQ(fixes.size(), 9u);
  // The default counts the standstill's fixes as one; so does a 20 s
  // correlation time; taken as independent they report a third of it.
  struct Case {
    const char* name;
    double correlation_s;
    bool share;
  };
  for (const Case& c :
       {Case{"default (one standstill, one error)", 0.0, true},
        Case{"fix_error_correlation_s 20", 20.0, true}, Case{"independent fixes", 0.0, false}}) {
    auto o = sim.SmootherOptions();
    o.fix_error_correlation_s = c.correlation_s;
    o.standstill_fixes_share_error = c.share;
    const auto r = GaoSmoother(o).Run(sim.imu, sim.wheels, fixes);
    ASSERT_TRUE(r.summary.usable) << r.summary.BriefReport();
    int covered = 0, n = 0;
    double sigma_at_12 = 0.0;
    for (const auto& s : r.states) {
      if (s.time_s < 10.0 || s.time_s > 200.0) continue;
      const double err = io::AngleDiff_deg(s.heading_deg, sim.TrueHeadingDeg(s.time_s));
      covered += std::abs(err) <= 2.0 * s.sigma_heading_deg ? 1 : 0;
      ++n;
      if (std::abs(s.time_s - 12.0) < 1e-6) sigma_at_12 = s.sigma_heading_deg;
    }
    const double coverage = static_cast<double>(covered) / n;
    std::printf("%s: sigma at 12 s %.3f deg, 2-sigma coverage %.3f\n", c.name, sigma_at_12,
                coverage);
    if (!c.share) {
      EXPECT_NEAR(sigma_at_12, fix_sigma_deg / 3.0, 0.02);  // 9 "independent" fixes
      EXPECT_LT(coverage, 0.5) << coverage;
    } else {
      EXPECT_NEAR(sigma_at_12, fix_sigma_deg, 0.04);  // one fix's worth
      EXPECT_GT(coverage, 0.99) << coverage;
    }
  }
}

// The standstill case with the error modelled as a Gauss-Markov state (0.4
// deg, tau 300 s: nearly constant over the 9 s): sigma is one fix's worth in
// batch and causal mode alike (the causal window reported 0.13 deg when its
// prior dropped the error state: each fix then looked independent).
TEST(GaoCorrelatedFixes, ErrorStateCoversTheSharedErrorInBatchAndCausalMode) {
  test::GaoSimulation sim;
  sim.fix_sigma_deg = 0.02;
  sim.duration_s = 60.0;
  sim.Generate();
  const auto fixes = sim.StandstillFixesSharing(0.4, std::hypot(0.4, 0.02));
  // Told the Gauss-Markov model, or by default (one standstill, one error:
  // a chain of equal error states, which the causal window carries too).
  for (const auto& [causal, gm] : {std::pair{false, true}, std::pair{true, true},
                                   std::pair{false, false}, std::pair{true, false}}) {
    auto o = sim.SmootherOptions();
    if (gm) {
      o.fix_error_gm_sigma_deg = 0.4;
      o.fix_error_gm_time_s = 300.0;
    }
    if (causal) {
      o.batch = false;
      o.window_steps = 30;
      o.window_advance_steps = 1;
      o.output_lag_steps = 0;
    }
    const auto r = GaoSmoother(o).Run(sim.imu, sim.wheels, fixes);
    ASSERT_TRUE(r.summary.usable) << r.summary.BriefReport();
    double max_z = 0.0, sigma_at_30 = 0.0;
    for (const auto& s : r.states) {
      if (s.time_s < 12.0) continue;
      const double err = io::AngleDiff_deg(s.heading_deg, sim.TrueHeadingDeg(s.time_s));
      max_z = std::max(max_z, std::abs(err) / s.sigma_heading_deg);
      if (std::abs(s.time_s - 30.0) < 1e-6) sigma_at_30 = s.sigma_heading_deg;
    }
    std::printf("%s, %s: sigma at 30 s %.3f deg, max |error| / sigma %.2f\n",
                causal ? "causal" : "batch", gm ? "Gauss-Markov" : "default", sigma_at_30, max_z);
    EXPECT_NEAR(sigma_at_30, 0.4, 0.04);
    EXPECT_LT(max_z, 1.5);  // the 0.4 deg error is about 1 sigma
  }
}

TEST(GaoCorrelatedFixes, GaussMarkovOptionsAreChecked) {
  GaoSmoother::Options o;
  std::string why;
  o.fix_error_gm_sigma_deg = 0.2;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.fix_error_correlation_s = 5.0;  // two models of one error
  EXPECT_FALSE(o.IsValid(&why));
  o.fix_error_correlation_s = 0.0;
  o.fix_error_gm_time_s = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  o.fix_error_gm_time_s = 60.0;
  o.fix_error_gm_sigma_deg = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace
}  // namespace dualheading::nav
