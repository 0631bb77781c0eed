// SmcNavigator: alignment, strapdown mechanisation in a local level ENU frame
// and the 15-state error EKF (attitude, velocity, position, gyro bias, accel
// bias) with non-holonomic, wheel-speed and zero-velocity updates.
#include "dualheading/nav/fusion/smc_navigator.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dualheading/io/angles.h"
#include "dualheading/nav/fusion/interpolation.h"
#include "dualheading/nav/sensors/specific_force_tilt.h"

namespace dualheading::nav {
namespace {

using io::kDegToRad;
using io::kPi;
using io::kRadToDeg;

constexpr int kN = 15;  // error state: phi(0..2) dv(3..5) dp(6..8) dbg(9..11) dba(12..14)
using Mat15 = Eigen::Matrix<double, kN, kN>;
using Vec15 = Eigen::Matrix<double, kN, 1>;

// Allan-deviation maximum of a first-order Gauss-Markov process (sigma units).
constexpr double kGaussMarkovAllanPeak = 0.6174;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Quaterniond RotationVector(const Eigen::Vector3d& r) {
  const double a = r.norm();
  if (a < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * r.x(), 0.5 * r.y(), 0.5 * r.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, r / a));
}

// Body (FLU) -> ENU rotation from roll, pitch and heading (clockwise from north).
Eigen::Matrix3d AttitudeEnu(double roll, double pitch, double heading) {
  return (Eigen::AngleAxisd(0.5 * kPi - heading, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Kalman update with Joseph form; returns the correction.
template <int kM>
Vec15 Update(const Eigen::Matrix<double, kM, kN>& H, const Eigen::Matrix<double, kM, 1>& r,
             const Eigen::Matrix<double, kM, 1>& sigma, Mat15* P) {
  Eigen::Matrix<double, kM, kM> R = sigma.array().square().matrix().asDiagonal();
  const Eigen::Matrix<double, kM, kM> S = H * (*P) * H.transpose() + R;
  const Eigen::Matrix<double, kN, kM> K = (*P) * H.transpose() * S.inverse();
  const Mat15 I_KH = Mat15::Identity() - K * H;
  *P = I_KH * (*P) * I_KH.transpose() + K * R * K.transpose();
  *P = 0.5 * (*P + P->transpose());
  return K * r;
}

// The IMU in the FLU body frame the mechanisation uses: FRD input has y and z
// flipped.
std::vector<io::ImuSample> ToFlu(const std::vector<io::ImuSample>& imu_in, bool body_flu) {
  std::vector<io::ImuSample> imu = imu_in;
  if (!body_flu)
    for (auto& s : imu) {
      s.gyro_radps.y() = -s.gyro_radps.y();
      s.gyro_radps.z() = -s.gyro_radps.z();
      s.accel_mps2.y() = -s.accel_mps2.y();
      s.accel_mps2.z() = -s.accel_mps2.z();
    }
  return imu;
}

// Per-axis gyro noise in SI units: white rate noise, Gauss-Markov bias sigma
// and its correlation time.
struct GyroNoise {
  Eigen::Vector3d n_g, sigma_bg, tau_bg;
};

GyroNoise PerAxisGyroNoise(const SmcNavigatorOptions& o) {
  GyroNoise noise;
  for (int j = 0; j < 3; ++j) {
    noise.n_g[j] = o.gyro[j].arw_mdps_rthz * 1e-3 * kDegToRad;
    noise.sigma_bg[j] =
        std::max(o.gyro[j].bis_dph / 3600.0 / kGaussMarkovAllanPeak * kDegToRad, 1e-9);
    noise.tau_bg[j] = o.gyro[j].bias_correlation_time_s;
  }
  return noise;
}

// Start attitude and gyro bias with their uncertainties.
struct Alignment {
  double roll = 0.0, pitch = 0.0;
  Eigen::Vector3d bg = Eigen::Vector3d::Zero(), var_bg;
  double sigma_tilt = 0.01;  // unaligned: 0.6 deg
};

// Mean specific force gives roll and pitch; the mean rate measures the gyro
// bias, combined with its Gauss-Markov prior. Without a usable window the start
// is level with zero gyro offset.
Alignment Align(const std::vector<io::ImuSample>& imu, const SmcNavigatorOptions& o,
                const GyroNoise& noise, SmcNavigator::Summary* sm) {
  Alignment al;
  al.var_bg = noise.sigma_bg.array().square();
  if (!(o.alignment_s > 0.0)) return al;
  const double t0 = imu.front().time_s;
  Eigen::Vector3d sum_f = Eigen::Vector3d::Zero(), sum_w = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& s : imu) {
    if (s.time_s > t0 + o.alignment_s) break;
    sum_f += s.accel_mps2;
    sum_w += s.gyro_radps;
    ++n;
  }
  const double span = std::min(o.alignment_s, imu.back().time_s - t0);
  if (n > 10 && span > 0.0) {
    const Eigen::Vector3d f = sum_f / n, w = sum_w / n;
    const Tilt tilt = TiltFromSpecificForce(f);  // body frame FLU
    al.roll = tilt.roll_rad;
    al.pitch = tilt.pitch_rad;
    for (int j = 0; j < 3; ++j) {
      const double var_mean = noise.n_g[j] * noise.n_g[j] / span;
      const double var_post = 1.0 / (1.0 / al.var_bg[j] + 1.0 / var_mean);
      al.bg[j] = var_post / var_mean * w[j];
      al.var_bg[j] = var_post;
    }
    al.sigma_tilt = std::hypot(o.accel_noise_mps2_rthz / std::sqrt(span), o.accel_bias_sigma_mps2) /
                    o.gravity_mps2;
    al.sigma_tilt = std::max(al.sigma_tilt, 1e-5);
    sm->aligned = true;
    sm->alignment_roll_deg = al.roll * kRadToDeg;
    sm->alignment_pitch_deg = al.pitch * kRadToDeg;
    sm->alignment_gyro_bias_dps = al.bg * kRadToDeg;
  } else {
    sm->message = "alignment window holds too few samples: level start, zero gyro offset";
  }
  return al;
}

Mat15 InitialCovariance(const SmcNavigatorOptions& o, const Alignment& al) {
  Mat15 P = Mat15::Zero();
  P(0, 0) = P(1, 1) = al.sigma_tilt * al.sigma_tilt;
  P(2, 2) = std::pow(o.initial_heading_sigma_deg * kDegToRad, 2);
  P.block<3, 3>(3, 3) = Eigen::Matrix3d::Identity() * 1e-4;
  P.block<3, 3>(6, 6) = Eigen::Matrix3d::Identity() * 1e-6;
  P.block<3, 3>(9, 9) = al.var_bg.asDiagonal();
  const double sigma_ba = std::max(o.accel_bias_sigma_mps2, 1e-6);
  P.block<3, 3>(12, 12) = Eigen::Matrix3d::Identity() * sigma_ba * sigma_ba;
  return P;
}

// Strapdown state between filter updates; the interval accumulators feed the
// covariance step (mean C and f_n) and the wheel residual (forward distance).
struct Strapdown {
  Eigen::Quaterniond q;
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), p = Eigen::Vector3d::Zero();
  Eigen::Vector3d bg = Eigen::Vector3d::Zero(), ba = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_C = Eigen::Matrix3d::Zero();
  Eigen::Vector3d sum_fn = Eigen::Vector3d::Zero();
  double interval_dt = 0.0, ins_forward_m = 0.0;
};

// The mean body rate over (prev, cur] for each axis' stamp convention.
Eigen::Vector3d IntervalRate(const io::ImuSample& prev, const io::ImuSample& cur,
                             const SmcNavigatorOptions& o) {
  Eigen::Vector3d w;
  for (int j = 0; j < 3; ++j)
    w[j] = IntervalMeanRate(o.gyro[static_cast<std::size_t>(j)].stamp, prev.gyro_radps[j],
                            cur.gyro_radps[j]);
  return w;
}

// One mechanisation step from `prev` to `cur` over dt, at mid-interval attitude.
void Mechanise(const io::ImuSample& prev, const io::ImuSample& cur, double dt,
               const SmcNavigatorOptions& o, const Eigen::Vector3d& g_enu,
               const Eigen::Vector3d& decay_per_s, Strapdown* s) {
  const Eigen::Vector3d w = IntervalRate(prev, cur, o) - s->bg;
  const Eigen::Vector3d f =
      (o.accel_is_preceding_mean ? cur.accel_mps2
                                 : Eigen::Vector3d(0.5 * (prev.accel_mps2 + cur.accel_mps2))) -
      s->ba;
  const Eigen::Quaterniond q_mid = (s->q * RotationVector(0.5 * w * dt)).normalized();
  const Eigen::Matrix3d C_mid = q_mid.toRotationMatrix();
  const Eigen::Vector3d fn = C_mid * f;
  const Eigen::Vector3d a = fn + g_enu;
  const Eigen::Vector3d v_old = s->v;
  s->p += s->v * dt + 0.5 * a * dt * dt;
  s->v += a * dt;
  s->ins_forward_m += (C_mid.transpose() * (0.5 * (v_old + s->v))).x() * dt;
  s->q = (s->q * RotationVector(w * dt)).normalized();
  s->bg = s->bg.cwiseProduct((-dt * decay_per_s).array().exp().matrix());
  s->sum_C += C_mid * dt;
  s->sum_fn += fn * dt;
  s->interval_dt += dt;
}

// Covariance step over the interval with the mean C and f_n.
void PropagateCovariance(const Strapdown& s, const SmcNavigatorOptions& o, const GyroNoise& noise,
                         const Eigen::Vector3d& decay_per_s, Mat15* P) {
  const double T = s.interval_dt;
  const Eigen::Matrix3d C = s.sum_C / T;
  const Eigen::Vector3d fn_mean = s.sum_fn / T;
  Mat15 F = Mat15::Zero();
  F.block<3, 3>(0, 9) = -C;
  F.block<3, 3>(3, 0) = -Skew(fn_mean);
  F.block<3, 3>(3, 12) = -C;
  F.block<3, 3>(6, 3) = Eigen::Matrix3d::Identity();
  F.block<3, 3>(9, 9) = -Eigen::Matrix3d(decay_per_s.asDiagonal());
  const Mat15 FT = F * T;
  const Mat15 Phi = Mat15::Identity() + FT + 0.5 * FT * FT;
  Mat15 Qc = Mat15::Zero();
  Qc.block<3, 3>(0, 0) = C * noise.n_g.array().square().matrix().asDiagonal() * C.transpose();
  Qc.block<3, 3>(3, 3) =
      Eigen::Matrix3d::Identity() * o.accel_noise_mps2_rthz * o.accel_noise_mps2_rthz;
  Qc.block<3, 3>(9, 9) =
      (2.0 * decay_per_s.array() * noise.sigma_bg.array().square()).matrix().asDiagonal();
  // Van Loan to second order: Qd ~ Qc T + (F Qc + Qc F^T) T^2 / 2.
  const Mat15 Qd = Qc * T + 0.5 * (F * Qc + Qc * F.transpose()) * T * T;
  *P = Phi * (*P) * Phi.transpose() + 0.5 * (Qd + Qd.transpose());
}

// Cumulative middle-wheel distance against time.
struct WheelDistance {
  std::vector<double> tw, dw;
};

// ZUPT at standstill, otherwise NHC with (if wheels) the wheel forward speed;
// returns the error-state correction.
Vec15 VelocityUpdate(const Strapdown& s, const WheelDistance* wheels, double t_last, double t,
                     const SmcNavigatorOptions& o, Mat15* P, SmcNavigator::Summary* sm) {
  const double T = s.interval_dt;
  Vec15 dx = Vec15::Zero();
  const Eigen::Matrix3d Cn = s.q.toRotationMatrix();
  const Eigen::Matrix3d Ct = Cn.transpose();
  bool standstill = false;
  if (wheels) {
    const double d_wheel =
        Interpolate(wheels->tw, wheels->dw, t) - Interpolate(wheels->tw, wheels->dw, t_last);
    standstill = std::abs(d_wheel) / T < o.standstill_speed_mps;
    if (standstill) {
      Eigen::Matrix<double, 3, kN> H = Eigen::Matrix<double, 3, kN>::Zero();
      H.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity();
      dx = Update<3>(H, -s.v, Eigen::Vector3d::Constant(o.zupt_sigma_mps), P);
      ++sm->zupt_updates;
    }
  }
  if (standstill) return dx;
  // Body velocity v_b = C^T v: d v_b = C^T dv + C^T [v x] phi.
  const Eigen::Matrix3d Hphi = Ct * Skew(s.v), Hv = Ct;
  const Eigen::Vector3d vb = Ct * s.v;
  if (wheels) {
    const double d_wheel =
        Interpolate(wheels->tw, wheels->dw, t) - Interpolate(wheels->tw, wheels->dw, t_last);
    Eigen::Matrix<double, 3, kN> H = Eigen::Matrix<double, 3, kN>::Zero();
    H.block<3, 3>(0, 0) = Hphi;
    H.block<3, 3>(0, 3) = Hv;
    // Forward speed residual from the interval's distance: wheel minus the
    // strapdown's forward distance, so the comparison has no lag.
    const Eigen::Vector3d r((d_wheel - s.ins_forward_m) / T, -vb.y(), -vb.z());
    dx = Update<3>(H, r, Eigen::Vector3d(o.wheel_speed_sigma_mps, o.nhc_sigma_mps, o.nhc_sigma_mps),
                   P);
    ++sm->wheel_updates;
  } else {
    Eigen::Matrix<double, 2, kN> H = Eigen::Matrix<double, 2, kN>::Zero();
    H.block<2, 3>(0, 0) = Hphi.bottomRows<2>();
    H.block<2, 3>(0, 3) = Hv.bottomRows<2>();
    dx = Update<2>(H, Eigen::Vector2d(-vb.y(), -vb.z()), Eigen::Vector2d::Constant(o.nhc_sigma_mps),
                   P);
  }
  ++sm->nhc_updates;
  return dx;
}

// Inject the correction (C_true = (I + [phi x]) C_hat) and restart the interval.
void Inject(const Vec15& dx, bool estimate_accel_bias, Strapdown* s) {
  s->q = (RotationVector(dx.segment<3>(0)) * s->q).normalized();
  s->v += dx.segment<3>(3);
  s->p += dx.segment<3>(6);
  s->bg += dx.segment<3>(9);
  if (estimate_accel_bias) s->ba += dx.segment<3>(12);
  s->sum_C.setZero();
  s->sum_fn.setZero();
  s->interval_dt = 0.0;
  s->ins_forward_m = 0.0;
}

SmcNavigator::State MakeState(double t, const Strapdown& s, const Mat15& P) {
  SmcNavigator::State st;
  st.time_s = t;
  const Eigen::Matrix3d C = s.q.toRotationMatrix();
  st.heading_deg = io::Wrap360_deg(std::atan2(C(0, 0), C(1, 0)) * kRadToDeg);
  st.pitch_deg = std::asin(std::clamp(C(2, 0), -1.0, 1.0)) * kRadToDeg;
  st.roll_deg = std::atan2(C(2, 1), C(2, 2)) * kRadToDeg;
  st.sigma_heading_deg = std::sqrt(P(2, 2)) * kRadToDeg;
  st.pos_enu_m = s.p;
  st.vel_enu_mps = s.v;
  st.sigma_horizontal_m = std::sqrt(P(6, 6) + P(7, 7));
  st.gyro_bias_dps = s.bg * kRadToDeg;
  return st;
}

}  // namespace

bool SmcNavigatorOptions::IsValid(std::string* why) const {
  const auto fail = [why](const char* m) {
    *why = m;
    return false;
  };
  for (const GyroModel& axis : gyro) {
    if (!(axis.arw_mdps_rthz > 0.0) || !(axis.bis_dph >= 0.0))
      return fail("gyro arw_mdps_rthz must be > 0 and bis_dph >= 0");
    if (!(axis.bias_correlation_time_s > 0.0))
      return fail("gyro bias_correlation_time_s must be > 0");
  }
  if (!(accel_noise_mps2_rthz > 0.0) || !(accel_bias_sigma_mps2 >= 0.0))
    return fail("accel_noise_mps2_rthz must be > 0 and accel_bias_sigma_mps2 >= 0");
  if (!(gravity_mps2 > 0.0)) return fail("gravity_mps2 must be > 0");
  if (!(alignment_s >= 0.0)) return fail("alignment_s must be >= 0");
  if (!(initial_heading_sigma_deg > 0.0)) return fail("initial_heading_sigma_deg must be > 0");
  if (!(update_interval_s > 0.0)) return fail("update_interval_s must be > 0");
  if (!(nhc_sigma_mps > 0.0) || !(wheel_speed_sigma_mps > 0.0) || !(zupt_sigma_mps > 0.0))
    return fail("nhc, wheel speed and zupt sigmas must be > 0");
  if (!(wheel_circumference_m > 0.0) || !(ticks_per_revolution > 0.0))
    return fail("wheel_circumference_m and ticks_per_revolution must be > 0");
  return true;
}

std::string SmcNavigator::Summary::BriefReport() const {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "SMC %s: %d IMU samples, %d NHC, %d wheel-speed, %d ZUPT updates%s (roll %.3f, "
                "pitch %.3f deg)%s%s",
                usable ? "ok" : "FAILED", imu_samples, nhc_updates, wheel_updates, zupt_updates,
                aligned ? ", aligned" : ", not aligned", alignment_roll_deg, alignment_pitch_deg,
                message.empty() ? "" : ": ", message.c_str());
  return buf;
}

