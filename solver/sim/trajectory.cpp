// VehicleTrajectory: loop geometry (straights and quarter circles), a
// forward/backward acceleration-limited speed profile, and the IMU / wheel
// sensors sampled from it.
#include "dualheading/solver/sim/trajectory.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "dualheading/io/angles.h"
#include "dualheading/io/constants.h"

namespace dualheading::solver {
namespace {

constexpr double kTwoPi = 2.0 * io::kPi;

// Allan-deviation maximum of a first-order Gauss-Markov process: 0.6174 sigma
// (at an averaging time of 1.89 tau).
constexpr double kGaussMarkovAllanPeak = 0.6174;

}  // namespace

VehicleTrajectory::VehicleTrajectory(const Options& options, double initial_heading_deg)
    : options_(options) {
  const Options& o = options_;
  heading0_rad_ = initial_heading_deg * io::kDegToRad;
  turn_ = o.clockwise ? 1.0 : -1.0;
  const double r = o.corner_radius_m;
  if (!(o.loop_length_m > 0.0) || !(r > 0.0) || !(o.max_distance_m > 0.0) ||
      !(o.drive_time_s > 0.0) || !(o.accel_max_mps2 > 0.0) || !(o.decel_max_mps2 > 0.0) ||
      !(o.lateral_accel_max_mps2 > 0.0) || o.start_wait_s < 0.0) {
    message_ =
        "vehicle: loop_length_m, corner_radius_m, max_distance_m, drive_time_s and the "
        "acceleration limits must be > 0, start_wait_s >= 0";
    return;
  }
  // Side lengths a (start side) + b = half the perimeter of the sharp
  // rectangle; a from the farthest distance by bisection on the narrow
  // branch (a <= b), where the distance falls monotonically with a.
  const double half = 0.5 * (o.loop_length_m + (8.0 - kTwoPi) * r);
  const double a_lo = 2.0 * r + 1e-3, a_hi = 0.5 * half;
  if (a_hi <= a_lo) {
    message_ = "vehicle: corner_radius_m too large for loop_length_m";
    return;
  }
  BuildPath(a_lo, half - a_lo);
  const double d_max = MaxDistance_m();
  BuildPath(a_hi, half - a_hi);
  const double d_min = MaxDistance_m();
  if (o.max_distance_m > d_max || o.max_distance_m < d_min) {
    char b[200];
    std::snprintf(b, sizeof b,
                  "vehicle: max_distance_m must be in [%.1f, %.1f] for this loop length and "
                  "corner radius",
                  d_min, d_max);
    message_ = b;
    return;
  }
  double lo = a_lo, hi = a_hi;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    BuildPath(mid, half - mid);
    (MaxDistance_m() > o.max_distance_m ? lo : hi) = mid;
  }
  BuildPath(0.5 * (lo + hi), half - 0.5 * (lo + hi));

