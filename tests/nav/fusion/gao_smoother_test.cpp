// GaoSmoother on a synthetic drive (gao_simulation_fixture.h): fused heading
// accuracy, growth through a 60 s fix gap, bias estimation, standstill
// alignment and the consistency of the reported sigma, in batch and
// sliding-window mode.
#include "dualheading/nav/fusion/gao_smoother.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "dualheading/io/angles.h"
#include "nav/fusion/gao_simulation_fixture.h"

namespace dualheading::nav {
namespace {

struct Metrics {
  double rmse_deg = 0.0;
  double max_gap_err_deg = 0.0;
  double max_gap_ratio_to_sigma = 0.0;      // |err| / smoother sigma, worst in the gap
  double max_gap_ratio_to_predicted = 0.0;  // |err| / hypot(sigma_edge, N sqrt(tau))
  double sigma_mid_gap_deg = 0.0;
  double sigma_with_fixes_deg = 0.0;  // median outside the gap
  double sigma_gap_edge_deg = 0.0;    // at the last fix before the gap
  double within_2sigma = 0.0;
  double mean_bias_dps = 0.0;
};

Metrics Evaluate(const test::GaoSimulation& sim, const GaoSmoother::Result& r) {
  Metrics m;
  const double n_dps_rts = sim.arw_mdps_rthz * 1e-3;
  double sum2 = 0.0, sum_b = 0.0;
  int within = 0, n = 0;
  std::vector<double> sig_out;
  double sigma_edge_begin = 0.0, sigma_edge_end = 0.0;
  for (const auto& s : r.states) {
    if (s.time_s <= sim.gap_begin_s - 1.0) sigma_edge_begin = s.sigma_heading_deg;
    if (s.time_s >= sim.gap_end_s && sigma_edge_end == 0.0) sigma_edge_end = s.sigma_heading_deg;
  }
  for (const auto& s : r.states) {
    const double err = io::AngleDiff_deg(s.heading_deg, sim.TrueHeadingDeg(s.time_s));
    sum2 += err * err;
    sum_b += s.gyro_bias_dps;
    ++n;
    if (std::abs(err) <= 2.0 * s.sigma_heading_deg) ++within;
    const double gb = sim.gap_begin_s - 1.0, ge = sim.gap_end_s;
    if (s.time_s > gb && s.time_s < ge) {
      m.max_gap_err_deg = std::max(m.max_gap_err_deg, std::abs(err));
      m.max_gap_ratio_to_sigma =
          std::max(m.max_gap_ratio_to_sigma, std::abs(err) / s.sigma_heading_deg);
      const double tau = std::min(s.time_s - gb, ge - s.time_s);
      const double edge = s.time_s - gb < ge - s.time_s ? sigma_edge_begin : sigma_edge_end;
      const double predicted = std::hypot(edge, n_dps_rts * std::sqrt(tau));
      m.max_gap_ratio_to_predicted =
          std::max(m.max_gap_ratio_to_predicted, std::abs(err) / predicted);
      if (std::abs(s.time_s - 0.5 * (gb + ge)) < 0.05) m.sigma_mid_gap_deg = s.sigma_heading_deg;
    } else {
      sig_out.push_back(s.sigma_heading_deg);
    }
  }
  std::nth_element(sig_out.begin(), sig_out.begin() + sig_out.size() / 2, sig_out.end());
  m.sigma_with_fixes_deg = sig_out[sig_out.size() / 2];
  m.sigma_gap_edge_deg = sigma_edge_begin;
  m.rmse_deg = std::sqrt(sum2 / n);
  m.within_2sigma = static_cast<double>(within) / n;
  m.mean_bias_dps = sum_b / n;
  std::printf(
      "rmse %.4f deg, gap max err %.4f deg (%.2f sigma, %.2f x predicted), sigma mid-gap %.4f vs "
      "%.4f at the gap edge (%.4f median with fixes), within 2 sigma %.1f%%, bias %.5f dps (truth "
      "%.5f)\n",
      m.rmse_deg, m.max_gap_err_deg, m.max_gap_ratio_to_sigma, m.max_gap_ratio_to_predicted,
      m.sigma_mid_gap_deg, m.sigma_gap_edge_deg, m.sigma_with_fixes_deg, 100 * m.within_2sigma,
      m.mean_bias_dps, sim.gyro_bias_dps);
  std::printf("%s\n", r.summary.BriefReport().c_str());
  return m;
}

class GaoSmootherTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim_ = new test::GaoSimulation();
    sim_->Generate();
  }
  static void TearDownTestSuite() { delete sim_; }
  static test::GaoSimulation* sim_;
};
test::GaoSimulation* GaoSmootherTest::sim_ = nullptr;

