// GyroModel: the z-angle integration is exact for each time-stamp convention,
// and `fuse` (GaoSmoother) and `solve --imu` (GyroHeadingPredictor) read one
// IMU file the same way with their defaults (issue 15: they used to integrate
// each sample in opposite directions).
#include "dualheading/nav/sensors/gyro_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "dualheading/io/angles.h"
#include "dualheading/io/constants.h"
#include "dualheading/io/csv/imu_csv.h"
#include "dualheading/io/scenario.h"
#include "dualheading/nav/fusion/gao_smoother.h"
#include "dualheading/nav/fusion/gyro_heading_predictor.h"
#include "dualheading/nav/fusion/smc_navigator.h"
#include "nav/fusion/gao_simulation_fixture.h"
#include "test_paths.h"

namespace dualheading::nav {
namespace {

// Rate w(t) = 0.1 + 0.02 k on the k-th interval between stamps 0.005 k: the
// sample carrying interval k's rate is stamped at its end, start or middle.
TEST(GyroModel, IntegrationIsExactForEachStampConvention) {
  const double dt = 0.005;
  const int n = 400;
  const auto rate = [](int k) { return 0.1 + 0.02 * (k % 7); };
  std::vector<double> truth(n + 1, 0.0);  // angle at the interval boundaries k dt
  for (int k = 0; k < n; ++k) truth[k + 1] = truth[k] + rate(k) * dt;
  for (const auto stamp : {GyroModel::Stamp::kEnd, GyroModel::Stamp::kStart}) {
    std::vector<double> t(n), w(n);
    for (int i = 0; i < n; ++i) {
      // kEnd: sample i closes interval i-1; kStart: it opens interval i.
      t[i] = i * dt;
      w[i] = stamp == GyroModel::Stamp::kEnd ? rate(std::max(i - 1, 0)) : rate(i);
    }
    const auto theta = CumulativeZAngle_rad(t, w, stamp);
    for (int i = 1; i < n; ++i)
      ASSERT_NEAR(theta[i], truth[i], 1e-12) << GyroStampName(stamp) << " " << i;
    // The other convention is a sample of motion off.
    const auto wrong = CumulativeZAngle_rad(
        t, w, stamp == GyroModel::Stamp::kEnd ? GyroModel::Stamp::kStart : GyroModel::Stamp::kEnd);
    double worst = 0.0;
    for (int i = 1; i < n; ++i) worst = std::max(worst, std::abs(wrong[i] - truth[i]));
    EXPECT_GT(worst, 1e-4);
  }
  // Middle stamps of a linearly changing rate: the trapezoid is exact.
  std::vector<double> t(n), w(n);
  for (int i = 0; i < n; ++i) {
    t[i] = i * dt;
    w[i] = 0.3 + 2.0 * t[i];
  }
  const auto theta = CumulativeZAngle_rad(t, w, GyroModel::Stamp::kMiddle);
  EXPECT_NEAR(theta[n - 1], 0.3 * t[n - 1] + t[n - 1] * t[n - 1], 1e-12);
}

TEST(GyroModel, StampNamesRoundTripAndOptionsAreChecked) {
  for (const auto s :
       {GyroModel::Stamp::kEnd, GyroModel::Stamp::kStart, GyroModel::Stamp::kMiddle}) {
    GyroModel::Stamp back = GyroModel::Stamp::kEnd;
    ASSERT_TRUE(ParseGyroStamp(GyroStampName(s), &back));
    EXPECT_EQ(back, s);
  }
  GyroModel::Stamp s;
  EXPECT_FALSE(ParseGyroStamp("centre", &s));
  GyroModel m;
  std::string why;
  EXPECT_TRUE(m.IsValid(&why)) << why;
  m.turn_on_bias_sigma_dps = 0.0;
  EXPECT_FALSE(m.IsValid(&why));
  EXPECT_NE(why.find("turn_on_bias_sigma_dps"), std::string::npos);
}

// One IMU CSV (end-of-interval stamps, the format's convention), read by
// io::ImuCsv and integrated by both commands' estimators with their default
// options: the same heading change, the true one.
TEST(GyroModel, FuseAndSolveImuReadTheSameFileTheSameWay) {
  test::GaoSimulation sim;
  sim.arw_mdps_rthz = 1e-6;  // noise-free and unbiased: only the integration differs
  sim.gyro_bias_dps = 0.0;
  sim.Generate();
  const std::string path = test::TmpPath("gyro_model_same_file.csv");
  ASSERT_TRUE(io::ImuCsv::Write(path, sim.imu, io::ImuCsv::GyroUnit::kRadps));
  const auto imu = io::ImuCsv::Read(path);

  GaoSmoother::Options so;  // defaults, as `fuse` without gyro options
  so.wheel_circumference_m = sim.wheel_circumference_m;
  so.ticks_per_revolution = sim.ticks_per_revolution;
  so.compute_covariance = false;
  HeadingMeasurement fix;
  fix.time_s = 1.0;
  fix.heading_deg = sim.TrueHeadingDeg(1.0);
  fix.sigma_deg = 0.1;
  fix.status = HeadingMeasurement::Status::kFixed;
  const auto r = GaoSmoother(so).Run(imu, sim.wheels, {fix});
  ASSERT_TRUE(r.summary.usable) << r.summary.BriefReport();
  const GyroHeadingPredictor p(GyroHeadingPredictorOptions{}, imu);  // `solve --imu` defaults

  const auto state_at = [&](double t) {
    for (const auto& s : r.states)
      if (std::abs(s.time_s - t) < 1e-6) return s;
    ADD_FAILURE() << "no state at " << t;
    return r.states.front();
  };
  for (const auto& [a, b] : {std::pair{40.0, 41.0}, {60.0, 90.0}, {100.0, 200.0}}) {
    double predictor_deg = 0.0;
    ASSERT_TRUE(p.HeadingChange(a, b, 0.0, &predictor_deg));
    const double smoother_deg = io::AngleDiff_deg(state_at(b).heading_deg, state_at(a).heading_deg);
    const double truth_deg = io::AngleDiff_deg(sim.TrueHeadingDeg(b), sim.TrueHeadingDeg(a));
    EXPECT_NEAR(smoother_deg, predictor_deg, 1e-4) << a << ".." << b;
    EXPECT_NEAR(predictor_deg, truth_deg, 1e-3) << a << ".." << b;
  }
}

// One source of the Table I gyro: the estimators' defaults (GyroModel{} for
// the z axis, SmcNavigator's three axes) and the simulated IMU's defaults
// agree, so a simulated run is solved with the noise it was made with.
TEST(GyroModel, TableIDefaultsAreOneSource) {
  const auto axes = TableIGyroAxes();
  const GyroModel z;
  EXPECT_EQ(axes[2].arw_mdps_rthz, z.arw_mdps_rthz);
  EXPECT_EQ(axes[2].bis_dph, z.bis_dph);
  const io::ScenarioImu sim;
  const SmcNavigator::Options smc;
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(axes[j].arw_mdps_rthz, sim.gyro_arw_mdps_rthz[j]) << j;
    EXPECT_EQ(axes[j].bis_dph, sim.gyro_bis_dph[j]) << j;
    EXPECT_EQ(axes[j].bias_correlation_time_s, sim.gyro_bias_correlation_s) << j;
    EXPECT_EQ(smc.gyro[j].arw_mdps_rthz, axes[j].arw_mdps_rthz) << j;
    EXPECT_EQ(smc.gyro[j].bis_dph, axes[j].bis_dph) << j;
  }
  EXPECT_EQ(axes[0].arw_mdps_rthz, 2.06);
  EXPECT_EQ(axes[1].bis_dph, 0.68);
}

}  // namespace
}  // namespace dualheading::nav
