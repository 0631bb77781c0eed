// Synthetic drive for the GAO tests: 10 s standstill, a winding loop at
// 5.8 m/s with a 10 s stop, 10 s standstill at the end; 200 Hz gyro with white
// noise of known ARW and a constant bias, 50 Hz wheel ticks, dual-GNSS heading
// fixes (sigma 0.2 deg, 1 Hz) with a 60 s gap. Gyro samples are stamped at
// the end of their interval.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "dualheading/io/angles.h"
#include "dualheading/io/constants.h"
#include "dualheading/io/csv/heading_csv.h"
#include "dualheading/io/csv/imu_csv.h"
#include "dualheading/io/csv/wheel_csv.h"
#include "dualheading/nav/fusion/gao_smoother.h"

namespace dualheading::test {

// A `fixed` heading row as the CLI tests write the simulated fixes for `fuse`
// (pitch sigma, length, satellites and ratio are placeholders fuse ignores).
inline io::HeadingRecord FixedHeadingRecord(int gps_week, double tow_s, double heading_deg,
                                            double sigma_heading_deg) {
  io::HeadingRecord r;
  r.gps_week = gps_week;
  r.tow_s = tow_s;
  r.status = io::HeadingStatus::kFixed;
  r.heading_deg = heading_deg;
  r.sigma_heading_deg = sigma_heading_deg;
  r.sigma_pitch_deg = 0.4;
  r.length_m = 1.0;
  r.num_sats = 10;
  r.ratio = 5.0;
  return r;
}

struct GaoSimulation {
  double imu_hz = 200.0;
  double wheel_hz = 50.0;
  double duration_s = 295.0;
  double cruise_mps = 5.8;
  double yaw_amplitude_radps = 0.06;
  double heading0_deg = 30.0;
  double gyro_bias_dps = 0.05;
  double arw_mdps_rthz = 1.54;
  double fix_sigma_deg = 0.2;
  double gap_begin_s = 120.0, gap_end_s = 180.0;
  double wheel_circumference_m = 2.0;
  double ticks_per_revolution = 1000.0;
  unsigned seed = 1234;

  std::vector<io::ImuSample> imu;
  std::vector<io::WheelSample> wheels;
  std::vector<nav::HeadingMeasurement> fixes;

  // Speed profile: standstills at [0,10], [220,230], [285,end], 5 s ramps.
  double Speed(double t) const {
    const auto ramp = [](double x) {
      return x <= 0 ? 0.0 : x >= 1 ? 1.0 : 0.5 - 0.5 * std::cos(io::kPi * x);
    };
    const double up1 = ramp((t - 10.0) / 5.0), down1 = 1.0 - ramp((t - 215.0) / 5.0);
    const double up2 = ramp((t - 230.0) / 5.0), down2 = 1.0 - ramp((t - 280.0) / 5.0);
    if (t < 222.5) return cruise_mps * up1 * down1;
    return cruise_mps * up2 * down2;
  }
  // Counter-clockwise yaw rate (z up), zero while standing.
  double YawRate(double t) const {
    return Speed(t) / cruise_mps * yaw_amplitude_radps * std::sin(2 * io::kPi * (t - 10.0) / 90.0);
  }

  // Truth on a fine grid (heading clockwise from north, radians; distance).
  std::vector<double> fine_t, fine_psi, fine_dist, fine_east, fine_north;
  double TrueHeadingRad(double t) const { return Lookup(fine_psi, t); }
  double TrueHeadingDeg(double t) const { return TrueHeadingRad(t) * io::kRadToDeg; }