void ExpectGoodFusion(const test::GaoSimulation& sim, const GaoSmoother::Result& r) {
  ASSERT_TRUE(r.summary.usable) << r.summary.BriefReport();
  ASSERT_EQ(r.states.size(), 2951u);
  const Metrics m = Evaluate(sim, r);
  EXPECT_LT(m.rmse_deg, sim.fix_sigma_deg);
  EXPECT_LE(m.max_gap_ratio_to_predicted, 3.0);
  EXPECT_LE(m.max_gap_ratio_to_sigma, 3.0);
  EXPECT_GT(m.sigma_mid_gap_deg, m.sigma_gap_edge_deg);  // the gap is visible in sigma
  EXPECT_NEAR(m.mean_bias_dps / sim.gyro_bias_dps, 1.0, 0.03);
  // The default bias random walk is wider than the constant truth bias, so
  // sigma may be conservative here; the two-sided check is in
  // SigmaIsConsistentOverSeeds with a model matching the simulation.
  EXPECT_GE(m.within_2sigma, 0.85);
  EXPECT_EQ(r.summary.standstill_segments, 3);
  EXPECT_TRUE(r.summary.aligned_at_standstill);
  EXPECT_NEAR(r.summary.alignment_bias_dps / sim.gyro_bias_dps, 1.0, 0.05);
  EXPECT_NEAR(r.summary.alignment_roll_deg, 0.0, 0.1);
  EXPECT_NEAR(r.summary.alignment_pitch_deg, 0.0, 0.1);
}

TEST_F(GaoSmootherTest, BatchFusesGyroOdometryAndFixes) {
  const auto r = GaoSmoother(sim_->SmootherOptions()).Run(sim_->imu, sim_->wheels, sim_->fixes);
  ExpectGoodFusion(*sim_, r);
  EXPECT_EQ(r.summary.solves, 1);
  EXPECT_EQ(r.summary.heading_fixes_used, static_cast<int>(sim_->fixes.size()));
  // Dead-reckoned track: the start is the origin; the middle-wheel distance
  // matches the truth within the tick quantisation.
  EXPECT_NEAR(r.states.front().east_m, 0.0, 1e-6);
  EXPECT_NEAR(r.states.front().north_m, 0.0, 1e-6);
  double len = 0.0;
  for (std::size_t k = 1; k < r.states.size(); ++k)
    len += std::hypot(r.states[k].east_m - r.states[k - 1].east_m,
                      r.states[k].north_m - r.states[k - 1].north_m);
  EXPECT_NEAR(len, sim_->fine_dist.back(), 0.05);
  // Standing still is flagged in the stop.
  const auto& mid_stop = r.states[2250];  // t = 225 s
  EXPECT_TRUE(mid_stop.standstill);
  EXPECT_FALSE(r.states[1000].standstill);
}

TEST_F(GaoSmootherTest, SlidingWindowFusesToo) {
  auto o = sim_->SmootherOptions();
  o.batch = false;
  const auto r = GaoSmoother(o).Run(sim_->imu, sim_->wheels, sim_->fixes);
  ExpectGoodFusion(*sim_, r);
  EXPECT_GT(r.summary.solves, 30);
}

TEST_F(GaoSmootherTest, WithoutFixesOnlyRelativeHeadingAndSaysSo) {
  const auto r = GaoSmoother(sim_->SmootherOptions()).Run(sim_->imu, sim_->wheels, {});
  ASSERT_TRUE(r.summary.usable);
  EXPECT_NE(r.summary.message.find("no usable heading fixes"), std::string::npos);
  // The heading change is still right: the standstill alignment removed the bias.
  const double d_est = io::AngleDiff_deg(r.states[2000].heading_deg, r.states[0].heading_deg);
  const double d_true = io::AngleDiff_deg(sim_->TrueHeadingDeg(200.0), sim_->TrueHeadingDeg(0.0));
  EXPECT_NEAR(d_est, d_true, 0.2);
}

TEST_F(GaoSmootherTest, GrossFixOutlierIsDownWeighted) {
  auto fixes = sim_->fixes;
  fixes[50].heading_deg = io::Wrap360_deg(fixes[50].heading_deg + 20.0);
  const auto r = GaoSmoother(sim_->SmootherOptions()).Run(sim_->imu, sim_->wheels, fixes);
  ASSERT_TRUE(r.summary.usable);
  const double err = io::AngleDiff_deg(r.states[510].heading_deg, sim_->TrueHeadingDeg(51.0));
  EXPECT_LT(std::abs(err), 0.3);
}

// ~95% of steps within 2 sigma when the model matches the truth (constant
// bias: a very long bias correlation time). Heading errors are strongly
// correlated along one run, so the fraction is pooled over several seeds.
class GaoConsistency : public ::testing::TestWithParam<bool> {};

TEST_P(GaoConsistency, SigmaIsConsistentOverSeeds) {
  int within = 0, total = 0;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    test::GaoSimulation sim;
    sim.seed = seed;
    sim.Generate();
    auto o = sim.SmootherOptions();
    o.gyro.bias_correlation_time_s = 1e6;
    o.batch = GetParam();
    const auto r = GaoSmoother(o).Run(sim.imu, sim.wheels, sim.fixes);
    ASSERT_TRUE(r.summary.usable);
    int w = 0;
    for (const auto& s : r.states) {
      const double err = io::AngleDiff_deg(s.heading_deg, sim.TrueHeadingDeg(s.time_s));
      if (std::abs(err) <= 2.0 * s.sigma_heading_deg) ++w;
    }
    std::printf("seed %u: %.1f%% within 2 sigma\n", seed, 100.0 * w / r.states.size());
    within += w;
    total += static_cast<int>(r.states.size());
  }
  const double frac = static_cast<double>(within) / total;
  std::printf("%s pooled: %.1f%% within 2 sigma\n", GetParam() ? "batch" : "window", 100 * frac);
  EXPECT_GE(frac, 0.85);
  EXPECT_LE(frac, 0.995);
}
INSTANTIATE_TEST_SUITE_P(BatchAndWindow, GaoConsistency, ::testing::Bool());

