// GyroHeadingPredictor: the integrated z rate is the heading change (both
// axis conventions, both sample conventions), the standstill bias is found,
// the sigma is eq. 2's heading variance (its integral is nav::ErrorBudget's
// sigma_pos_gyro_m) and is consistent over a Monte-Carlo of noisy gyros,
// IMU gaps make a prediction unavailable, and fixes make the bias observable.
#include "dualheading/nav/fusion/gyro_heading_predictor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "dualheading/io/angles.h"
#include "dualheading/io/constants.h"
#include "dualheading/nav/fusion/error_budget.h"

namespace dualheading::nav {
namespace {

using io::kDegToRad;

// Clockwise heading [deg] at t of the synthetic drive: standing until 10 s,
// then turning with a slowly varying rate.
double TrueHeadingDeg(double t) {
  if (t <= 10.0) return 30.0;
  const double u = t - 10.0;
  return 30.0 + 20.0 * u / 10.0 - 40.0 * (1.0 - std::cos(2.0 * io::kPi * u / 40.0));
}

struct Log {
  std::vector<io::ImuSample> imu;
};

// 200 Hz z-up gyro: each sample the mean clockwise rate over the interval
// before it (negated: z up), plus bias and white noise of ARW N.
Log MakeLog(double duration_s, double bias_dps, double arw_mdps_rthz, unsigned seed,
            double t0 = 1000.0, bool z_up = true) {
  Log log;
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const double hz = 200.0, dt = 1.0 / hz;
  const double white = arw_mdps_rthz * 1e-3 * std::sqrt(hz) * kDegToRad;
  const double s = z_up ? -1.0 : 1.0;
  for (int i = 0; i * dt <= duration_s + 1e-9; ++i) {
    const double t = i * dt;
    io::ImuSample x;
    x.time_s = t0 + t;
    const double cw_dps = i == 0 ? 0.0 : (TrueHeadingDeg(t) - TrueHeadingDeg(t - dt)) / dt;
    x.gyro_radps.z() = (s * cw_dps + bias_dps) * kDegToRad + white * g(rng);
    x.accel_mps2.z() = 9.81;
    log.imu.push_back(x);
  }
  return log;
}

TEST(GyroHeadingPredictorTest, OptionsValidated) {
  GyroHeadingPredictorOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.gyro.arw_mdps_rthz = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = GyroHeadingPredictorOptions();
  o.max_sample_gap_s = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
}

TEST(GyroHeadingPredictorTest, NoiseFreeChangeIsTheTrueChangeForBothAxisConventions) {
  for (bool z_up : {true, false}) {
    GyroHeadingPredictorOptions o;
    o.gyro.z_up = z_up;
    const GyroHeadingPredictor p(o, MakeLog(60.0, 0.0, 0.0, 1, 1000.0, z_up).imu);
    double change = 0.0;
    ASSERT_TRUE(p.HeadingChange(1012.3, 1047.9, 0.0, &change));
    EXPECT_NEAR(change, TrueHeadingDeg(47.9) - TrueHeadingDeg(12.3), 1e-6) << z_up;
    // The other sample convention is off by one sample of motion.
    o.gyro.stamp = GyroModel::Stamp::kStart;
    const GyroHeadingPredictor q(o, MakeLog(60.0, 0.0, 0.0, 1, 1000.0, z_up).imu);
    ASSERT_TRUE(q.HeadingChange(1012.3, 1047.9, 0.0, &change));
    EXPECT_GT(std::abs(change - (TrueHeadingDeg(47.9) - TrueHeadingDeg(12.3))), 1e-4);
  }
}

TEST(GyroHeadingPredictorTest, BiasIsRemovedAndStandstillFound) {
  const double bias = 0.08;  // deg/s: 4.8 deg per minute if not removed
  const GyroHeadingPredictor p(GyroHeadingPredictorOptions(), MakeLog(60.0, bias, 1.54, 7).imu);
  const auto st = p.DetectInitialStandstill();
  ASSERT_TRUE(st.ok) << st.message;
  EXPECT_DOUBLE_EQ(st.begin_s, 1000.0);
  EXPECT_GT(st.end_s, 1008.5);  // the motion starts at 1010 s
  EXPECT_LE(st.end_s, 1010.0);
  EXPECT_NEAR(st.bias_dps, bias, 4.0 * st.sigma_dps);
  EXPECT_NEAR(st.sigma_dps, 1.54e-3 / std::sqrt(st.end_s - st.begin_s), 1e-9);
  double with = 0.0, without = 0.0;
  ASSERT_TRUE(p.HeadingChange(1010.0, 1050.0, st.bias_dps, &with));
  ASSERT_TRUE(p.HeadingChange(1010.0, 1050.0, 0.0, &without));
  const double truth = TrueHeadingDeg(50.0) - TrueHeadingDeg(10.0);
  EXPECT_LT(std::abs(with - truth), 0.02);
  EXPECT_NEAR(without - truth, -bias * 40.0, 0.02);  // z up: a positive bias turns left
}

TEST(GyroHeadingPredictorTest, NoStandstillWhenTheLogStartsMoving) {
  std::vector<io::ImuSample> imu = MakeLog(60.0, 0.0, 1.54, 3).imu;
  imu.erase(imu.begin(), imu.begin() + 2400);  // starts at 1012 s, turning
  const GyroHeadingPredictor p(GyroHeadingPredictorOptions(), imu);
  EXPECT_FALSE(p.DetectInitialStandstill().ok);
}

TEST(GyroHeadingPredictorTest, SigmaIsEquationTwosHeadingVariance) {
  GyroHeadingPredictorOptions o;
  o.min_sigma_deg = 0.0;
  o.scale_factor_sigma = 0.0;
  GyroHeadingPredictor p(o, MakeLog(400.0, 0.0, 0.0, 1).imu);
  p.SetBias(0.0, 0.001);
  p.Initialize(1020.0, 10.0, 0.3);
  const double n = 1.54e-3, b = 0.46 / std::sqrt(2.0 * std::log(2.0) / io::kPi) / 3600.0;
  for (double dt : {1.0, 10.0, 100.0, 300.0}) {
    const auto pr = p.Predict(1020.0 + dt);
    ASSERT_TRUE(pr.ok) << pr.message;
    EXPECT_NEAR(pr.sigma_gyro_deg, std::sqrt(n * n * dt + b * b * dt * dt), 1e-12);
    EXPECT_NEAR(pr.sigma_deg, std::sqrt(0.09 + n * n * dt + b * b * dt * dt + 1e-6 * dt * dt),
                1e-9);
    EXPECT_NEAR(pr.dt_s, dt, 1e-12);
  }
  // Eq. 2 is the speed times the integral of the two heading-error terms:
  // integrate each term's sigma separately (ARW only, then bias only).
  const double t = 275.0, v = 5.8;
  for (int term = 0; term < 2; ++term) {
    GyroHeadingPredictorOptions q = o;
    (term == 0 ? q.gyro.bis_dph : q.gyro.arw_mdps_rthz) = 0.0;
    const GyroHeadingPredictor pq(q, {});
    double integral_m = 0.0;
    const int steps = 20000;
    for (int i = 0; i < steps; ++i) {
      const double tau = (i + 0.5) * t / steps;
      integral_m += v * std::sqrt(pq.GyroVariance(tau)) * kDegToRad * t / steps;
    }
    ErrorBudgetInput in;
    in.gyro = q.gyro;
    in.duration_s = t;
    in.speed_mps = v;
    EXPECT_NEAR(integral_m, ErrorBudget::Compute(in).sigma_pos_gyro_m, 1e-3) << term;
  }
}

TEST(GyroHeadingPredictorTest, ScaleFactorSigmaGrowsWithTheTurnedAngle) {
  GyroHeadingPredictorOptions o;
  o.min_sigma_deg = 0.0;
  o.gyro.arw_mdps_rthz = o.gyro.bis_dph = 0.0;
  o.scale_factor_sigma = 0.01;
  GyroHeadingPredictor p(o, MakeLog(60.0, 0.0, 0.0, 1).imu);
  p.SetBias(0.0, 0.0);
  p.Initialize(1012.0, TrueHeadingDeg(12.0), 0.0);
  const auto pr = p.Predict(1047.0);
  ASSERT_TRUE(pr.ok);
  EXPECT_NEAR(pr.sigma_deg, 0.01 * std::abs(TrueHeadingDeg(47.0) - TrueHeadingDeg(12.0)), 1e-9);
  EXPECT_GT(pr.sigma_deg, 0.1);
  // Standing: no turn, no scale-factor term.
  p.Initialize(1001.0, 30.0, 0.0);
  EXPECT_NEAR(p.Predict(1009.0).sigma_deg, 0.0, 1e-12);
}

TEST(GyroHeadingPredictorTest, MountingYawGivesTheBaselineHeading) {
  GyroHeadingPredictorOptions o;
  o.mounting_yaw_deg = -2.5;
  GyroHeadingPredictor p(o, MakeLog(30.0, 0.0, 0.0, 1).imu);
  p.Initialize(1001.0, 1.0, 0.2);
  const auto pr = p.Predict(1005.0);
  ASSERT_TRUE(pr.ok);
  EXPECT_NEAR(pr.heading_deg, 30.0 - 30.0 + 1.0, 1e-9);  // standing
  EXPECT_NEAR(pr.baseline_heading_deg, 358.5, 1e-9);
}

TEST(GyroHeadingPredictorTest, GapsAndTheLogsEndMakePredictionsUnavailable) {
  std::vector<io::ImuSample> imu = MakeLog(60.0, 0.0, 1.54, 2).imu;
  imu.erase(imu.begin() + 6000, imu.begin() + 6100);  // 0.5 s missing at 1030 s
  GyroHeadingPredictor p(GyroHeadingPredictorOptions(), imu);
  p.Initialize(1020.0, 0.0, 0.2);
  EXPECT_TRUE(p.Predict(1029.9).ok);
  const auto across = p.Predict(1031.0);
  EXPECT_FALSE(across.ok);
  EXPECT_NE(across.message.find("gap"), std::string::npos) << across.message;
  EXPECT_FALSE(p.Predict(1061.0).ok);
  EXPECT_FALSE(p.Propagate(1031.0));
  EXPECT_DOUBLE_EQ(p.time_s(), 1020.0);
  p.Initialize(1031.0, 0.0, 0.2);
  EXPECT_TRUE(p.Predict(1040.0).ok);
  EXPECT_FALSE(GyroHeadingPredictor(GyroHeadingPredictorOptions(), imu).Predict(1040.0).ok);
}

// Over many noisy gyros the prediction error after 60 s of driving stays
// within its 2 sigma about 95 % of the time.
TEST(GyroHeadingPredictorTest, SigmaIsConsistentOverAMonteCarlo) {
  GyroHeadingPredictorOptions o;
  o.gyro.arw_mdps_rthz = 20.0;  // a worse gyro, so that the ARW term dominates
  o.scale_factor_sigma = 0.0;   // the simulated gyro has no scale error
  int inside = 0, runs = 200;
  double sum_z2 = 0.0;
  for (int k = 0; k < runs; ++k) {
    GyroHeadingPredictor p(o, MakeLog(75.0, 0.03, 20.0, 100 + k).imu);
    const auto st = p.DetectInitialStandstill();
    ASSERT_TRUE(st.ok);
    p.SetBias(st.bias_dps, st.sigma_dps);
    p.Initialize(1012.0, TrueHeadingDeg(12.0), 1e-6);
    const auto pr = p.Predict(1072.0);
    ASSERT_TRUE(pr.ok);
    const double z = io::AngleDiff_deg(pr.heading_deg, TrueHeadingDeg(72.0)) / pr.sigma_deg;
    sum_z2 += z * z;
    if (std::abs(z) <= 2.0) ++inside;
  }
  EXPECT_GE(inside, 0.90 * runs);
  EXPECT_LE(inside, 0.995 * runs);
  EXPECT_NEAR(sum_z2 / runs, 1.0, 0.3);
}

// A biased gyro with no standstill: fixes every second (sigma 0.3 deg) make
// the bias observable; the filter's estimate converges to it.
TEST(GyroHeadingPredictorTest, FixesMakeTheBiasObservable) {
  const double bias = 0.2;
  GyroHeadingPredictorOptions o;
  o.gyro.turn_on_bias_sigma_dps = 0.5;
  GyroHeadingPredictor p(o, MakeLog(200.0, bias, 1.54, 5).imu);
  std::mt19937 rng(9);
  std::normal_distribution<double> g(0.0, 0.3);
  p.Initialize(1000.0, TrueHeadingDeg(0.0), 0.3);
  for (double t = 1.0; t <= 200.0; t += 1.0)
    ASSERT_TRUE(p.Update(1000.0 + t, TrueHeadingDeg(t) + g(rng), 0.3));
  const double sigma_b = std::sqrt(p.covariance()(1, 1));
  EXPECT_LT(sigma_b, 0.01);
  EXPECT_NEAR(p.bias_dps(), bias, 4.0 * sigma_b);
  const auto pr = p.Predict(1200.0);
  ASSERT_TRUE(pr.ok);
  EXPECT_LT(std::abs(io::AngleDiff_deg(pr.heading_deg, TrueHeadingDeg(200.0))), 0.3);
}

}  // namespace
}  // namespace dualheading::nav