  // Speed-profile nodes.
  const int n = std::max(2, static_cast<int>(std::ceil(length_m_ / 0.25)));
  ds_m_ = length_m_ / n;
  node_depart_s_.assign(n + 1, 0.0);  // the dwell at each node here, made absolute below
  std::vector<io::ScenarioStop> stops =
      o.stops ? *o.stops
              : std::vector<io::ScenarioStop>{{0.28 * length_m_, 8.0}, {0.66 * length_m_, 6.0}};
  double dwell_total_s = 0.0;
  stop_nodes_.assign(n + 1, false);
  for (const auto& st : stops) {
    if (!(st.at_m > 0.0) || !(st.at_m < length_m_) || !(st.duration_s >= 0.0)) {
      message_ = "vehicle: stops must lie inside (0, loop length) with duration_s >= 0";
      return;
    }
    const int i = std::clamp(static_cast<int>(std::lround(st.at_m / ds_m_)), 1, n - 1);
    stop_nodes_[i] = true;
    node_depart_s_[i] += st.duration_s;
    dwell_total_s += st.duration_s;
  }
  const double moving_s = o.drive_time_s - dwell_total_s;
  std::vector<double> v;
  if (!(moving_s > 0.0) || ProfileTime_s(60.0, &v) > moving_s) {
    message_ = "vehicle: drive_time_s too short for the loop, its stops and the speed limits";
    return;
  }
  if (ProfileTime_s(0.05, &v) < moving_s) {
    message_ = "vehicle: drive_time_s too long (cruise speed below 0.05 m/s)";
    return;
  }
  lo = 0.05;
  hi = 60.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ProfileTime_s(mid, &v) > moving_s ? lo : hi) = mid;
  }
  cruise_mps_ = hi;
  ProfileTime_s(cruise_mps_, &node_v_);

  node_arrive_s_.assign(n + 1, 0.0);
  node_dist3_m_.assign(n + 1, 0.0);
  double t = 0.0;
  for (int i = 0; i <= n; ++i) {
    if (i > 0) {
      t += 2.0 * ds_m_ / (node_v_[i - 1] + node_v_[i]);
      const double s_mid = (i - 0.5) * ds_m_;
      const double g = o.grade_amplitude * std::sin(kTwoPi * s_mid / length_m_);
      node_dist3_m_[i] = node_dist3_m_[i - 1] + ds_m_ * std::sqrt(1.0 + g * g);
    }
    node_arrive_s_[i] = t;
    t += node_depart_s_[i];
    node_depart_s_[i] = t;
  }
  duration_s_ = o.start_wait_s + node_arrive_s_[n];
  ok_ = true;
}

void VehicleTrajectory::BuildPath(double a, double b) {
  side_a_m_ = a;
  side_b_m_ = b;
  const double r = options_.corner_radius_m;
  const double arc = 0.25 * kTwoPi * r;
  const double k = turn_ / r;
  const double parts[9][2] = {{0.5 * a - r, 0.0}, {arc, k},           {b - 2.0 * r, 0.0},
                              {arc, k},           {a - 2.0 * r, 0.0}, {arc, k},
                              {b - 2.0 * r, 0.0}, {arc, k},           {0.5 * a - r, 0.0}};
  segments_.clear();
  double s = 0.0, dpsi = 0.0;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  for (const auto& part : parts) {
    Segment seg;
    seg.s0_m = s;
    seg.length_m = part[0];
    seg.curvature_1pm = part[1];
    seg.heading0_rad = dpsi;
    seg.p0_en_m = p;
    segments_.push_back(seg);
    double psi_end = 0.0;  // p becomes the segment's end point
    PathAt(s + seg.length_m, &p, &psi_end, nullptr);
    s += seg.length_m;
    dpsi = seg.heading0_rad + seg.curvature_1pm * seg.length_m;
  }
  length_m_ = s;
}

void VehicleTrajectory::PathAt(double s_m, Eigen::Vector2d* p_en_m, double* dpsi_rad,
                               double* kappa) const {
  std::size_t i = 0;
  while (i + 1 < segments_.size() && s_m >= segments_[i + 1].s0_m) ++i;
  const Segment& seg = segments_[i];
  const double sigma = s_m - seg.s0_m;
  const double psi_a = heading0_rad_ + seg.heading0_rad;
  const double k = seg.curvature_1pm;
  if (k == 0.0) {
    *p_en_m = seg.p0_en_m + sigma * Eigen::Vector2d(std::sin(psi_a), std::cos(psi_a));
  } else {
    *p_en_m = seg.p0_en_m + Eigen::Vector2d((std::cos(psi_a) - std::cos(psi_a + k * sigma)) / k,
                                            (std::sin(psi_a + k * sigma) - std::sin(psi_a)) / k);
  }
  *dpsi_rad = seg.heading0_rad + k * sigma;
  if (kappa) *kappa = k;
}