TEST_F(GaoSmootherTest, BaselineYawOffsetMapsFixesToTheVehicleFrame) {
  // Antennas mounted across the vehicle: the baseline points 90 deg right.
  auto fixes = sim_->fixes;
  for (auto& f : fixes) f.heading_deg = io::Wrap360_deg(f.heading_deg + 90.0);
  auto o = sim_->SmootherOptions();
  o.baseline_yaw_offset_deg = 90.0;
  const auto r = GaoSmoother(o).Run(sim_->imu, sim_->wheels, fixes);
  ASSERT_TRUE(r.summary.usable);
  EXPECT_LT(std::abs(io::AngleDiff_deg(r.states[1000].heading_deg, sim_->TrueHeadingDeg(100.0))),
            0.1);
}

TEST_F(GaoSmootherTest, PositionFixesAnchorTrackAndEstimateWheelScale) {
  // Wheels read 1.5% long; GNSS positions (sigma 0.5 m, 1 Hz) fix the scale.
  auto o = sim_->SmootherOptions();
  o.wheel_circumference_m *= 1.015;
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 0.5);
  std::vector<PositionMeasurement> pos;
  for (double t = 0.5; t < sim_->duration_s; t += 1.0)
    pos.push_back({t, sim_->TrueEast(t) + g(rng), sim_->TrueNorth(t) + g(rng), 0.5});
  const auto r = GaoSmoother(o).Run(sim_->imu, sim_->wheels, sim_->fixes, pos);
  ASSERT_TRUE(r.summary.usable) << r.summary.BriefReport();
  EXPECT_EQ(r.summary.position_fixes_used, static_cast<int>(pos.size()));
  EXPECT_NEAR(r.summary.odometry_scale, 1.0 / 1.015, 0.002);
  double max_err = 0.0;
  for (const auto& s : r.states)
    max_err = std::max(max_err, std::hypot(s.east_m - sim_->TrueEast(s.time_s),
                                           s.north_m - sim_->TrueNorth(s.time_s)));
  std::printf("scale %.5f (truth %.5f), max position error %.3f m\n", r.summary.odometry_scale,
              1.0 / 1.015, max_err);
  EXPECT_LT(max_err, 0.5);
}

TEST_F(GaoSmootherTest, AlignmentPitchAndRollSigns) {
  // Standing nose up 2 deg and right side down 1 deg (x forward, y left, z up).
  const double pitch = 2.0 * io::kDegToRad, roll = 1.0 * io::kDegToRad, g = 9.80665;
  auto imu = sim_->imu;
  for (auto& s : imu)
    s.accel_mps2 = g * Eigen::Vector3d(std::sin(pitch), std::cos(pitch) * std::sin(roll),
                                       std::cos(pitch) * std::cos(roll));
  const auto r = GaoSmoother(sim_->SmootherOptions()).Run(imu, sim_->wheels, sim_->fixes);
  ASSERT_TRUE(r.summary.aligned_at_standstill);
  EXPECT_NEAR(r.summary.alignment_pitch_deg, 2.0, 1e-9);
  EXPECT_NEAR(r.summary.alignment_roll_deg, 1.0, 1e-9);
  // The same attitude seen by a z-down (x forward, y right) IMU.
  for (auto& s : imu) {
    s.accel_mps2.y() = -s.accel_mps2.y();
    s.accel_mps2.z() = -s.accel_mps2.z();
    s.gyro_radps.y() = -s.gyro_radps.y();
    s.gyro_radps.z() = -s.gyro_radps.z();
  }
  auto o = sim_->SmootherOptions();
  o.gyro.z_up = false;
  const auto d = GaoSmoother(o).Run(imu, sim_->wheels, sim_->fixes);
  ASSERT_TRUE(d.summary.aligned_at_standstill);
  EXPECT_NEAR(d.summary.alignment_pitch_deg, 2.0, 1e-9);
  EXPECT_NEAR(d.summary.alignment_roll_deg, 1.0, 1e-9);
}

TEST(GaoSmoother, RejectsBadInput) {
  GaoSmoother::Options o;
  o.step_s = 0.0;
  const auto r = GaoSmoother(o).Run({}, {}, {});
  EXPECT_FALSE(r.summary.usable);
  EXPECT_NE(r.summary.message.find("step_s"), std::string::npos);
  const auto r2 = GaoSmoother().Run({}, {}, {});
  EXPECT_FALSE(r2.summary.usable);
  EXPECT_FALSE(r2.summary.message.empty());
}

}  // namespace
}  // namespace dualheading::nav
