// ImuPreprocessor: a known true rate distorted by offset, scale factor and
// cross-axis sensitivity is recovered to 1e-9; broken calibrations are
// refused, not applied.
#include "dualheading/nav/sensors/imu_preprocessor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dualheading/io/constants.h"

namespace dualheading::nav {
namespace {

io::ImuCalibration Distorted() {
  io::ImuCalibration c;
  c.id = "imu07";
  c.gyro_offset_radps = Eigen::Vector3d(0.5, -0.3, 0.8) * io::kDegToRad;
  c.gyro_scale_factor_error = Eigen::Vector3d(0.012, -0.008, 0.02);
  c.gyro_cross_axis << 0.0, 0.004, -0.006, 0.003, 0.0, 0.005, -0.002, 0.007, 0.0;
  c.has_accel = true;
  c.accel_offset_mps2 = Eigen::Vector3d(0.05, -0.04, 0.1);
  c.accel_scale_factor_error = Eigen::Vector3d(-0.003, 0.004, 0.002);
  c.accel_cross_axis << 0.0, 0.001, 0.002, -0.001, 0.0, 0.003, 0.002, -0.002, 0.0;
  return c;
}

TEST(ImuPreprocessor, RecoversTrueRatesAndForces) {
  const io::ImuCalibration cal = Distorted();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<io::ImuSample> truth, measured;
  for (int k = 0; k < 1000; ++k) {
    io::ImuSample t;
    t.time_s = 100.0 + k * 0.005;
    t.gyro_radps = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 2.0;  // up to 115 deg/s
    t.accel_mps2 = Eigen::Vector3d(u(rng), u(rng), 9.8 + u(rng)) * 3.0;
    io::ImuSample m = t;
    m.gyro_radps = cal.GyroDistortion() * t.gyro_radps + cal.gyro_offset_radps;
    m.accel_mps2 = cal.AccelDistortion() * t.accel_mps2 + cal.accel_offset_mps2;
    truth.push_back(t);
    measured.push_back(m);
  }
  const ImuPreprocessor pre(cal);
  ASSERT_TRUE(pre.usable()) << pre.summary().message;
  ImuPreprocessor::Summary summary;
  const auto out = pre.Apply(measured, &summary);
  ASSERT_EQ(out.size(), truth.size());
  EXPECT_EQ(summary.samples, truth.size());
  EXPECT_TRUE(summary.accel_corrected);
  double max_gyro = 0.0, max_accel = 0.0, max_raw = 0.0;
  for (std::size_t k = 0; k < out.size(); ++k) {
    EXPECT_EQ(out[k].time_s, truth[k].time_s);
    max_gyro = std::max(max_gyro, (out[k].gyro_radps - truth[k].gyro_radps).cwiseAbs().maxCoeff());
    max_accel =
        std::max(max_accel, (out[k].accel_mps2 - truth[k].accel_mps2).cwiseAbs().maxCoeff());
    max_raw =
        std::max(max_raw, (measured[k].gyro_radps - truth[k].gyro_radps).cwiseAbs().maxCoeff());
  }
  std::printf("max gyro error raw %.3e, corrected %.3e rad/s; accel %.3e m/s^2\n", max_raw,
              max_gyro, max_accel);
  EXPECT_GT(max_raw, 1e-2);  // the distortion is not negligible
  EXPECT_LT(max_gyro, 1e-9);
  EXPECT_LT(max_accel, 1e-9);
  EXPECT_LT(summary.gyro_condition_number, 1.1);
}

TEST(ImuPreprocessor, OnlyOffsetIsSubtracted) {
  io::ImuCalibration cal;
  cal.gyro_offset_radps = Eigen::Vector3d(0.01, 0.02, 0.03);
  io::ImuSample m;
  m.gyro_radps = Eigen::Vector3d(0.11, 0.22, 0.33);
  m.accel_mps2 = Eigen::Vector3d(1.0, 2.0, 3.0);
  const auto out = ImuPreprocessor(cal).Apply(m);
  EXPECT_NEAR((out.gyro_radps - Eigen::Vector3d(0.10, 0.20, 0.30)).norm(), 0.0, 1e-15);
  EXPECT_EQ(out.accel_mps2, m.accel_mps2);  // no accel block: as measured
}

TEST(ImuPreprocessor, AccelCorrectionCanBeSwitchedOff) {
  ImuPreprocessor::Options o;
  o.correct_accel = false;
  io::ImuSample m;
  m.accel_mps2 = Eigen::Vector3d(1.0, 2.0, 3.0);
  const ImuPreprocessor pre(Distorted(), o);
  ASSERT_TRUE(pre.usable());
  EXPECT_EQ(pre.Apply(m).accel_mps2, m.accel_mps2);
  EXPECT_FALSE(pre.summary().accel_corrected);
}

TEST(ImuPreprocessor, SingularOrIllConditionedIsUnusable) {
  io::ImuCalibration cal;
  cal.gyro_scale_factor_error = Eigen::Vector3d(-1.0, 0.0, 0.0);  // x axis reads nothing
  const ImuPreprocessor singular(cal);
  EXPECT_FALSE(singular.usable());
  EXPECT_NE(singular.summary().message.find("gyro"), std::string::npos);
  EXPECT_TRUE(singular.Apply(std::vector<io::ImuSample>(5)).empty());

  io::ImuCalibration skew;
  skew.gyro_cross_axis << 0.0, 0.99, 0.0, 0.99, 0.0, 0.0, 0.0, 0.0, 0.0;  // rows x, y ~ equal
  EXPECT_FALSE(ImuPreprocessor(skew).usable());

  io::ImuCalibration bad_accel = Distorted();
  bad_accel.accel_scale_factor_error.z() = -1.0;
  EXPECT_FALSE(ImuPreprocessor(bad_accel).usable());

  io::ImuCalibration nan_offset;
  nan_offset.gyro_offset_radps.x() = NAN;
  EXPECT_FALSE(ImuPreprocessor(nan_offset).usable());

  ImuPreprocessor::Options o;
  o.max_condition_number = 0.5;
  EXPECT_FALSE(ImuPreprocessor(Distorted(), o).usable());
}

}  // namespace
}  // namespace dualheading::nav
