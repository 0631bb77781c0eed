// GyroHeadingPredictor: the vehicle heading between dual-GNSS heading fixes
// from the z gyro, with a sigma that says how far the prediction can be
// trusted (issue 6, "feedback to the solver": the prior that validates a new
// integer fix).
//
// A two-state Kalman filter x = (psi, b): vehicle heading psi [deg, clockwise
// from north] and z-gyro bias b [deg/s]. Between t_a and t the heading is
// propagated with the bias-corrected integrated z rate,
//   psi(t) = psi(t_a) + s (theta_z(t) - theta_z(t_a) - b (t - t_a)),
// s = -1 for z up (a positive z rate turns left, heading decreases), +1 for
// z down, and its covariance grows as
//   P(t) = F P(t_a) F^T + diag(N^2 dt + (B dt)^2 + (k dpsi)^2, q dt),
//   F = [1 -s dt; 0 1], k the scale-factor sigma and dpsi the turned angle,
// dt = t - t_a, N the angle random walk [deg/sqrt(s)], B the flicker bias
// coefficient B = BIS / sqrt(2 ln2 / pi) (nav::ErrorBudget). N^2 dt + (B dt)^2
// is the heading variance of the paper's eq. 2: eq. 2 is v times the integral
// of these two heading-error terms over the run, v (2 N t^1.5 / 3) and
// v (B t^2 / 2). The F P F^T part adds the uncertainty of the heading itself
// and of the bias estimate (dt^2 P_bb). The bias is a random walk with
// q = B^2 / bias_correlation_time_s (as nav::GaoSmoother models it).
//
// The bias comes from a given value or from the mean z rate over a
// standstill (EstimateBias / DetectInitialStandstill: sigma N / sqrt(T)); at a
// standstill the mean includes the Earth rate's vertical component, which is
// then removed with the bias. Heading fixes update the filter (H = [1 0]),
// which also makes the bias observable while driving.
//
// Level-vehicle approximation: the z rate is taken as the heading rate (the
// error is 1 - cos(pitch) of the rate, 0.4 % at 5 deg of grade).
// Mounting: fixes and predictions are vehicle headings; the antenna baseline
// points at vehicle heading + mounting_yaw_deg (solver::HeadingFix already
// reports the vehicle heading).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dualheading/io/csv/imu_csv.h"
#include "dualheading/nav/sensors/gyro_model.h"

namespace dualheading::nav {

// Options sit outside the class so they can be a default argument.
struct GyroHeadingPredictorOptions {
  // The z gyro: noise, turn-on bias sigma (initial_bias_dps's 1-sigma), axis
  // and time-stamp convention, as nav::GaoSmoother reads them.
  GyroModel gyro;
  // Antenna axis yaw relative to the vehicle axis [deg]: baseline heading =
  // vehicle heading + this.
  double mounting_yaw_deg = 0.0;
  // Bias used until a standstill estimate or the fixes improve it [deg/s];
  // its 1-sigma is gyro.turn_on_bias_sigma_dps.
  double initial_bias_dps = 0.0;
  // A step between IMU samples longer than this makes an interval
  // unpredictable (the gyro did not see it).
  double max_sample_gap_s = 0.1;
  // Floor of the heading sigma [deg], in the filter state and in the
  // prediction: consecutive fixes share multipath and geometry errors, so the
  // filter would otherwise average them down far below what they justify and
  // then hardly listen to new fixes (a small bias change would walk the
  // heading away from them).
  double min_sigma_deg = 0.1;
  // Relative 1-sigma scale-factor error of the z gyro: adds
  // (scale_factor_sigma * turned angle)^2 to the heading variance (not in
  // eq. 2, which has no scale error; 0.5 % is 0.45 deg over a 90 deg corner).
  double scale_factor_sigma = 0.005;

  // --- Standstill at the start (DetectInitialStandstill) ---
  // Windows of this length [s] are standing when the z rate's standard
  // deviation is below standstill_std_factor x the white-noise standard
  // deviation N sqrt(f_imu) and |mean z rate| below standstill_max_rate_dps
  // (a constant turn is otherwise indistinguishable from a bias), and the
  // mean specific force within standstill_accel_change_mps2 of the first
  // window's (driving off straight has no yaw rate but an acceleration).
  double standstill_window_s = 0.5;
  double standstill_std_factor = 3.0;
  double standstill_max_rate_dps = 0.5;
  double standstill_accel_change_mps2 = 0.05;
  double standstill_min_duration_s = 1.0;  // shorter standstills are not used