  void Generate() {
    const double fine_dt = 1e-3;
    const int n = static_cast<int>(duration_s / fine_dt) + 1;
    fine_t.resize(n);
    fine_psi.resize(n);
    fine_dist.resize(n);
    fine_east.assign(n, 0.0);
    fine_north.assign(n, 0.0);
    fine_psi[0] = heading0_deg * io::kDegToRad;
    fine_dist[0] = 0.0;
    for (int i = 0; i < n; ++i) {
      fine_t[i] = i * fine_dt;
      if (i == 0) continue;
      const double tm = (i - 0.5) * fine_dt;  // midpoint rule
      fine_psi[i] = fine_psi[i - 1] - YawRate(tm) * fine_dt;
      fine_dist[i] = fine_dist[i - 1] + Speed(tm) * fine_dt;
      const double psi_mid = 0.5 * (fine_psi[i] + fine_psi[i - 1]);
      fine_east[i] = fine_east[i - 1] + Speed(tm) * fine_dt * std::sin(psi_mid);
      fine_north[i] = fine_north[i - 1] + Speed(tm) * fine_dt * std::cos(psi_mid);
    }
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    const double arw_rad_rts = arw_mdps_rthz * 1e-3 * io::kDegToRad;
    imu.clear();
    for (int i = 0; i * (1.0 / imu_hz) <= duration_s; ++i) {
      io::ImuSample s;
      s.time_s = i / imu_hz;
      // The gyro sample is the mean rate over the sample period that ends at
      // its stamp (the IMU CSV convention, nav::GyroModel::Stamp::kEnd), as
      // delta-angle IMUs report it.
      const double rate =
          -(Lookup(fine_psi, s.time_s) - Lookup(fine_psi, s.time_s - 1.0 / imu_hz)) * imu_hz;
      s.gyro_radps = Eigen::Vector3d(
          0.001 * g(rng), 0.001 * g(rng),
          rate + gyro_bias_dps * io::kDegToRad + arw_rad_rts * std::sqrt(imu_hz) * g(rng));
      s.accel_mps2 = Eigen::Vector3d(0.02 * g(rng), 0.02 * g(rng), 9.81 + 0.02 * g(rng));
      imu.push_back(s);
    }
    wheels.clear();
    const double m_per_tick = wheel_circumference_m / ticks_per_revolution;
    const double half_track_m = 0.8;
    for (int i = 0; i * (1.0 / wheel_hz) <= duration_s; ++i) {
      io::WheelSample w;
      w.time_s = i / wheel_hz;
      const double d = Lookup(fine_dist, w.time_s);
      const double turn = -(Lookup(fine_psi, w.time_s) - fine_psi[0]);  // ccw angle
      w.left_ticks = static_cast<long long>(std::floor((d - half_track_m * turn) / m_per_tick));
      w.right_ticks = static_cast<long long>(std::floor((d + half_track_m * turn) / m_per_tick));
      wheels.push_back(w);
    }
    fixes.clear();
    for (double t = 1.0; t <= duration_s - 1.0; t += 1.0) {
      if (t >= gap_begin_s && t < gap_end_s) continue;
      nav::HeadingMeasurement h;
      h.time_s = t;
      h.heading_deg = io::Wrap360_deg(TrueHeadingDeg(t) + fix_sigma_deg * g(rng));
      h.sigma_deg = fix_sigma_deg;
      h.status = nav::HeadingMeasurement::Status::kFixed;
      fixes.push_back(h);
    }
  }

  // True position (east, north) relative to the start [m].
  double TrueEast(double t) const { return Lookup(fine_east, t); }
  double TrueNorth(double t) const { return Lookup(fine_north, t); }

  // The fixes while standing at the start (t < 10 s), each shared_deg off the
  // truth and reporting sigma_deg: a standstill's shared error.
  std::vector<nav::HeadingMeasurement> StandstillFixesSharing(double shared_deg,
                                                              double sigma_deg) const {
    std::vector<nav::HeadingMeasurement> out;
    for (auto h : fixes) {
      if (h.time_s >= 10.0) continue;
      h.heading_deg = io::Wrap360_deg(h.heading_deg + shared_deg);
      h.sigma_deg = sigma_deg;
      out.push_back(h);
    }
    return out;
  }

  nav::GaoSmoother::Options SmootherOptions() const {
    nav::GaoSmoother::Options o;
    o.gyro.arw_mdps_rthz = arw_mdps_rthz;
    o.wheel_circumference_m = wheel_circumference_m;
    o.ticks_per_revolution = ticks_per_revolution;
    return o;
  }

 private:
  double Lookup(const std::vector<double>& v, double t) const {
    const double x = t / (fine_t[1] - fine_t[0]);
    const int i = std::clamp(static_cast<int>(x), 0, static_cast<int>(v.size()) - 2);
    const double a = x - i;
    return v[i] + a * (v[i + 1] - v[i]);
  }
};

// Angle difference a - b wrapped to (-180, 180] degrees.
}  // namespace dualheading::test
