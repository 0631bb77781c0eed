// WheelCalibration: on the simulated paper loop (solver::VehicleTrajectory,
// 50 Hz rear-wheel ticks, 1 Hz reference-point positions) the circumference
// the ticks were made with is recovered to < 0.1 %, also with centimetre
// position noise, a grade and an injected GNSS outlier; no motion or no
// overlap is refused with a reason.
#include "dualheading/nav/sensors/wheel_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dualheading/solver/sim/trajectory.h"

namespace dualheading::nav {
namespace {

constexpr double kTow0 = 201600.0;

struct Drive {
  std::vector<io::WheelSample> wheels;
  std::vector<io::PositionRecord> positions;
};

Drive Simulate(double circumference_m, double position_noise_m, double grade = 0.0,
               double position_rate_hz = 1.0) {
  io::ScenarioVehicle vehicle;  // the paper's loop
  vehicle.start_wait_s = 5.0;
  vehicle.grade_amplitude = grade;
  const solver::VehicleTrajectory traj(vehicle, 80.0);
  EXPECT_TRUE(traj.ok()) << traj.message();
  io::ScenarioWheels w;
  w.circumference_m = circumference_m;
  w.ticks_per_revolution = 1000.0;
  const double duration = traj.duration_s() + 5.0;
  Drive d;
  d.wheels = solver::SimulateWheels(traj, w, kTow0, duration);
  std::mt19937 rng(17);
  std::normal_distribution<double> g(0.0, position_noise_m);
  for (int k = 0; k <= static_cast<int>(duration * position_rate_hz); ++k) {
    const double t = k / position_rate_hz;
    io::PositionRecord p;
    p.time_s = kTow0 + t;
    p.tow_s = p.time_s;
    p.pos_m = traj.StateAt(t).pos_enu_m;
    if (position_noise_m > 0.0) p.pos_m += Eigen::Vector3d(g(rng), g(rng), g(rng));
    d.positions.push_back(p);
  }
  return d;
}

TEST(WheelCalibration, RecoversCircumferenceOnThePaperLoop) {
  const double truth = 1.953;
  const Drive d = Simulate(truth, 0.0);
  const auto r = WheelCalibration().Estimate(d.wheels, d.positions);
  const auto& s = r.summary;
  ASSERT_TRUE(s.usable) << s.message;
  std::printf("%s\nrelative error %.2e\n", s.BriefReport().c_str(),
              (s.circumference_m - truth) / truth);
  EXPECT_LT(std::abs(s.circumference_m - truth) / truth, 1e-3);
  EXPECT_GT(s.distance_m, 1200.0);  // most of the 1600 m loop
  EXPECT_GE(s.segments_used, 20);
  EXPECT_GT(s.sigma_m, 0.0);
  EXPECT_LT(s.sigma_m, 1e-3);
  // The standstills (5 s at start and end, two stops) are not in any segment.
  for (const auto& seg : r.segments) {
    EXPECT_GT(seg.t_begin_s, kTow0 + 5.0);
    EXPECT_GT(seg.revolutions, 0.0);
  }
}

TEST(WheelCalibration, NoisyPositionsGradeAndAnOutlier) {
  const double truth = 2.07;
  Drive d = Simulate(truth, 0.02, /*grade=*/0.03);
  // Multipath: an 8 m position jump for 3 epochs (breaks the segments there).
  for (int k = 60; k < 63; ++k) d.positions[k].pos_m.x() += 8.0;
  // Wheel spin: 15 % extra ticks from 100 s to 115 s, a segment outlier.
  long long base_l = 0, base_r = 0, extra_l = 0, extra_r = 0;
  for (auto& w : d.wheels) {
    const double t = w.time_s - kTow0;
    if (t < 100.0) {
      base_l = w.left_ticks, base_r = w.right_ticks;
    } else if (t <= 115.0) {
      extra_l = static_cast<long long>(0.15 * (w.left_ticks - base_l));
      extra_r = static_cast<long long>(0.15 * (w.right_ticks - base_r));
    }
    if (t >= 100.0) w.left_ticks += extra_l, w.right_ticks += extra_r;
  }
  const auto r = WheelCalibration().Estimate(d.wheels, d.positions);
  const auto& s = r.summary;
  ASSERT_TRUE(s.usable) << s.message;
  std::printf("%s\nrelative error %.2e\n", s.BriefReport().c_str(),
              (s.circumference_m - truth) / truth);
  EXPECT_LT(std::abs(s.circumference_m - truth) / truth, 1e-3);
  EXPECT_GE(s.segments_rejected, 1);
  // The estimate is within a few sigma of the truth (sigma is not optimistic
  // by orders of magnitude).
  EXPECT_LT(std::abs(s.circumference_m - truth), 5.0 * s.sigma_m + 1e-4);

  // Without outlier rejection the jump pulls the estimate off.
  WheelCalibration::Options o;
  o.outlier_threshold = 1e9;
  const auto raw = WheelCalibration(o).Estimate(d.wheels, d.positions).summary;
  ASSERT_TRUE(raw.usable);
  EXPECT_GT(std::abs(raw.circumference_m - truth), std::abs(s.circumference_m - truth));
}

TEST(WheelCalibration, ArcCorrectionMattersOnSparsePositions) {
  // 0.2 Hz positions: 30 m chords, corners cut by far more than 0.1 %.
  const double truth = 2.0;
  const Drive d = Simulate(truth, 0.0, 0.0, 0.2);
  WheelCalibration::Options o;
  o.max_position_gap_s = 6.0;
  o.segment_length_m = 150.0;
  o.min_segment_length_m = 60.0;
  const auto s = WheelCalibration(o).Estimate(d.wheels, d.positions).summary;
  ASSERT_TRUE(s.usable) << s.message;
  std::printf("0.2 Hz: %s\n", s.BriefReport().c_str());
  EXPECT_LT(std::abs(s.circumference_m - truth) / truth, 2e-3);
}

TEST(WheelCalibration, MetreNoiseNeedsSigmaAndLongerChords) {
  const double truth = 1.98;
  const Drive d = Simulate(truth, 0.5);  // per axis, about single-point level
  const auto naive = WheelCalibration().Estimate(d.wheels, d.positions).summary;
  WheelCalibration::Options o;
  o.position_sigma_m = 0.5;
  o.min_chord_m = 20.0;
  const auto s = WheelCalibration(o).Estimate(d.wheels, d.positions).summary;
  ASSERT_TRUE(naive.usable);
  ASSERT_TRUE(s.usable) << s.message;
  std::printf("0.5 m noise: naive %+.3f %%, corrected %+.3f %% (sigma %.3f %%)\n",
              100 * (naive.circumference_m - truth) / truth,
              100 * (s.circumference_m - truth) / truth, 100 * s.sigma_m / truth);
  EXPECT_GT(naive.circumference_m - truth, 0.01 * truth);  // chords lengthened by noise
  EXPECT_LT(std::abs(s.circumference_m - truth), 3.0 * s.sigma_m);
  EXPECT_LT(std::abs(s.circumference_m - truth) / truth, 0.01);
}

TEST(WheelCalibration, StandstillIsRefused) {
  std::vector<io::WheelSample> wheels;
  std::vector<io::PositionRecord> positions;
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 0.5);  // GNSS jitter while parked
  for (int k = 0; k < 300 * 50; ++k) wheels.push_back({kTow0 + k / 50.0, 7, 9});
  for (int k = 0; k < 300; ++k) {
    io::PositionRecord p;
    p.time_s = kTow0 + k;
    p.pos_m = Eigen::Vector3d(g(rng), g(rng), g(rng));
    positions.push_back(p);
  }
  const auto s = WheelCalibration().Estimate(wheels, positions).summary;
  EXPECT_FALSE(s.usable);
  EXPECT_NE(s.message.find("no motion"), std::string::npos) << s.message;
}

TEST(WheelCalibration, DisjointTimesAndBadOptionsAreRefused) {
  Drive d = Simulate(2.0, 0.0);
  for (auto& p : d.positions) p.time_s += 604800.0;  // a week later
  const auto s = WheelCalibration().Estimate(d.wheels, d.positions).summary;
  EXPECT_FALSE(s.usable);
  EXPECT_NE(s.message.find("overlap"), std::string::npos) << s.message;
  WheelCalibration::Options o;
  o.ticks_per_revolution = 0.0;
  EXPECT_FALSE(WheelCalibration(o).Estimate(d.wheels, d.positions).summary.usable);
  EXPECT_FALSE(WheelCalibration().Estimate({}, {}).summary.usable);
}

}  // namespace
}  // namespace dualheading::nav
