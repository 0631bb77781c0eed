// MountCalibrator: straight-run selection and the offsets' robust means.
#include "dualheading/solver/heading/mount_calibrator.h"

#include <cmath>
#include <cstdio>

#include "dualheading/io/angles.h"
#include "dualheading/io/constants.h"
#include "dualheading/solver/dd/robust_mean.h"
#include "dualheading/solver/gnss/geodesy.h"

namespace dualheading::solver {

namespace {

double CourseDeg(const Eigen::Vector3d& v) { return std::atan2(v.x(), v.y()) * io::kRadToDeg; }
double ClimbDeg(const Eigen::Vector3d& v) {
  return std::atan2(v.z(), std::hypot(v.x(), v.y())) * io::kRadToDeg;
}

}  // namespace

bool MountCalibrator::Options::IsValid(std::string* error) const {
  const auto fail = [error](const char* why) {
    if (error) *error = why;
    return false;
  };
  if (!(min_speed_mps > 0.0 && min_speed_mps < 1000.0))
    return fail("min_speed_mps must lie in (0, 1000)");
  if (!(max_course_rate_dps > 0.0 && max_course_rate_dps <= 90.0))
    return fail("max_course_rate_dps must lie in (0, 90]");
  if (!(max_gap_s > 0.0 && max_gap_s <= 3600.0)) return fail("max_gap_s must lie in (0, 3600]");
  if (!(velocity_sigma_mps > 0.0 && velocity_sigma_mps <= 10.0))
    return fail("velocity_sigma_mps must lie in (0, 10]");
  if (!(outlier_sigma_factor >= 1.0 && outlier_sigma_factor <= 100.0))
    return fail("outlier_sigma_factor must lie in [1, 100]");
  if (min_epochs < 1) return fail("min_epochs must be >= 1");
  return true;
}

std::string MountCalibrator::Result::Brief() const {
  char text[200];
  std::snprintf(text, sizeof text,
                "yaw %.3f +- %.3f deg, pitch %.3f +- %.3f deg from %d straight epochs of %d",
                yaw_deg, yaw_sigma_deg, pitch_deg, pitch_sigma_deg, epochs_used, epochs_seen);
  return text;
}

MountCalibrator::MountCalibrator() : MountCalibrator(Options{}) {}
MountCalibrator::MountCalibrator(const Options& options) : options_(options) {}

void MountCalibrator::Add(const HeadingFix& fix, const SppSolution& base_spp) {
  ++epochs_seen_;
  if (!first_time_) first_time_ = fix.time;
  if (fix.status != FixStatus::kFixed || !base_spp.valid || !base_spp.velocity_valid) return;
  const Geodetic g = GeodeticFromEcef(base_spp.position_ecef_m);
  Epoch e;
  e.velocity_enu_mps = RotationEnuFromEcef(g.lat_deg * io::kDegToRad, g.lon_deg * io::kDegToRad) *
                       base_spp.velocity_ecef_mps;
  if (std::hypot(e.velocity_enu_mps.x(), e.velocity_enu_mps.y()) < options_.min_speed_mps) return;
  const Eigen::Vector3d& b = fix.baseline_enu_m;
  e.time_s = fix.time - *first_time_;
  e.heading_deg = CourseDeg(b);
  e.pitch_deg = ClimbDeg(b);
  e.sigma_heading_deg = fix.sigma_heading_deg();
  e.sigma_pitch_deg = fix.sigma_pitch_deg();
  moving_.push_back(e);
}

bool MountCalibrator::Straight(std::size_t i) const {
  // The course two epochs before and after: over 2 s a Doppler course noise
  // of 0.3 deg per epoch reads as 0.2 deg/s, a turn as its own rate.
  constexpr std::size_t kReach = 2;
  if (i < kReach || i + kReach >= moving_.size()) return false;
  for (std::size_t j = i - kReach; j < i + kReach; ++j)
    if (moving_[j + 1].time_s - moving_[j].time_s > options_.max_gap_s) return false;
  for (const std::size_t j : {i - kReach, i + kReach}) {
    const double dt = std::abs(moving_[j].time_s - moving_[i].time_s);
    const double turn = io::AngleDiff_deg(CourseDeg(moving_[j].velocity_enu_mps),
                                          CourseDeg(moving_[i].velocity_enu_mps));
    if (!(dt > 0.0) || std::abs(turn) / dt > options_.max_course_rate_dps) return false;
  }
  return true;
}

MountCalibrator::Result MountCalibrator::Estimate() const {
  Result r;
  r.epochs_seen = epochs_seen_;
  r.epochs_moving = static_cast<int>(moving_.size());
  std::vector<double> yaws, yaw_sigmas, pitches, pitch_sigmas;
  for (std::size_t i = 0; i < moving_.size(); ++i) {
    if (!Straight(i)) continue;
    const Epoch& e = moving_[i];
    const double speed = e.velocity_enu_mps.norm();
    const double course_sigma_deg = options_.velocity_sigma_mps / speed * io::kRadToDeg;
    // Relative to the first sample: a yaw near +-180 deg stays continuous.
    const double yaw = io::AngleDiff_deg(e.heading_deg, CourseDeg(e.velocity_enu_mps));
    yaws.push_back(yaws.empty() ? yaw : yaws.front() + io::AngleDiff_deg(yaw, yaws.front()));
    yaw_sigmas.push_back(std::hypot(e.sigma_heading_deg, course_sigma_deg));
    pitches.push_back(e.pitch_deg - ClimbDeg(e.velocity_enu_mps));
    pitch_sigmas.push_back(std::hypot(e.sigma_pitch_deg, course_sigma_deg));
  }
  r.epochs_straight = static_cast<int>(yaws.size());
  if (r.epochs_straight < options_.min_epochs) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "only %d straight fixed epochs above %g m/s (of %d), %d needed: drive straight "
                  "for a while",
                  r.epochs_straight, options_.min_speed_mps, epochs_seen_, options_.min_epochs);
    r.message = text;
    return r;
  }
  const RobustMean yaw = RobustMean::Of(yaws, yaw_sigmas, options_.outlier_sigma_factor);
  const RobustMean pitch = RobustMean::Of(pitches, pitch_sigmas, options_.outlier_sigma_factor);
  r.yaw_deg = io::Wrap180_deg(yaw.mean);
  r.yaw_sigma_deg = yaw.sigma;
  r.pitch_deg = pitch.mean;
  r.pitch_sigma_deg = pitch.sigma;
  r.epochs_used = yaw.used;
  r.outliers = yaw.outliers;
  r.lag1_correlation = yaw.lag1_correlation;
  r.ok = true;
  r.message = r.Brief();
  return r;
}

}  // namespace dualheading::solver
