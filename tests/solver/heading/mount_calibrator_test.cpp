// MountCalibrator on hand-made drives: a 2 deg yaw and -1 deg pitch mount on
// straight runs, turns with a side-slipping antenna that must not count, too
// little straight driving, offsets near +-180 deg.
#include "dualheading/solver/heading/mount_calibrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dualheading/io/constants.h"
#include "dualheading/solver/gnss/geodesy.h"

namespace dualheading::solver {
namespace {

const Eigen::Vector3d kSite = EcefFromGeodetic({48.1, 11.6, 520.0});
const Eigen::Matrix3d kEnuFromEcef =
    RotationEnuFromEcef(48.1 * io::kDegToRad, 11.6 * io::kDegToRad);

Eigen::Vector3d Direction(double heading_deg, double pitch_deg) {
  const double y = heading_deg * io::kDegToRad, p = pitch_deg * io::kDegToRad;
  return {std::cos(p) * std::sin(y), std::cos(p) * std::cos(y), std::sin(p)};
}

// One epoch at t: vehicle course and climb, antenna axis = vehicle + mount
// (+ slip_deg of yaw, the antenna's velocity leaving the axis in a turn).
void AddEpoch(MountCalibrator* c, double t_s, double course_deg, double climb_deg, double speed_mps,
              double yaw_deg, double pitch_deg, double slip_deg, std::mt19937& rng) {
  std::normal_distribution<double> fix_noise(0.0, 0.1), v_noise(0.0, 0.03);
  HeadingFix fix;
  fix.time = io::GnssTime::FromWeekTow(2300, 1000.0 + t_s);
  fix.status = FixStatus::kFixed;
  fix.baseline_enu_m = Direction(course_deg + yaw_deg + slip_deg + fix_noise(rng),
                                 climb_deg + pitch_deg + fix_noise(rng));
  fix.covariance_deg2 = Eigen::Vector2d(0.01, 0.01).asDiagonal();
  SppSolution spp;
  spp.valid = spp.velocity_valid = true;
  spp.position_ecef_m = kSite;
  const Eigen::Vector3d v_enu = speed_mps * Direction(course_deg, climb_deg) +
                                Eigen::Vector3d(v_noise(rng), v_noise(rng), v_noise(rng));
  spp.velocity_ecef_mps = kEnuFromEcef.transpose() * v_enu;
  c->Add(fix, spp);
}

// Straight legs of 60 s with 90 deg turns (9 deg/s) between them, on a
// 1 % grade; the antenna slips 4 deg in the turns.
MountCalibrator::Result Drive(double yaw_deg, double pitch_deg, unsigned seed) {
  std::mt19937 rng(seed);
  MountCalibrator c;
  double t = 0.0, course = 80.0;
  for (int leg = 0; leg < 4; ++leg) {
    for (int i = 0; i < 60; ++i, t += 1.0)
      AddEpoch(&c, t, course, 0.57, 6.0, yaw_deg, pitch_deg, 0.0, rng);
    for (int i = 0; i < 10; ++i, t += 1.0, course += 9.0)
      AddEpoch(&c, t, course, 0.57, 6.0, yaw_deg, pitch_deg, 4.0, rng);
  }
  for (int i = 0; i < 20; ++i, t += 1.0)
    AddEpoch(&c, t, course, 0.0, 0.0, yaw_deg, pitch_deg, 0.0, rng);
  return c.Estimate();
}

TEST(MountCalibrator, RecoversATwoDegreeYawWithinATenth) {
  const auto r = Drive(2.0, -1.0, 1);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(r.yaw_deg, 2.0, 0.1) << r.Brief();
  EXPECT_NEAR(r.pitch_deg, -1.0, 0.1) << r.Brief();
  EXPECT_LE(std::abs(r.yaw_deg - 2.0), 4.0 * r.yaw_sigma_deg) << r.Brief();
  // Standing epochs and turns left out: at most the four straight legs.
  EXPECT_EQ(r.epochs_seen, 300);
  EXPECT_EQ(r.epochs_moving, 280);
  EXPECT_LE(r.epochs_straight, 4 * 60);
  EXPECT_GE(r.epochs_straight, 4 * 50);
}

TEST(MountCalibrator, AnOffsetNearHalfATurnStaysContinuous) {
  // Antennas mounted backwards (rover behind the base).
  const auto r = Drive(179.9, 0.0, 2);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(std::abs(r.yaw_deg), 179.9, 0.1) << r.Brief();
  EXPECT_LT(r.yaw_sigma_deg, 0.1) << r.Brief();
}

TEST(MountCalibrator, StandingStillGivesNoOffsetAndSaysWhy) {
  std::mt19937 rng(3);
  MountCalibrator c;
  for (int i = 0; i < 50; ++i) AddEpoch(&c, i, 80.0, 0.0, 0.5, 2.0, 0.0, 0.0, rng);
  const auto r = c.Estimate();
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("only 0 straight fixed epochs above 3 m/s (of 50)"), std::string::npos)
      << r.message;
}

TEST(MountCalibrator, OptionsAreChecked) {
  MountCalibrator::Options o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.min_speed_mps = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.max_course_rate_dps = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.min_epochs = 0;
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace
}  // namespace dualheading::solver
