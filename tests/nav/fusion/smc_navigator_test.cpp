// SmcNavigator on the simulated paper loop (solver::VehicleTrajectory with
// solver::SimulateImu / SimulateWheels): noise-free data reproduce the
// trajectory, noise makes the error grow with time, alignment recovers roll
// and pitch on a grade, wheel speed bounds the along-track drift.
#include "dualheading/nav/fusion/smc_navigator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dualheading/io/angles.h"
#include "dualheading/nav/experiment/paper_experiment.h"
#include "dualheading/solver/sim/trajectory.h"

namespace dualheading::nav {
namespace {

constexpr double kWait = 10.0;  // standstill before driving off

struct Drive {
  solver::VehicleTrajectory traj;
  std::vector<io::ImuSample> imu;
  std::vector<io::WheelSample> wheels;
  // integrating: nav::SimulateIntegratingImu (mean specific force over each
  // sample interval) instead of solver::SimulateImu (specific force at the instant).
  Drive(const io::ScenarioVehicle& v, const io::ScenarioImu& imu_opt, std::uint64_t seed,
        bool integrating = true)
      : traj(v, 30.0) {
    const double dur = traj.duration_s();
    imu = integrating ? SimulateIntegratingImu(traj, imu_opt, dur, seed)
                      : solver::SimulateImu(traj, imu_opt, 0.0, dur, 48.0, seed);
    wheels = solver::SimulateWheels(traj, io::ScenarioWheels{}, 0.0, dur);
  }
};

io::ScenarioVehicle Loop(double grade = 0.0) {
  io::ScenarioVehicle v;
  v.start_wait_s = kWait;
  v.grade_amplitude = grade;
  return v;
}

io::ScenarioImu NoiseFree() {
  io::ScenarioImu o;
  for (int j = 0; j < 3; ++j) o.gyro_arw_mdps_rthz[j] = o.gyro_bis_dph[j] = 0.0;
  o.accel_noise_mps2_rthz = 0.0;
  return o;
}

double HorizontalError(const solver::VehicleTrajectory& traj, const SmcNavigator::State& s) {
  const auto truth = traj.StateAt(s.time_s);
  return std::hypot(s.pos_enu_m.x() - truth.pos_enu_m.x(), s.pos_enu_m.y() - truth.pos_enu_m.y());
}

double HeadingError(const solver::VehicleTrajectory& traj, const SmcNavigator::State& s) {
  return io::AngleDiff_deg(s.heading_deg, traj.StateAt(s.time_s).heading_deg);
}

SmcNavigator::Options Integrating() {
  SmcNavigator::Options o;
  o.accel_is_preceding_mean = true;
  return o;
}

TEST(SmcNavigator, NoiseFreeDataReproduceTheLoop) {
  for (double grade : {0.0, 0.03}) {
    const Drive d(Loop(grade), NoiseFree(), 1);
    ASSERT_TRUE(d.traj.ok());
    for (bool wheels : {false, true}) {
      const auto r = SmcNavigator(Integrating())
                         .Run(d.imu, wheels ? d.wheels : std::vector<io::WheelSample>{}, 30.0);
      ASSERT_TRUE(r.summary.usable) << r.summary.BriefReport();
      double max_err = 0.0, max_head = 0.0;
      for (const auto& s : r.states) {
        max_err = std::max(max_err, HorizontalError(d.traj, s));
        max_head = std::max(max_head, std::abs(HeadingError(d.traj, s)));
      }
      const auto& end = r.states.back();
      const auto truth = d.traj.StateAt(end.time_s);
      const double end_err = (end.pos_enu_m - truth.pos_enu_m).norm();
      std::printf(
          "grade %.2f wheels %d: end error %.3f m (3-D), max horizontal %.3f m, max "
          "heading %.4f deg, path %.1f m; %s\n",
          grade, wheels, end_err, max_err, max_head, d.traj.path_length_m(),
          r.summary.BriefReport().c_str());
      EXPECT_LT(end_err, 0.1);
      EXPECT_LT(max_err, 0.2);
      EXPECT_LT(max_head, 0.01);
      EXPECT_TRUE(r.summary.aligned);
      // Alignment: roll and pitch of the standing vehicle (grade 0 at s = 0).
      EXPECT_NEAR(r.summary.alignment_roll_deg, 0.0, 1e-6);
      EXPECT_NEAR(r.summary.alignment_pitch_deg, 0.0, 1e-6);
      EXPECT_GT(r.summary.nhc_updates, 2000);
      if (wheels) {
        EXPECT_GT(r.summary.zupt_updates, 200);
      }
    }
  }
}

// The gyro stamp convention is GyroModel's (no flag of its own): the same
// rates stamped at the start of their intervals (each sample's time moved to
// its predecessor's) with Stamp::kStart give the end-stamped run's headings;
// read as end stamps they lag one sample through the corners.
TEST(SmcNavigator, GyroStampConventionIsTheGyroModels) {
  const Drive d(Loop(), NoiseFree(), 1);
  ASSERT_TRUE(d.traj.ok());
  std::vector<io::ImuSample> start_stamped = d.imu;
  for (std::size_t i = 0; i + 1 < d.imu.size(); ++i)
    start_stamped[i].gyro_radps = d.imu[i + 1].gyro_radps;
  const auto end = SmcNavigator(Integrating()).Run(d.imu, d.wheels, 30.0);
  auto o = Integrating();
  for (auto& axis : o.gyro) axis.stamp = GyroModel::Stamp::kStart;
  const auto start = SmcNavigator(o).Run(start_stamped, d.wheels, 30.0);
  const auto misread = SmcNavigator(Integrating()).Run(start_stamped, d.wheels, 30.0);
  ASSERT_TRUE(end.summary.usable && start.summary.usable && misread.summary.usable);
  ASSERT_EQ(end.states.size(), start.states.size());
  double max_same = 0.0, max_misread = 0.0;
  for (std::size_t k = 0; k + 1 < end.states.size(); ++k) {
    max_same = std::max(max_same, std::abs(io::AngleDiff_deg(end.states[k].heading_deg,
                                                             start.states[k].heading_deg)));
    max_misread = std::max(max_misread, std::abs(io::AngleDiff_deg(end.states[k].heading_deg,
                                                                   misread.states[k].heading_deg)));
  }
  EXPECT_LT(max_same, 1e-3);
  EXPECT_GT(max_misread, 10.0 * max_same);
}

// solver::SimulateImu samples the specific force at the instant; the
// trapezoid over the loop's acceleration steps drifts along track, but the
// end point still lands within 0.5 m.
TEST(SmcNavigator, NoiseFreeInstantaneousAccelerometerEndsWithinHalfAMetre) {
  const Drive d(Loop(), NoiseFree(), 1, /*integrating=*/false);
  const auto r = SmcNavigator().Run(d.imu, {}, 30.0);
  ASSERT_TRUE(r.summary.usable);
  const auto& end = r.states.back();
  const double end_err = (end.pos_enu_m - d.traj.StateAt(end.time_s).pos_enu_m).norm();
  std::printf("instantaneous accelerometer: end error %.3f m\n", end_err);
  EXPECT_LT(end_err, 0.5);
}

TEST(SmcNavigator, AlignmentRecoversPitchAndRollFromSpecificForce) {
  // A standing vehicle pitched 2 deg nose up and rolled 1 deg right-side down.
  const double pitch = 2.0 * io::kDegToRad, roll = 1.0 * io::kDegToRad, g = 9.80665;
  std::vector<io::ImuSample> imu;
  for (int i = 0; i <= 2000; ++i) {
    io::ImuSample s;
    s.time_s = i * 0.005;
    s.accel_mps2 = g * Eigen::Vector3d(std::sin(pitch), std::cos(pitch) * std::sin(roll),
                                       std::cos(pitch) * std::cos(roll));
    s.gyro_radps = Eigen::Vector3d(1e-6, -2e-6, 3e-6);  // a gyro offset (0.6 dph on z)
    imu.push_back(s);
  }
  SmcNavigator::Options o;
  o.alignment_s = 5.0;
  const auto r = SmcNavigator(o).Run(imu, {}, 123.0);
  ASSERT_TRUE(r.summary.usable);
  EXPECT_NEAR(r.summary.alignment_pitch_deg, 2.0, 1e-9);
  EXPECT_NEAR(r.summary.alignment_roll_deg, 1.0, 1e-9);
  // The standstill mean (5 s, ARW 1.54 mdps/rtHz) is combined with the
  // Gauss-Markov prior (sigma 0.46 / 0.6174 dph) by inverse variances.
  const double var_mean = std::pow(1.54e-3 * io::kDegToRad, 2) / 5.0;
  const double var_prior = std::pow(0.46 / 3600.0 / 0.6174 * io::kDegToRad, 2);
  EXPECT_NEAR(r.summary.alignment_gyro_bias_dps.z(),
              3e-6 * io::kRadToDeg * var_prior / (var_prior + var_mean), 1e-9);
  EXPECT_GT(r.summary.alignment_gyro_bias_dps.z(), 0.0);
  EXPECT_NEAR(r.states.front().heading_deg, 123.0, 1e-9);
  EXPECT_NEAR(r.states.front().pitch_deg, 2.0, 1e-9);
  EXPECT_NEAR(r.states.front().roll_deg, 1.0, 1e-9);
  // Standing, the navigator stays put (NHC holds two velocity axes).
  EXPECT_LT(r.states.back().pos_enu_m.norm(), 0.5);
}

TEST(SmcNavigator, WithNoiseTheErrorGrows) {
  // Table I gyro noise and accelerometer white noise, the true start heading;
  // mean-square errors pooled over seeds at 30 s and 150 s of driving (the
  // far side of the loop; at the loop's end part of the drift closes again).
  const int seeds = 6;
  double ms_30 = 0.0, ms_150 = 0.0, ms_150_wheels = 0.0, ms_sigma_150 = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const Drive d(Loop(), io::ScenarioImu{}, static_cast<std::uint64_t>(seed));
    const auto r = SmcNavigator(Integrating()).Run(d.imu, {}, 30.0);
    const auto rw = SmcNavigator(Integrating()).Run(d.imu, d.wheels, 30.0);
    ASSERT_TRUE(r.summary.usable && rw.summary.usable);
    const auto at = [](const SmcNavigator::Result& res, double t) {
      return *std::lower_bound(res.states.begin(), res.states.end(), t - 1e-6,
                               [](const auto& s, double x) { return s.time_s < x; });
    };
    const double e30 = HorizontalError(d.traj, at(r, kWait + 30.0));
    const double e150 = HorizontalError(d.traj, at(r, kWait + 150.0));
    const double e150w = HorizontalError(d.traj, at(rw, kWait + 150.0));
    std::printf("seed %d: %.2f m after 30 s, %.2f m after 150 s (sigma %.2f m); wheels %.2f m\n",
                seed, e30, e150, at(r, kWait + 150.0).sigma_horizontal_m, e150w);
    ms_30 += e30 * e30 / seeds;
    ms_150 += e150 * e150 / seeds;
    ms_150_wheels += e150w * e150w / seeds;
    ms_sigma_150 += std::pow(at(r, kWait + 150.0).sigma_horizontal_m, 2) / seeds;
  }
  std::printf("RMS %.2f m after 30 s, %.2f m after 150 s (EKF sigma %.2f m), %.2f m with wheels\n",
              std::sqrt(ms_30), std::sqrt(ms_150), std::sqrt(ms_sigma_150),
              std::sqrt(ms_150_wheels));
  EXPECT_GT(std::sqrt(ms_150), 2.0 * std::sqrt(ms_30));
  EXPECT_GT(std::sqrt(ms_150), 1.0);  // noise-free: < 1 mm
  EXPECT_LT(std::sqrt(ms_150_wheels), std::sqrt(ms_150));
}

TEST(SmcNavigator, RejectsBadInput) {
  SmcNavigator::Options o;
  o.update_interval_s = 0.0;
  EXPECT_FALSE(SmcNavigator(o).Run({}, {}, 0.0).summary.usable);
  const auto r = SmcNavigator().Run({}, {}, 0.0);
  EXPECT_FALSE(r.summary.usable);
  EXPECT_FALSE(r.summary.message.empty());
}

}  // namespace
}  // namespace dualheading::nav
