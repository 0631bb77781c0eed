// PaperExperiment: the simulated experiment of the paper (1600 m city loop in
// 275 s, Table I gyro, initial heading error sigma 0.4 deg, no GNSS heading
// after the start) run through GaoSmoother and SmcNavigator, with the
// position errors at the loop's farthest point and at its end and the
// matching eq. 1-3 predictions of nav::ErrorBudget. Shared by the
// Monte-Carlo benchmark (benchmarks/gao_monte_carlo.cpp) and its ctest-sized
// version. Also SimulateIntegratingImu, the IMU of solver::SimulateImu with an
// integrating (delta-velocity) accelerometer.
#pragma once

#include <cstdint>
#include <vector>

#include "dualheading/io/csv/imu_csv.h"
#include "dualheading/io/csv/wheel_csv.h"
#include "dualheading/io/scenario.h"
#include "dualheading/nav/fusion/error_budget.h"
#include "dualheading/nav/fusion/gao_smoother.h"
#include "dualheading/nav/fusion/smc_navigator.h"
#include "dualheading/solver/sim/trajectory.h"

namespace dualheading::nav {

// solver::SimulateImu's gyro (mean rate over the preceding interval, Table I
// noise) with the accelerometer replaced by the mean specific force over the
// preceding interval, C(t - dt/2)^T (dv/dt + g up), plus the white noise and
// bias of `imu`. solver::SimulateImu samples the specific force at the
// instant; the loop's acceleration steps (every 0.25 m of the speed profile,
// up to 2 m/s^2) then leave trapezoid errors of ~3 mm/s each that random-walk
// into ~2 m of along-track drift over the loop - an artefact of sampling a
// discontinuous signal, not of the sensor model this experiment is about.
std::vector<io::ImuSample> SimulateIntegratingImu(const solver::VehicleTrajectory& trajectory,
                                                  const io::ScenarioImu& imu, double duration_s,
                                                  std::uint64_t seed);

// The z axis of a simulated IMU as a GyroModel: Table I noise, and end-of-
// interval stamps (solver::SimulateImu's gyro is the mean rate over the
// preceding interval).
GyroModel GyroModelOf(const io::ScenarioImu& imu);

struct PaperExperimentOptions {
  // The paper's loop with a 10 s standstill first (alignment, "cold start").
  io::ScenarioVehicle vehicle = [] {
    io::ScenarioVehicle v;
    v.start_wait_s = 10.0;
    return v;
  }();
  io::ScenarioImu imu;  // Table I gyro, 1e-3 m/s^2/rtHz accelerometer noise
  io::ScenarioWheels wheels;
  double true_heading_deg = 30.0;  // initial direction of the loop
  double heading_sigma_deg = 0.4;  // of the one dual-GNSS heading fix at the start
  double fix_time_s = 1.0;         // when that fix is taken (standing)
  // Per-run constant accelerometer bias, N(0, sigma) per axis; an assumed
  // residual of a calibrated MEMS array (the paper gives no accelerometer
  // figures). SMC is told this sigma.
  double accel_bias_sigma_mps2 = 0.01;
  bool run_smc = true;
  bool smc_wheel_speed = false;  // the paper's SMC: strapdown + motion constraints only
};

struct PaperExperimentRun {
  bool ok = false;
  double heading_error_deg = 0.0;  // of the start fix
  // Horizontal position errors [m] at the farthest point of the loop from
  // the start (|u| = vehicle.max_distance_m) and at the end of the loop.
  double gao_far_error_m = 0.0, gao_end_error_m = 0.0;
  double smc_far_error_m = 0.0, smc_end_error_m = 0.0;
  double gao_end_heading_error_deg = 0.0;
};

class PaperExperiment {
 public:
  using Options = PaperExperimentOptions;
  explicit PaperExperiment(const Options& options = Options());

  bool ok() const { return trajectory_.ok(); }
  const Options& options() const { return options_; }
  const solver::VehicleTrajectory& trajectory() const { return trajectory_; }
  // Drive time (excluding the opening standstill) to the farthest point, and
  // the eq. 1-3 budgets for the farthest point and for the loop's end (each
  // with its own t, mean speed v and distance |u| from the start).
  double far_time_s() const { return far_time_s_; }
  ErrorBudget FarBudget() const;
  ErrorBudget EndBudget() const;

  // n initial heading errors of sigma heading_sigma_deg: independent normal
  // draws, or stratified (the normal quantiles at (i + 0.5) / n in an order
  // shuffled by `seed`), which removes the sampling error of the dominant
  // eq. 1 term from an RMS over the n runs.
  std::vector<double> HeadingErrors(int n, bool stratified, std::uint64_t seed) const;

  // One run: independent IMU noise from `seed`, the start fix off by
  // `heading_error_deg`.
  PaperExperimentRun Run(std::uint64_t seed, double heading_error_deg) const;

 private:
  Options options_;
  solver::VehicleTrajectory trajectory_;
  double far_time_s_ = 0.0;  // absolute (from the scenario start)
};

}  // namespace dualheading::nav