SmcNavigator::Result SmcNavigator::Run(const std::vector<io::ImuSample>& imu_in,
                                       const std::vector<io::WheelSample>& wheels,
                                       double initial_heading_deg) const {
  Result result;
  Summary& sm = result.summary;
  const Options& o = options_;
  if (!o.IsValid(&sm.message)) return result;
  if (imu_in.size() < 2) {
    sm.message = "need at least 2 IMU samples";
    return result;
  }
  if (!std::isfinite(initial_heading_deg)) {
    sm.message = "initial heading is not finite";
    return result;
  }
  const std::vector<io::ImuSample> imu = ToFlu(imu_in, o.body_flu);
  const double t0 = imu.front().time_s;
  const Eigen::Vector3d g_enu(0.0, 0.0, -o.gravity_mps2);
  const GyroNoise noise = PerAxisGyroNoise(o);
  const Alignment al = Align(imu, o, noise, &sm);

  Strapdown s;
  s.q = Eigen::Quaterniond(AttitudeEnu(al.roll, al.pitch, initial_heading_deg * kDegToRad));
  s.bg = al.bg;
  Mat15 P = InitialCovariance(o, al);

  WheelDistance wheel_distance;
  const bool use_wheels = wheels.size() >= 2;
  if (use_wheels) {
    const double m_per_tick = o.wheel_circumference_m / o.ticks_per_revolution;
    for (const auto& w : wheels) {
      wheel_distance.tw.push_back(w.time_s);
      wheel_distance.dw.push_back(0.5 * static_cast<double>(w.left_ticks + w.right_ticks) *
                                  m_per_tick);
    }
  }

  result.states.push_back(MakeState(t0, s, P));
  double t_last = t0;
  const Eigen::Vector3d decay_per_s = noise.tau_bg.cwiseInverse();
  for (std::size_t k = 1; k < imu.size(); ++k) {
    const double dt = imu[k].time_s - imu[k - 1].time_s;
    if (!(dt > 0.0) || dt > 1.0) {
      // Integrated across (a gap) or skipped (a repeat / reversal); said once.
      if (sm.message.find("IMU time gap") == std::string::npos)
        sm.message += (sm.message.empty() ? "" : "; ") +
                      std::string("IMU time gap (> 1 s) or non-increasing time");
      if (!(dt > 0.0)) continue;
    }
    Mechanise(imu[k - 1], imu[k], dt, o, g_enu, decay_per_s, &s);
    ++sm.imu_samples;

    const double t = imu[k].time_s;
    const bool last = k + 1 == imu.size();
    if (t - t_last + 1e-9 < o.update_interval_s && !last) continue;

    PropagateCovariance(s, o, noise, decay_per_s, &P);
    const Vec15 dx =
        VelocityUpdate(s, use_wheels ? &wheel_distance : nullptr, t_last, t, o, &P, &sm);
    Inject(dx, o.accel_bias_sigma_mps2 > 0.0, &s);
    result.states.push_back(MakeState(t, s, P));
    t_last = t;
  }
  sm.usable = true;
  return result;
}

}  // namespace dualheading::nav