double VehicleTrajectory::MaxDistance_m() const {
  double best = 0.0;
  Eigen::Vector2d p;
  double dpsi = 0.0;
  for (double s = 0.0; s <= length_m_; s += 0.5) {
    PathAt(s, &p, &dpsi, nullptr);
    best = std::max(best, p.norm());
  }
  return best;
}

double VehicleTrajectory::ProfileTime_s(double cruise_mps, std::vector<double>* v) const {
  const int n = static_cast<int>(node_depart_s_.size()) - 1;
  v->assign(n + 1, cruise_mps);
  Eigen::Vector2d p;
  double dpsi = 0.0;
  for (int i = 0; i <= n; ++i) {
    // Largest curvature on the two intervals touching the node, so that no
    // point between nodes exceeds the lateral limit.
    double kmax = 0.0;
    for (double e : {-ds_m_ * (1.0 - 1e-6), -1e-6, 1e-6, ds_m_ * (1.0 - 1e-6)}) {
      double k = 0.0;
      PathAt(std::clamp(i * ds_m_ + e, 0.0, length_m_), &p, &dpsi, &k);
      kmax = std::max(kmax, std::fabs(k));
    }
    if (kmax > 0.0) (*v)[i] = std::min((*v)[i], std::sqrt(options_.lateral_accel_max_mps2 / kmax));
    if (i == 0 || i == n || stop_nodes_[i]) (*v)[i] = 0.0;
  }
  for (int i = 0; i < n; ++i)
    (*v)[i + 1] =
        std::min((*v)[i + 1], std::sqrt((*v)[i] * (*v)[i] + 2.0 * options_.accel_max_mps2 * ds_m_));
  for (int i = n; i > 0; --i)
    (*v)[i - 1] =
        std::min((*v)[i - 1], std::sqrt((*v)[i] * (*v)[i] + 2.0 * options_.decel_max_mps2 * ds_m_));
  double t = 0.0;
  for (int i = 0; i < n; ++i) t += 2.0 * ds_m_ / ((*v)[i] + (*v)[i + 1]);
  return t;
}

double VehicleTrajectory::TravelledDistance_m(double s_m) const {
  if (node_dist3_m_.empty()) return s_m;
  const double x = std::clamp(s_m / ds_m_, 0.0, static_cast<double>(node_dist3_m_.size() - 1));
  const std::size_t i = std::min(static_cast<std::size_t>(x), node_dist3_m_.size() - 2);
  const double f = x - static_cast<double>(i);
  return node_dist3_m_[i] + f * (node_dist3_m_[i + 1] - node_dist3_m_[i]);
}

VehicleState VehicleTrajectory::StateAt(double t_s) const {
  VehicleState st;
  st.t_s = t_s;
  if (!ok_) return st;
  const int n = static_cast<int>(node_v_.size()) - 1;
  const double tau = t_s - options_.start_wait_s;
  double s = 0.0, v = 0.0, a = 0.0;
  if (tau >= node_arrive_s_[n]) {
    s = length_m_;
  } else if (tau > 0.0) {
    const auto it = std::upper_bound(node_arrive_s_.begin(), node_arrive_s_.end(), tau);
    const int i = static_cast<int>(it - node_arrive_s_.begin()) - 1;
    if (tau < node_depart_s_[i]) {
      s = i * ds_m_;  // standing at a stop
    } else {
      const double v0 = node_v_[i], v1 = node_v_[i + 1];
      a = (v1 * v1 - v0 * v0) / (2.0 * ds_m_);
      const double dt = tau - node_depart_s_[i];
      s = std::min(i * ds_m_ + v0 * dt + 0.5 * a * dt * dt, (i + 1) * ds_m_);
      v = std::max(0.0, v0 + a * dt);
    }
  }
  Eigen::Vector2d p;
  double dpsi = 0.0, k = 0.0;
  PathAt(s, &p, &dpsi, &k);
  const double L = length_m_, A = options_.grade_amplitude;
  const double g = A * std::sin(kTwoPi * s / L);
  const double dg_ds = A * kTwoPi / L * std::cos(kTwoPi * s / L);
  st.pos_enu_m = Eigen::Vector3d(p.x(), p.y(), A * L / kTwoPi * (1.0 - std::cos(kTwoPi * s / L)));
  st.heading_change_rad = dpsi;
  st.heading_deg = io::Wrap360_deg((heading0_rad_ + dpsi) * io::kRadToDeg);
  st.pitch_deg = std::atan(g) * io::kRadToDeg;
  st.distance_m = s;
  st.speed_mps = v;
  st.accel_mps2 = v > 0.0 || a > 0.0 ? a : 0.0;
  st.curvature_1pm = k;
  st.pitch_rate_radps = dg_ds * v / (1.0 + g * g);
  st.moving = v > 0.0;
  return st;
}

