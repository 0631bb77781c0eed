// PaperExperiment: sensor simulation, one GAO and one SMC run, and the errors
// at the evaluation points.
#include "dualheading/nav/experiment/paper_experiment.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "dualheading/io/angles.h"
#include "dualheading/io/constants.h"

namespace dualheading::nav {
namespace {

// Body (FLU) -> ENU of the vehicle at a state (no roll, as the simulator).
Eigen::Matrix3d BodyToEnu(const solver::VehicleState& s) {
  const double psi = s.heading_deg * io::kDegToRad, th = s.pitch_deg * io::kDegToRad;
  const Eigen::Vector3d x_b(std::cos(th) * std::sin(psi), std::cos(th) * std::cos(psi),
                            std::sin(th));
  const Eigen::Vector3d y_b(-std::cos(psi), std::sin(psi), 0.0);
  Eigen::Matrix3d C;
  C << x_b, y_b, x_b.cross(y_b);
  return C;
}

Eigen::Vector3d VelocityEnu(const solver::VehicleState& s) {
  const double psi = s.heading_deg * io::kDegToRad;
  return s.speed_mps *
         Eigen::Vector3d(std::sin(psi), std::cos(psi), std::tan(s.pitch_deg * io::kDegToRad));
}

double Horizontal(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::hypot(a.x() - b.x(), a.y() - b.y());
}

}  // namespace

GyroModel GyroModelOf(const io::ScenarioImu& imu) {
  GyroModel g;
  g.arw_mdps_rthz = imu.gyro_arw_mdps_rthz[2];
  g.bis_dph = imu.gyro_bis_dph[2];
  g.bias_correlation_time_s = imu.gyro_bias_correlation_s;
  g.stamp = GyroModel::Stamp::kEnd;
  return g;
}

std::vector<io::ImuSample> SimulateIntegratingImu(const solver::VehicleTrajectory& traj,
                                                  const io::ScenarioImu& imu, double duration_s,
                                                  std::uint64_t seed) {
  io::ScenarioImu gyro_only = imu;
  gyro_only.accel_noise_mps2_rthz = 0.0;
  for (double& b : gyro_only.accel_bias_mps2) b = 0.0;
  std::vector<io::ImuSample> out = solver::SimulateImu(traj, gyro_only, 0.0, duration_s, 0.0, seed);
  if (out.size() < 2) return out;
  std::mt19937_64 rng(seed * 104729ULL + 17ULL);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double white = imu.accel_noise_mps2_rthz * std::sqrt(imu.rate_hz);
  const Eigen::Vector3d bias(imu.accel_bias_mps2[0], imu.accel_bias_mps2[1],
                             imu.accel_bias_mps2[2]);
  const Eigen::Vector3d up_g(0.0, 0.0, io::kStandardGravity_mps2);
  solver::VehicleState prev = traj.StateAt(out.front().time_s);
  for (std::size_t k = 0; k < out.size(); ++k) {
    const double t = out[k].time_s;
    const solver::VehicleState s = traj.StateAt(t);
    Eigen::Vector3d f;
    if (k == 0) {
      f = BodyToEnu(s).transpose() * up_g;  // the first sample: at the instant
    } else {
      const double dt = t - out[k - 1].time_s;
      const solver::VehicleState mid = traj.StateAt(t - 0.5 * dt);
      f = BodyToEnu(mid).transpose() * ((VelocityEnu(s) - VelocityEnu(prev)) / dt + up_g);
    }
    for (int j = 0; j < 3; ++j) out[k].accel_mps2[j] = f[j] + bias[j] + white * n01(rng);
    prev = s;
  }
  return out;
}

PaperExperiment::PaperExperiment(const Options& options)
    : options_(options), trajectory_(options.vehicle, options.true_heading_deg) {
  if (!trajectory_.ok()) return;
  double best = -1.0;
  for (double t = options_.vehicle.start_wait_s; t <= trajectory_.duration_s(); t += 0.1) {
    const double d = trajectory_.StateAt(t).pos_enu_m.head<2>().norm();
    if (d > best) {
      best = d;
      far_time_s_ = t;
    }
  }
}

ErrorBudget PaperExperiment::FarBudget() const {
  ErrorBudgetInput in;
  in.gyro = GyroModelOf(options_.imu);
  const solver::VehicleState s = trajectory_.StateAt(far_time_s_);
  in.duration_s = far_time_s_ - options_.vehicle.start_wait_s;
  in.speed_mps = s.distance_m / in.duration_s;
  in.distance_m = s.pos_enu_m.head<2>().norm();
  in.heading_sigma_deg = options_.heading_sigma_deg;
  return ErrorBudget::Compute(in);
}

ErrorBudget PaperExperiment::EndBudget() const {
  ErrorBudgetInput in;
  in.gyro = GyroModelOf(options_.imu);
  const solver::VehicleState s = trajectory_.StateAt(trajectory_.duration_s());
  in.duration_s = trajectory_.duration_s() - options_.vehicle.start_wait_s;
  in.speed_mps = s.distance_m / in.duration_s;
  in.distance_m = s.pos_enu_m.head<2>().norm();
  in.heading_sigma_deg = options_.heading_sigma_deg;
  return ErrorBudget::Compute(in);
}

std::vector<double> PaperExperiment::HeadingErrors(int n, bool stratified,
                                                   std::uint64_t seed) const {
  std::vector<double> out;
  if (n < 1) return out;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    double z = 0.0;
    if (stratified) {
      // Normal quantile of (i + 0.5) / n by bisection on the CDF.
      const double p = (i + 0.5) / n;
      double lo = -10.0, hi = 10.0;
      for (int it = 0; it < 100; ++it) {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
      }
      z = 0.5 * (lo + hi);
    } else {
      z = n01(rng);
    }
    out.push_back(options_.heading_sigma_deg * z);
  }
  if (stratified) std::shuffle(out.begin(), out.end(), rng);
  return out;
}

