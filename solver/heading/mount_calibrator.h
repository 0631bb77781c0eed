// MountCalibrator: the mounting yaw and pitch of the antenna axis against the
// vehicle axis (HeadingSolver::Options::mounting_yaw_deg/_pitch_deg) from a
// drive: on straight runs a car moves along its own axis, so the course over
// ground (the base receiver's Doppler velocity, SppSolution) is the vehicle
// heading and the velocity's climb angle its pitch, while the fixed baseline
// gives the antenna axis. Per straight epoch
//   yaw_i   = heading(b) - atan2(v_E, v_N),
//   pitch_i = pitch(b)   - atan2(v_U, |v_EN|),
// sigma_i^2 = sigma_fix^2 + (sigma_v / |v|)^2; over the epochs RobustMean
// (turns that slipped through, a wrong fix set aside; the sigma honest under
// correlated epochs). Signs: vehicle heading = baseline heading - yaw, the
// convention of `solve --mounting-yaw-deg` and of `simulate`'s
// platform.mounting_yaw_deg (antenna = vehicle + yaw).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "dualheading/solver/gnss/spp.h"
#include "dualheading/solver/heading/heading_fix.h"

namespace dualheading::solver {

class MountCalibrator {
 public:
  struct Options {
    // Slower epochs have no usable course over ground [m/s].
    double min_speed_mps = 3.0;
    // Straight: the course changes by at most this rate to the epochs two
    // before and two after [deg/s] (in a turn the antenna's velocity leaves
    // the vehicle axis).
    double max_course_rate_dps = 1.0;
    // Consecutive epochs farther apart than this break a straight run [s].
    double max_gap_s = 2.5;
    // Doppler velocity noise per horizontal axis [m/s]; sets the course sigma.
    double velocity_sigma_mps = 0.05;
    double outlier_sigma_factor = 4.0;
    int min_epochs = 10;  // straight fixed epochs needed

    bool IsValid(std::string* error) const;
  };

  struct Result {
    static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    bool ok = false;                                  // false: see message
    double yaw_deg = kNaN, yaw_sigma_deg = kNaN;      // mounting yaw and its sigma
    double pitch_deg = kNaN, pitch_sigma_deg = kNaN;  // mounting pitch and its sigma
    int epochs_seen = 0;                              // epochs given to Add
    int epochs_moving = 0;                            // fixed, with a velocity above min_speed_mps
    int epochs_straight = 0;                          // of those, on a straight run
    int epochs_used = 0;                              // after the outlier rejection (yaw)
    int outliers = 0;
    double lag1_correlation = 0.0;  // of the yaw residuals
    std::string message;

    // "yaw 2.013 +- 0.021 deg, pitch ... from 150 straight epochs of 285".
    std::string Brief() const;
  };

  MountCalibrator();
  explicit MountCalibrator(const Options& options);

  // One epoch in time order: the fix (its baseline is the antenna axis,
  // whatever mounting offset the solve applied) and the base's SPP velocity.
  void Add(const HeadingFix& fix, const SppSolution& base_spp);
  Result Estimate() const;

 private:
  struct Epoch {
    double time_s = 0.0;  // since the first epoch
    double heading_deg = 0.0, pitch_deg = 0.0, sigma_heading_deg = 0.0, sigma_pitch_deg = 0.0;
    Eigen::Vector3d velocity_enu_mps = Eigen::Vector3d::Zero();
  };
  bool Straight(std::size_t i) const;

  Options options_;
  std::vector<Epoch> moving_;  // fixed epochs above min_speed_mps
  std::optional<io::GnssTime> first_time_;
  int epochs_seen_ = 0;
};

}  // namespace dualheading::solver
