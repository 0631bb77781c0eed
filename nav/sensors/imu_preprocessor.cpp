// ImuPreprocessor: inverts each triad's distortion matrix once and applies it
// per sample.
#include "dualheading/nav/sensors/imu_preprocessor.h"

#include <Eigen/LU>
#include <cmath>
#include <cstdio>

namespace dualheading::nav {
namespace {

// Condition number (1-norm: ||M||_1 ||M^-1||_1) and inverse; false when
// singular.
bool Invert(const Eigen::Matrix3d& m, double* condition, Eigen::Matrix3d* inverse) {
  *condition = INFINITY;
  if (!m.allFinite()) return false;
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(m);
  if (!lu.isInvertible()) return false;
  *inverse = lu.inverse();
  if (!inverse->allFinite()) return false;
  const auto norm1 = [](const Eigen::Matrix3d& a) {
    return a.cwiseAbs().colwise().sum().maxCoeff();
  };
  *condition = norm1(m) * norm1(*inverse);
  return true;
}

}  // namespace

bool ImuPreprocessorOptions::IsValid(std::string* why) const {
  if (!(max_condition_number >= 1.0)) {
    if (why) *why = "max_condition_number must be >= 1";
    return false;
  }
  return true;
}

std::string ImuPreprocessor::Summary::BriefReport() const {
  char b[256];
  std::snprintf(b, sizeof b,
                "ImuPreprocessor: %s, %zu samples, gyro condition %.4f, accel %s (condition "
                "%.4f)%s%s",
                usable ? "usable" : "UNUSABLE", samples, gyro_condition_number,
                accel_corrected ? "corrected" : "as measured", accel_condition_number,
                message.empty() ? "" : ": ", message.c_str());
  return b;
}

ImuPreprocessor::ImuPreprocessor(const io::ImuCalibration& calibration, const Options& options)
    : calibration_(calibration), options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) {
    summary_.message = why;
    return;
  }
  if (!calibration_.gyro_offset_radps.allFinite() || !calibration_.accel_offset_mps2.allFinite()) {
    summary_.message = "non-finite offset in calibration " + calibration_.id;
    return;
  }
  if (!Invert(calibration_.GyroDistortion(), &summary_.gyro_condition_number, &gyro_inverse_) ||
      summary_.gyro_condition_number > options_.max_condition_number) {
    summary_.message =
        "gyro distortion matrix of " + calibration_.id + " is singular or ill-conditioned";
    return;
  }
  correct_accel_ = options_.correct_accel && calibration_.has_accel;
  if (correct_accel_ &&
      (!Invert(calibration_.AccelDistortion(), &summary_.accel_condition_number, &accel_inverse_) ||
       summary_.accel_condition_number > options_.max_condition_number)) {
    summary_.message =
        "accelerometer distortion matrix of " + calibration_.id + " is singular or ill-conditioned";
    return;
  }
  summary_.accel_corrected = correct_accel_;
  summary_.usable = true;
}

io::ImuSample ImuPreprocessor::Apply(const io::ImuSample& measured) const {
  if (!summary_.usable) return measured;
  io::ImuSample out = measured;
  out.gyro_radps = gyro_inverse_ * (measured.gyro_radps - calibration_.gyro_offset_radps);
  if (correct_accel_)
    out.accel_mps2 = accel_inverse_ * (measured.accel_mps2 - calibration_.accel_offset_mps2);
  return out;
}

std::vector<io::ImuSample> ImuPreprocessor::Apply(const std::vector<io::ImuSample>& measured,
                                                  Summary* summary) const {
  std::vector<io::ImuSample> out;
  if (summary_.usable) {
    out.reserve(measured.size());
    for (const auto& s : measured) out.push_back(Apply(s));
  }
  if (summary != nullptr) {
    *summary = summary_;
    summary->samples = out.size();
  }
  return out;
}

}  // namespace dualheading::nav