ScenarioPose VehiclePose(const io::Scenario& s, const VehicleState& state) {
  return {io::Wrap360_deg(state.heading_deg + s.mounting_yaw_deg),
          state.pitch_deg + s.motion.pitch_deg + s.mounting_pitch_deg};
}

std::vector<io::ImuSample> SimulateImu(const VehicleTrajectory& traj, const io::ScenarioImu& imu,
                                       double start_tow_s, double duration_s, double lat_deg,
                                       std::uint64_t seed) {
  std::vector<io::ImuSample> out;
  if (!traj.ok() || !(imu.rate_hz > 0.0) || !(duration_s >= 0.0)) return out;
  const double dt = 1.0 / imu.rate_hz;
  const long n = static_cast<long>(std::floor(duration_s * imu.rate_hz + 1e-9)) + 1;
  std::mt19937_64 rng(seed * 7919ULL + 101ULL);
  std::normal_distribution<double> n01(0.0, 1.0);
  double gyro_white_radps[3], bias_sigma_radps[3], bias_radps[3];
  const double phi =
      imu.gyro_bias_correlation_s > 0.0 ? std::exp(-dt / imu.gyro_bias_correlation_s) : 1.0;
  for (int j = 0; j < 3; ++j) {
    gyro_white_radps[j] = imu.gyro_arw_mdps_rthz[j] * 1e-3 * std::sqrt(imu.rate_hz) * io::kDegToRad;
    bias_sigma_radps[j] = imu.gyro_bis_dph[j] / 3600.0 / kGaussMarkovAllanPeak * io::kDegToRad;
    bias_radps[j] = bias_sigma_radps[j] * n01(rng);  // stationary start
  }
  const double accel_white = imu.accel_noise_mps2_rthz * std::sqrt(imu.rate_hz);
  const double lat = lat_deg * io::kDegToRad;
  const Eigen::Vector3d earth_enu =
      io::kOmegaEarthGps_radps * Eigen::Vector3d(0.0, std::cos(lat), std::sin(lat));
  out.reserve(n);
  for (long k = 0; k < n; ++k) {
    const double t = k * dt;
    const VehicleState s = traj.StateAt(t);
    const double psi = s.heading_deg * io::kDegToRad, th = s.pitch_deg * io::kDegToRad;
    // Body axes (x forward, y left, z up) in ENU.
    const Eigen::Vector3d x_b(std::cos(th) * std::sin(psi), std::cos(th) * std::cos(psi),
                              std::sin(th));
    const Eigen::Vector3d y_b(-std::cos(psi), std::sin(psi), 0.0);
    const Eigen::Vector3d z_b = x_b.cross(y_b);
    // Rates are the mean over the preceding sample interval, as an
    // integrating gyro reports them, so that sum(rate dt) is the exact
    // attitude change. Clockwise heading rate = negative rotation about up;
    // nose-up pitch is a negative rotation about the left axis.
    double psi_dot = 0.0, theta_dot = 0.0, th_mid = th;
    if (k > 0) {
      const VehicleState p = traj.StateAt(t - dt), m = traj.StateAt(t - 0.5 * dt);
      psi_dot = (s.heading_change_rad - p.heading_change_rad) / dt;
      theta_dot = (s.pitch_deg - p.pitch_deg) * io::kDegToRad / dt;
      th_mid = m.pitch_deg * io::kDegToRad;
    }
    Eigen::Vector3d w_b(-psi_dot * std::sin(th_mid), -theta_dot, -psi_dot * std::cos(th_mid));
    if (imu.earth_rate)
      w_b += Eigen::Vector3d(x_b.dot(earth_enu), y_b.dot(earth_enu), z_b.dot(earth_enu));
    // Acceleration in ENU: along-track, centripetal (toward the turn), vertical
    // from the grade; specific force adds the reaction to gravity.
    const Eigen::Vector3d t_h(std::sin(psi), std::cos(psi), 0.0);
    const Eigen::Vector3d right(std::cos(psi), -std::sin(psi), 0.0);
    const double grade = std::tan(th);
    const double up_acc =
        grade * s.accel_mps2 + (1.0 + grade * grade) * s.pitch_rate_radps * s.speed_mps;
    const Eigen::Vector3d a_enu = s.accel_mps2 * t_h +
                                  s.speed_mps * s.speed_mps * s.curvature_1pm * right +
                                  Eigen::Vector3d(0.0, 0.0, up_acc);
    const Eigen::Vector3d f_enu = a_enu + Eigen::Vector3d(0.0, 0.0, io::kStandardGravity_mps2);
    io::ImuSample sample;
    sample.time_s = start_tow_s + t;
    for (int j = 0; j < 3; ++j) {
      const double true_rate = w_b[j];
      sample.gyro_radps[j] = true_rate + imu.gyro_turn_on_bias_dps[j] * io::kDegToRad +
                             bias_radps[j] + gyro_white_radps[j] * n01(rng);
      bias_radps[j] = phi * bias_radps[j] +
                      bias_sigma_radps[j] * std::sqrt(std::max(0.0, 1.0 - phi * phi)) * n01(rng);
    }
    const Eigen::Vector3d f_b(x_b.dot(f_enu), y_b.dot(f_enu), z_b.dot(f_enu));
    for (int j = 0; j < 3; ++j)
      sample.accel_mps2[j] = f_b[j] + imu.accel_bias_mps2[j] + accel_white * n01(rng);
    out.push_back(sample);
  }
  return out;
}