  bool IsValid(std::string* why) const;
};

class GyroHeadingPredictor {
 public:
  using Options = GyroHeadingPredictorOptions;

  struct BiasEstimate {
    bool ok = false;
    std::string message;  // why not ok
    double begin_s = 0.0, end_s = 0.0;
    int samples = 0;
    double bias_dps = 0.0;   // mean z rate
    double sigma_dps = 0.0;  // N / sqrt(T)
  };

  struct Prediction {
    bool ok = false;
    std::string message;  // why not ok (no heading yet, IMU gap, outside the log)
    double time_s = 0.0;
    double heading_deg = 0.0;           // vehicle, [0, 360)
    double baseline_heading_deg = 0.0;  // heading_deg + mounting_yaw_deg, [0, 360)
    double sigma_deg = 0.0;
    double dt_s = 0.0;            // since the filter's time
    double sigma_gyro_deg = 0.0;  // sqrt(N^2 dt + (B dt)^2): eq. 2's heading part
    double bias_dps = 0.0;        // bias used
  };

  // `imu` in time order (as io::ImuCsv::Read returns it); samples not later
  // than their predecessor are dropped (counted in dropped_samples()).
  GyroHeadingPredictor(const Options& options, std::vector<io::ImuSample> imu);

  // Mean z rate over [begin_s, end_s]; not ok with fewer than 2 samples or a
  // gap inside.
  BiasEstimate EstimateBias(double begin_s, double end_s) const;
  // The standstill the log starts with (see Options), and its bias.
  BiasEstimate DetectInitialStandstill() const;
  // Sets the bias state (and its variance, decorrelated from the heading).
  void SetBias(double bias_dps, double sigma_dps);

  // Starts the filter at a vehicle heading (e.g. an alignment fix).
  void Initialize(double time_s, double heading_deg, double sigma_deg);
  // Prediction at time_s from the filter state (does not change it).
  Prediction Predict(double time_s) const;
  // Time update to time_s (false, state unchanged, if not predictable).
  bool Propagate(double time_s);
  // Propagates to time_s and fuses a vehicle heading fix; false if the
  // interval is not predictable (the filter is then re-initialised at it).
  bool Update(double time_s, double heading_deg, double sigma_deg);
  // Forgets the heading (the bias state is kept).
  void Reset() { initialized_ = false; }

  // Clockwise heading change [deg] the bias-corrected gyro gives over
  // [t0_s, t1_s] with `bias_dps`; false if an IMU gap or the log's end is in
  // between.
  bool HeadingChange(double t0_s, double t1_s, double bias_dps, double* change_deg) const;
  // Variance growth [deg^2] of a heading propagated over dt_s seconds by the
  // gyro alone (N^2 dt + (B dt)^2, no bias-estimate term).
  double GyroVariance(double dt_s) const;

  bool initialized() const { return initialized_; }
  double time_s() const { return time_s_; }
  double heading_deg() const { return x_(0); }
  double bias_dps() const { return x_(1); }
  const Eigen::Matrix2d& covariance() const { return p_; }
  double imu_begin_s() const { return t_.empty() ? 0.0 : t_.front(); }
  double imu_end_s() const { return t_.empty() ? 0.0 : t_.back(); }
  int dropped_samples() const { return dropped_; }
  const Options& options() const { return options_; }

 private:
  // Integrated z rate [rad] at t (false outside the log).
  bool Theta(double t_s, double* theta_rad) const;
  bool HasGap(double t0_s, double t1_s) const;
  void PropagateState(double dt_s, double change_deg, Eigen::Vector2d* x, Eigen::Matrix2d* p) const;

  Options options_;
  double sign_ = -1.0;
  double arw_deg_rts_ = 0.0;                // N [deg/sqrt(s)]
  double b_flicker_dps_ = 0.0;              // B [deg/s]
  std::vector<double> t_, theta_, gyro_z_;  // sample times, cumulative angle [rad], z rate
  std::vector<Eigen::Vector3d> accel_mps2_;
  std::vector<int> gaps_before_;  // gaps among steps up to sample i
  int dropped_ = 0;
  bool initialized_ = false;
  double time_s_ = 0.0;
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d p_ = Eigen::Matrix2d::Zero();
};

}  // namespace dualheading::nav
