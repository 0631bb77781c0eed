// GaoSmoother against bad heading fixes (issue 15): 180 deg flips and wrong
// integer sets (a 1 m baseline's wrong integer turns the heading by ~11 deg)
// injected at the start, in the middle and in a burst are rejected, counted
// and named, the rest of the run is as good as without them; a gyro read with
// the wrong axis contradicts every fix and is an inconsistent solution, never
// "ok". Batch and sliding window.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "dualheading/io/angles.h"
#include "dualheading/nav/fusion/gao_smoother.h"
#include "nav/fusion/gao_simulation_fixture.h"

namespace dualheading::nav {
namespace {

struct Errors {
  double rmse_deg = 0.0, max_deg = 0.0;
};

// Max error over the whole run, RMSE from rmse_from_s on.
Errors Score(const test::GaoSimulation& sim, const GaoSmoother::Result& r, double rmse_from_s) {
  Errors e;
  double sum2 = 0.0;
  int n = 0;
  for (const auto& s : r.states) {
    const double d = io::AngleDiff_deg(s.heading_deg, sim.TrueHeadingDeg(s.time_s));
    e.max_deg = std::max(e.max_deg, std::abs(d));
    if (s.time_s < rmse_from_s) continue;
    sum2 += d * d;
    ++n;
  }
  e.rmse_deg = std::sqrt(sum2 / n);
  return e;
}

// Adds `offset_deg` to the fixes with index in [first, first + count).
void Corrupt(std::vector<HeadingMeasurement>* fixes, int first, int count, double offset_deg) {
  for (int i = first; i < first + count; ++i) {
    auto& h = (*fixes)[static_cast<std::size_t>(i)];
    h.heading_deg = io::Wrap360_deg(h.heading_deg + offset_deg);
  }
}

class GaoBadFixes : public ::testing::TestWithParam<bool> {
 protected:
  static void SetUpTestSuite() {
    sim_ = new test::GaoSimulation;
    sim_->Generate();
  }
  static void TearDownTestSuite() { delete sim_; }
  GaoSmoother::Options Opt() const {
    auto o = sim_->SmootherOptions();
    o.batch = GetParam();
    return o;
  }
  static test::GaoSimulation* sim_;
};
test::GaoSimulation* GaoBadFixes::sim_ = nullptr;

TEST_P(GaoBadFixes, FlippedAndWrongFixesAreRejectedCountedAndDoNotSurvive) {
  const auto clean = GaoSmoother(Opt()).Run(sim_->imu, sim_->wheels, sim_->fixes);
  ASSERT_TRUE(clean.summary.usable) << clean.summary.BriefReport();
  EXPECT_EQ(clean.summary.heading_fixes_inconsistent, 0) << clean.summary.BriefReport();
  // The window (30 s) holds no good fix before t = 31 s once the first 30
  // are rejected, so "the rest of the run" starts after the window's lag.
  const double rest_from_s = 45.0;
  const Errors e_clean = Score(*sim_, clean, rest_from_s);

  auto fixes = sim_->fixes;
  Corrupt(&fixes, 0, 30, 180.0);   // the first 30 fixes (standstill and drive-off)
  Corrupt(&fixes, 100, 5, 180.0);  // in the middle
  Corrupt(&fixes, 200, 10, 11.0);  // a burst of a wrong integer set
  Corrupt(&fixes, 215, 1, -11.0);  // and a single one
  const int injected = 30 + 5 + 10 + 1;
  const auto r = GaoSmoother(Opt()).Run(sim_->imu, sim_->wheels, fixes);
  ASSERT_TRUE(r.summary.usable) << r.summary.BriefReport();
  EXPECT_TRUE(r.summary.consistent);
  EXPECT_EQ(r.summary.heading_fixes_inconsistent, injected) << r.summary.BriefReport();
  EXPECT_EQ(r.summary.heading_fixes_used, static_cast<int>(fixes.size()) - injected);
  ASSERT_FALSE(r.summary.inconsistent_fixes.empty());
  EXPECT_NEAR(r.summary.inconsistent_fixes.front().time_s, fixes.front().time_s, 1e-9);
  EXPECT_GT(std::abs(r.summary.inconsistent_fixes.front().residual_deg), 90.0);
  EXPECT_NE(r.summary.BriefReport().find("46 inconsistent"), std::string::npos)
      << r.summary.BriefReport();
  const Errors e = Score(*sim_, r, rest_from_s);
  // None survives: no output heading near a wrong fix; the rest as clean.
  EXPECT_LT(e.max_deg, std::max(1.0, 2.0 * e_clean.max_deg)) << e.max_deg;
  // The fixed-lag window sees no fix after the 60 s outage while in it, so the
  // 46 fewer fixes before it (bias information) show there: 0.020 vs 0.010
  // deg RMSE (measured; clean 0.0096 from 45 s on), within its sigma; the
  // batch solve is within 1.3x of clean.
  EXPECT_LT(e.rmse_deg, (GetParam() ? 1.3 : 2.5) * e_clean.rmse_deg)
      << e.rmse_deg << " vs " << e_clean.rmse_deg;
}

TEST_P(GaoBadFixes, AGyroThatContradictsEveryFixIsInconsistentNotOk) {
  auto o = Opt();
  o.gyro.z_up = false;  // the log is z up: the gyro turns the wrong way
  const auto r = GaoSmoother(o).Run(sim_->imu, sim_->wheels, sim_->fixes);
  EXPECT_FALSE(r.summary.usable);
  EXPECT_FALSE(r.summary.consistent);
  EXPECT_FALSE(r.summary.inconsistency.empty());
  EXPECT_EQ(r.summary.BriefReport().rfind("GAO INCONSISTENT", 0), 0u) << r.summary.BriefReport();
}

INSTANTIATE_TEST_SUITE_P(BatchAndWindow, GaoBadFixes, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "Batch" : "Window"; });

}  // namespace
}  // namespace dualheading::nav
