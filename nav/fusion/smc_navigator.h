// SmcNavigator: the strapdown motion-constrained (SMC) solution the paper
// compares gyro-aided odometry against. Full 3-D strapdown integration of the
// gyro and accelerometer (attitude quaternion, velocity and position in a
// local level east/north/up frame, flat-Earth gravity), corrected by an
// error-state EKF with non-holonomic constraints (zero lateral and vertical
// body velocity) and, optionally, the rear-axle wheel speed with zero-velocity
// updates at wheel-detected standstills. Alignment at the opening standstill:
// roll and pitch from the mean specific force, gyro offset from the mean rate,
// heading given by the caller (the dual-GNSS fix).
//
// Why an EKF and not a Ceres chain: SMC is a forward-only filter in the
// paper's comparison, its 15-state error model is linear between updates, and
// a per-sample chain over 200 Hz x 275 s would be ~55 000 states of 16
// parameters per run - too slow for the Monte-Carlo benchmark of >= 100 runs.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "dualheading/io/constants.h"
#include "dualheading/io/csv/imu_csv.h"
#include "dualheading/io/csv/wheel_csv.h"
#include "dualheading/nav/sensors/gyro_model.h"

namespace dualheading::nav {

// Outside the class so that it can be a default argument (see GaoSmoother).
struct SmcNavigatorOptions {
  // --- IMU noise (paper Table I; x, y, z axes) ---
  // Of each axis' GyroModel the angle random walk, bias instability and
  // bias_correlation_time_s are used: the bias is first-order Gauss-Markov
  // with that correlation time and a stationary sigma of BIS / 0.6174 (the
  // Allan maximum of such a process), the way solver::SimulateImu draws it.
  // Each axis' stamp convention says which interval a gyro sample averages
  // (GyroModel::Stamp, as GaoSmoother and GyroHeadingPredictor read it).
  // Axis direction is body_flu.
  std::array<GyroModel, 3> gyro = TableIGyroAxes();
  double accel_noise_mps2_rthz = 1e-3;  // white specific-force noise
  double accel_bias_sigma_mps2 = 0.0;   // prior 1-sigma of a constant accel bias (0: none)
  // Body frame x forward, y left, z up; false for x forward, y right, z down
  // (the samples are then rotated into FLU on input).
  bool body_flu = true;
  // true: an accelerometer sample at t_k is the mean specific force over
  // (t_{k-1}, t_k] (delta-velocity output, nav::SimulateIntegratingImu);
  // false: the specific force at t_k (solver::SimulateImu), integrated with
  // the trapezoid rule.
  bool accel_is_preceding_mean = false;
  double gravity_mps2 = io::kStandardGravity_mps2;

  // --- Alignment at the opening standstill ---
  // Samples in [t0, t0 + alignment_s] are averaged; the vehicle must stand.
  // 0 disables alignment (level attitude, zero gyro offset).
  double alignment_s = 5.0;
  double initial_heading_sigma_deg = 0.4;  // of the heading passed to Run

  // --- Motion constraints and updates ---
  // Constraint / wheel updates, covariance steps and output states.
  double update_interval_s = 0.1;
  double nhc_sigma_mps = 0.05;  // lateral and vertical body velocity pseudo-measurement
  // Wheel speed (used when wheel samples are passed): virtual middle wheel.
  double wheel_circumference_m = 2.0;
  double ticks_per_revolution = 1000.0;
  double wheel_speed_sigma_mps = 0.02;
  double standstill_speed_mps = 0.01;  // below: zero-velocity update
  double zupt_sigma_mps = 0.005;

  bool IsValid(std::string* why) const;
};

class SmcNavigator {
 public:
  using Options = SmcNavigatorOptions;

  struct State {
    double time_s = 0.0;
    double heading_deg = 0.0;  // body x axis, clockwise from north, [0, 360)
    double pitch_deg = 0.0;
    double roll_deg = 0.0;
    double sigma_heading_deg = 0.0;                       // from the EKF covariance
    Eigen::Vector3d pos_enu_m = Eigen::Vector3d::Zero();  // from the first sample
    Eigen::Vector3d vel_enu_mps = Eigen::Vector3d::Zero();
    double sigma_horizontal_m = 0.0;  // sqrt(var_e + var_n)
    Eigen::Vector3d gyro_bias_dps = Eigen::Vector3d::Zero();
  };

  struct Summary {
    bool usable = false;
    std::string message;
    int imu_samples = 0;
    int nhc_updates = 0;
    int wheel_updates = 0;
    int zupt_updates = 0;
    bool aligned = false;
    double alignment_roll_deg = 0.0;
    double alignment_pitch_deg = 0.0;
    Eigen::Vector3d alignment_gyro_bias_dps = Eigen::Vector3d::Zero();
    std::string BriefReport() const;
  };

  struct Result {
    std::vector<State> states;
    Summary summary;
  };

  explicit SmcNavigator(const Options& options = Options()) : options_(options) {}

  // `imu` in time order; `wheels` in time order or empty (NHC only).
  // Position starts at the origin with the vehicle standing; heading at the
  // start is `initial_heading_deg` (clockwise from north). Never throws on
  // data problems: summary.usable = false says what went wrong.
  Result Run(const std::vector<io::ImuSample>& imu, const std::vector<io::WheelSample>& wheels,
             double initial_heading_deg) const;

 private:
  Options options_;
};

}  // namespace dualheading::nav
