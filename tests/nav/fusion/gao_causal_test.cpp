// GaoSmoother as a causal estimator (issue 15): with output_lag_steps = 0 and
// a window advancing one step, the output at t uses only data up to t -
// changing every fix after 25 s leaves every output before 25 s the same -
// and it still tracks the true heading with fixes. A 2 s lag
// shows the same property shifted by the lag.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "dualheading/io/angles.h"
#include "dualheading/nav/fusion/gao_smoother.h"
#include "nav/fusion/gao_simulation_fixture.h"

namespace dualheading::nav {
namespace {

TEST(GaoCausal, OutputUsesOnlyDataUpToItsLag) {
  test::GaoSimulation sim;
  sim.Generate();
  const double t_end = 45.0, t_change = 25.0;
  std::vector<io::ImuSample> imu;
  std::vector<io::WheelSample> wheels;
  std::copy_if(sim.imu.begin(), sim.imu.end(), std::back_inserter(imu),
               [&](const auto& s) { return s.time_s <= t_end; });
  std::copy_if(sim.wheels.begin(), sim.wheels.end(), std::back_inserter(wheels),
               [&](const auto& s) { return s.time_s <= t_end; });
  std::vector<HeadingMeasurement> fixes, changed;
  for (const auto& h : sim.fixes) {
    if (h.time_s > t_end) continue;
    fixes.push_back(h);
    if (h.time_s <= t_change) {
      changed.push_back(h);
    } else if (static_cast<int>(h.time_s) % 3 != 0) {  // some dropped, the rest 0.5 deg off
      auto c = h;
      c.heading_deg = io::Wrap360_deg(c.heading_deg + 0.5);
      changed.push_back(c);
    }
  }
  for (const int lag : {0, 20}) {
    auto o = sim.SmootherOptions();
    o.batch = false;
    o.window_steps = 40;
    o.window_advance_steps = 1;
    o.output_lag_steps = lag;
    const auto a = GaoSmoother(o).Run(imu, wheels, fixes);
    const auto b = GaoSmoother(o).Run(imu, wheels, changed);
    ASSERT_TRUE(a.summary.usable) << a.summary.BriefReport();
    ASSERT_TRUE(b.summary.usable) << b.summary.BriefReport();
    ASSERT_EQ(a.states.size(), b.states.size());
    const double lag_s = lag * o.step_s;
    int same = 0, differ = 0;
    double sum2 = 0.0;
    for (std::size_t k = 0; k < a.states.size(); ++k) {
      const auto& sa = a.states[k];
      const double err = io::AngleDiff_deg(sa.heading_deg, sim.TrueHeadingDeg(sa.time_s));
      sum2 += err * err;
      if (sa.time_s + lag_s < t_change - 1e-6) {
        // Not bit for bit: two runs on the same data differ in the last
        // bits (the sparse linear algebra), far below this tolerance.
        EXPECT_NEAR(sa.heading_deg, b.states[k].heading_deg, 1e-9) << sa.time_s;
        EXPECT_NEAR(sa.sigma_heading_deg, b.states[k].sigma_heading_deg, 1e-9) << sa.time_s;
        ++same;
      } else if (sa.time_s > t_change + 2.0 &&
                 std::abs(sa.heading_deg - b.states[k].heading_deg) > 1e-3) {
        ++differ;
      }
    }
    const double rmse = std::sqrt(sum2 / static_cast<double>(a.states.size()));
    std::printf("lag %d steps: heading RMSE %.4f deg (fix sigma %.2f)\n", lag, rmse,
                sim.fix_sigma_deg);
    EXPECT_GT(same, 200);
    EXPECT_GT(differ, 100);  // the later fixes do matter
    EXPECT_LT(rmse, 0.5 * sim.fix_sigma_deg);
  }
}

TEST(GaoCausal, LagMustFitTheWindow) {
  GaoSmoother::Options o;
  o.batch = false;
  o.window_steps = 40;
  o.window_advance_steps = 10;
  o.output_lag_steps = 32;  // lag + advance <= window + 1
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  o.output_lag_steps = 31;
  EXPECT_TRUE(o.IsValid(&why)) << why;
}

}  // namespace
}  // namespace dualheading::nav
