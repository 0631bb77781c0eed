// GaoSmoother: gyro-aided odometry (DESIGN.md "Gyro-aided odometry") as a
// Ceres factor chain. Per step k: heading psi_k, gyro z bias b_k and 2-D
// position p_k = (east, north). Factors: gyro increment, bias random walk,
// rear-axle "virtual middle wheel" odometry, dual-GNSS heading fixes, optional
// GNSS positions, standstill alignment and zero-angular-rate updates.
// Batch (one solve over all steps) or fixed-lag sliding window.
#pragma once

#include <string>
#include <vector>

#include "io/imu_csv.h"
#include "io/wheel_csv.h"

namespace dualheading::nav {

// A heading measurement for the smoother, independent of the solver's types
// (apps convert `solve` output, io::HeadingRecord, into this).
struct HeadingMeasurement {
  enum class Status { kFixed, kFloat, kNone };
  double time_s = 0.0;       // same time scale as the IMU and wheel samples
  double heading_deg = 0.0;  // of the antenna baseline, from north clockwise
  double sigma_deg = 0.0;    // 1-sigma, > 0
  Status status = Status::kNone;
};

// An optional GNSS position in the smoother's local east/north frame, whose
// origin is the vehicle position at the first step when no positions are
// given.
struct PositionMeasurement {
  double time_s = 0.0;
  double east_m = 0.0;
  double north_m = 0.0;
  double sigma_m = 1.0;
};

// Options sit outside the class so they can be a default argument (GCC
// rejects in-class initialisers of a nested type used that way).
struct GaoSmootherOptions {
  // --- Gyro noise (paper Table I, z axis) ---
  double arw_mdps_rthz = 1.54;  // angle random walk N [mdeg/s/sqrt(Hz)]
  double bis_dph = 0.46;        // bias instability = Allan minimum [deg/h]
  // The bias is modelled as a random walk b' = w, E[w^2] = q: a flicker bias
  // of coefficient B = BIS / 0.664 reaches about B within a correlation time,
  // so q = B^2 / bias_correlation_time_s.
  double bias_correlation_time_s = 300.0;
  // Body z axis up (x forward, y left): a positive z rate turns the vehicle
  // left, so heading (clockwise from north) decreases. false for z down.
  bool gyro_z_up = true;
  // false: a gyro sample at t_i is the mean rate over [t_i, t_{i+1}); true:
  // over (t_{i-1}, t_i], as an integrating gyro reports it (solver::SimulateImu).
  bool gyro_rate_is_preceding_mean = false;
  // Prior on the first bias when no standstill is found at the start [deg/s].
  double initial_bias_sigma_dps = 0.5;

  // --- Steps ---
  // Step length: states are placed every step_s from the first wheel sample;
  // gyro and wheel ticks are integrated over each step.
  double step_s = 0.1;

  // --- Odometry (rear wheels) ---
  double wheel_circumference_m = 2.0;
  double ticks_per_revolution = 1000.0;
  // Distance noise of the middle wheel: sigma^2 = (a |d|)^2 + floor^2,
  // per axis of the position increment.
  double odometry_sigma_per_m = 0.01;
  double odometry_sigma_floor_m = 0.002;
  // Distance scale factor state; estimated only with GNSS positions (else
  // unobservable and held at its initial value).
  double odometry_scale = 1.0;
  double odometry_scale_sigma = 0.02;  // prior 1-sigma on the scale

  // --- Heading fixes ---
  bool use_float_fixes = false;           // fixed fixes always; float if true
  double baseline_yaw_offset_deg = 0.0;   // vehicle heading = fix - offset
  double heading_sigma_floor_deg = 0.01;  // fixes' sigma is max(given, floor)
  // Huber loss width on the whitened heading residual; <= 0 disables.
  double heading_huber = 3.0;

  // --- Standstill ---
  double standstill_speed_mps = 0.01;  // middle-wheel speed below this
  // Gyro z standard deviation over the step below this [deg/s]; <= 0 means
  // automatic: 4 x the white-noise standard deviation N sqrt(f_imu).
  double standstill_gyro_std_dps = 0.0;
  double standstill_min_duration_s = 1.0;  // shorter stops are not used
  // Zero-angular-rate update while standing: heading change per step is
  // zero with this sigma [deg/s * step_s]; it makes the gyro increment a
  // direct bias measurement.
  double zaru_sigma_dps = 1e-4;

  // --- Solve ---
  bool batch = true;  // false: fixed-lag sliding window
  // Sliding window: W steps per solve; the window advances by
  // window_advance_steps and the states leaving it are output (a fixed-lag
  // smoother with lag W - advance .. W). The next window gets a Gaussian
  // prior on its first state: that state's marginal given only the factors
  // before it, from a short extra solve over the leaving steps. The prior is
  // a joint Gaussian in (psi, b, p) with their correlations; the
  // approximation is the linearisation, and the odometry scale is shared by
  // all windows (its correlations are dropped).
  int window_steps = 300;
  int window_advance_steps = 75;
  int max_iterations = 50;
  bool compute_covariance = true;  // sigma_heading_deg per step

  bool IsValid(std::string* why) const;
};

class GaoSmoother {
 public:
  using Options = GaoSmootherOptions;

  struct State {
    double time_s = 0.0;
    double heading_deg = 0.0;        // vehicle heading, [0, 360)
    double sigma_heading_deg = 0.0;  // NaN when not computed
    double east_m = 0.0;
    double north_m = 0.0;
    double gyro_bias_dps = 0.0;
    bool standstill = false;
  };

  struct Summary {
    bool usable = false;  // a solution was produced
    std::string message;  // what failed or was approximated
    int steps = 0;
    int heading_fixes_used = 0;
    int heading_fixes_rejected = 0;  // outside the time span or wrong status
    int position_fixes_used = 0;
    int standstill_segments = 0;
    double standstill_duration_s = 0.0;
    // Alignment from the first standstill, if one starts the run.
    bool aligned_at_standstill = false;
    double alignment_bias_dps = 0.0;
    double alignment_roll_deg = 0.0;   // from the mean specific force; right side down > 0
    double alignment_pitch_deg = 0.0;  // nose up > 0
    int solves = 0;  // window solves: 1 in batch mode (extra marginal solves not counted)
    int iterations = 0;
    double initial_cost = 0.0;
    double final_cost = 0.0;
    bool covariance_ok = false;
    double odometry_scale = 1.0;
    std::string BriefReport() const;
  };

  struct Result {
    std::vector<State> states;
    Summary summary;
  };

  explicit GaoSmoother(const Options& options = Options()) : options_(options) {}

  // `imu` and `wheels` in time order (as io readers return them), `headings`
  // and `positions` in any order. Never throws on data problems: a Result
  // with summary.usable = false says what went wrong.
  Result Run(const std::vector<io::ImuSample>& imu, const std::vector<io::WheelSample>& wheels,
             const std::vector<HeadingMeasurement>& headings,
             const std::vector<PositionMeasurement>& positions = {}) const;

 private:
  Options options_;
};

}  // namespace dualheading::nav