std::vector<io::WheelSample> SimulateWheels(const VehicleTrajectory& traj,
                                            const io::ScenarioWheels& wheels, double start_tow_s,
                                            double duration_s) {
  std::vector<io::WheelSample> out;
  if (!traj.ok() || !(wheels.rate_hz > 0.0) || !(wheels.circumference_m > 0.0) ||
      !(wheels.ticks_per_revolution > 0.0) || !(duration_s >= 0.0))
    return out;
  const long n = static_cast<long>(std::floor(duration_s * wheels.rate_hz + 1e-9)) + 1;
  const double ticks_per_m = wheels.ticks_per_revolution / wheels.circumference_m;
  out.reserve(n);
  for (long k = 0; k < n; ++k) {
    const double t = k / wheels.rate_hz;
    const VehicleState s = traj.StateAt(t);
    const double d = traj.TravelledDistance_m(s.distance_m);
    // Clockwise heading change: the right wheel is on the inside.
    const double half = 0.5 * wheels.track_width_m * s.heading_change_rad;
    io::WheelSample w;
    w.time_s = start_tow_s + t;
    w.left_ticks = static_cast<long long>(
        std::floor((d + half) * (1.0 + wheels.scale_error_left) * ticks_per_m + 1e-9));
    w.right_ticks = static_cast<long long>(
        std::floor((d - half) * (1.0 + wheels.scale_error_right) * ticks_per_m + 1e-9));
    out.push_back(w);
  }
  return out;
}

}  // namespace dualheading::solver