PaperExperimentRun PaperExperiment::Run(std::uint64_t seed, double heading_error_deg) const {
  PaperExperimentRun run;
  run.heading_error_deg = heading_error_deg;
  if (!trajectory_.ok()) return run;
  const Options& o = options_;
  io::ScenarioImu imu_opt = o.imu;
  std::mt19937_64 rng(seed * 7777ULL + 3ULL);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (double& b : imu_opt.accel_bias_mps2) b = o.accel_bias_sigma_mps2 * n01(rng);
  const double duration = trajectory_.duration_s();
  const auto imu = SimulateIntegratingImu(trajectory_, imu_opt, duration, seed);
  const auto wheels = solver::SimulateWheels(trajectory_, o.wheels, 0.0, duration);
  const double fix_deg = trajectory_.StateAt(o.fix_time_s).heading_deg + heading_error_deg;

  GaoSmoother::Options go;
  go.gyro = GyroModelOf(o.imu);
  go.wheel_circumference_m = o.wheels.circumference_m;
  go.ticks_per_revolution = o.wheels.ticks_per_revolution;
  go.compute_covariance = false;
  HeadingMeasurement h;
  h.time_s = o.fix_time_s;
  h.heading_deg = io::Wrap360_deg(fix_deg);
  h.sigma_deg = o.heading_sigma_deg;
  h.status = HeadingMeasurement::Status::kFixed;
  const auto gao = GaoSmoother(go).Run(imu, wheels, {h});
  if (!gao.summary.usable || gao.states.empty()) return run;
  const auto gao_at = [&](double t) {
    const auto it = std::lower_bound(gao.states.begin(), gao.states.end(), t - 1e-6,
                                     [](const auto& s, double x) { return s.time_s < x; });
    return it == gao.states.end() ? gao.states.back() : *it;
  };
  const auto truth_far = trajectory_.StateAt(far_time_s_);
  const auto g_far = gao_at(far_time_s_), g_end = gao.states.back();
  const auto truth_end = trajectory_.StateAt(g_end.time_s);
  run.gao_far_error_m =
      Horizontal(Eigen::Vector3d(g_far.east_m, g_far.north_m, 0.0), truth_far.pos_enu_m);
  run.gao_end_error_m =
      Horizontal(Eigen::Vector3d(g_end.east_m, g_end.north_m, 0.0), truth_end.pos_enu_m);
  run.gao_end_heading_error_deg = io::AngleDiff_deg(g_end.heading_deg, truth_end.heading_deg);

  if (o.run_smc) {
    SmcNavigator::Options so;
    for (int j = 0; j < 3; ++j) {
      so.gyro[j].arw_mdps_rthz = o.imu.gyro_arw_mdps_rthz[j];
      so.gyro[j].bis_dph = o.imu.gyro_bis_dph[j];
      so.gyro[j].bias_correlation_time_s = o.imu.gyro_bias_correlation_s;
    }
    so.accel_noise_mps2_rthz = std::max(o.imu.accel_noise_mps2_rthz, 1e-6);
    so.accel_bias_sigma_mps2 = o.accel_bias_sigma_mps2;
    so.accel_is_preceding_mean = true;
    so.alignment_s = std::max(0.0, o.vehicle.start_wait_s - 1.0);
    so.initial_heading_sigma_deg = o.heading_sigma_deg;
    so.wheel_circumference_m = o.wheels.circumference_m;
    so.ticks_per_revolution = o.wheels.ticks_per_revolution;
    const auto smc = SmcNavigator(so).Run(
        imu, o.smc_wheel_speed ? wheels : std::vector<io::WheelSample>{}, fix_deg);
    if (!smc.summary.usable || smc.states.empty()) return run;
    const auto it = std::lower_bound(smc.states.begin(), smc.states.end(), far_time_s_ - 1e-6,
                                     [](const auto& s, double x) { return s.time_s < x; });
    const auto& s_far = it == smc.states.end() ? smc.states.back() : *it;
    run.smc_far_error_m = Horizontal(s_far.pos_enu_m, trajectory_.StateAt(s_far.time_s).pos_enu_m);
    run.smc_end_error_m = Horizontal(smc.states.back().pos_enu_m,
                                     trajectory_.StateAt(smc.states.back().time_s).pos_enu_m);
  }
  run.ok = true;
  return run;
}

}  // namespace dualheading::nav
