// GyroHeadingPredictor: z-gyro heading propagation and its two-state filter.
#include "dualheading/nav/fusion/gyro_heading_predictor.h"

#include <algorithm>
#include <cmath>

#include "dualheading/io/angles.h"
#include "dualheading/io/constants.h"
#include "dualheading/nav/sensors/allan_deviation.h"
#include "dualheading/nav/sensors/sample_spacing.h"

namespace dualheading::nav {

namespace {
using io::kDegToRad;
using io::kRadToDeg;

}  // namespace

bool GyroHeadingPredictorOptions::IsValid(std::string* why) const {
  const auto fail = [why](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!gyro.IsValid(why)) return false;
  if (!std::isfinite(initial_bias_dps)) return fail("initial bias must be finite");
  if (!(max_sample_gap_s > 0.0)) return fail("max sample gap must be > 0");
  if (!(min_sigma_deg >= 0.0)) return fail("min sigma must be >= 0");
  if (!(scale_factor_sigma >= 0.0)) return fail("scale factor sigma must be >= 0");
  if (!std::isfinite(mounting_yaw_deg)) return fail("mounting yaw must be finite");
  if (!(standstill_window_s > 0.0) || !(standstill_std_factor > 0.0) ||
      !(standstill_max_rate_dps > 0.0) || !(standstill_accel_change_mps2 > 0.0) ||
      !(standstill_min_duration_s >= 0.0))
    return fail("standstill thresholds must be > 0");
  return true;
}

GyroHeadingPredictor::GyroHeadingPredictor(const Options& options, std::vector<io::ImuSample> imu)
    : options_(options) {
  sign_ = options_.gyro.HeadingSign();
  arw_deg_rts_ = options_.gyro.arw_mdps_rthz * 1e-3;
  b_flicker_dps_ = FlickerCoefficient(options_.gyro.bis_dph) / 3600.0;
  t_.reserve(imu.size());
  gyro_z_.reserve(imu.size());
  for (const io::ImuSample& s : imu) {
    if (!std::isfinite(s.time_s) || !std::isfinite(s.gyro_radps.z()) ||
        (!t_.empty() && !(s.time_s > t_.back()))) {
      ++dropped_;
      continue;
    }
    t_.push_back(s.time_s);
    gyro_z_.push_back(s.gyro_radps.z());
    accel_mps2_.push_back(s.accel_mps2);
  }
  theta_ = CumulativeZAngle_rad(t_, gyro_z_, options_.gyro.stamp);
  gaps_before_.assign(t_.size(), 0);
  for (std::size_t i = 1; i < t_.size(); ++i) {
    const double dt = t_[i] - t_[i - 1];
    gaps_before_[i] = gaps_before_[i - 1] + (dt > options_.max_sample_gap_s ? 1 : 0);
  }
  x_(1) = options_.initial_bias_dps;
  p_(1, 1) = options_.gyro.turn_on_bias_sigma_dps * options_.gyro.turn_on_bias_sigma_dps;
}

bool GyroHeadingPredictor::Theta(double t_s, double* theta_rad) const {
  if (t_.size() < 2 || !(t_s >= t_.front()) || !(t_s <= t_.back())) return false;
  const auto it = std::upper_bound(t_.begin(), t_.end(), t_s);
  const std::size_t j = it == t_.end() ? t_.size() - 1 : static_cast<std::size_t>(it - t_.begin());
  const std::size_t i = j - 1;
  // Piecewise-constant rate: the cumulative angle is exactly linear in between.
  const double f = (t_s - t_[i]) / (t_[j] - t_[i]);
  *theta_rad = theta_[i] + f * (theta_[j] - theta_[i]);
  return true;
}

bool GyroHeadingPredictor::HasGap(double t0_s, double t1_s) const {
  if (t1_s < t0_s) std::swap(t0_s, t1_s);
  if (t1_s == t0_s) return false;
  // Steps (t_{i-1}, t_i] that overlap [t0, t1]: i from the first sample
  // after t0 to the first sample at or after t1.
  const auto lo = std::upper_bound(t_.begin(), t_.end(), t0_s);
  const auto hi = std::lower_bound(t_.begin(), t_.end(), t1_s);
  if (lo == t_.end() || lo == t_.begin()) return true;
  const std::size_t a = static_cast<std::size_t>(lo - t_.begin());
  const std::size_t b = hi == t_.end() ? t_.size() - 1 : static_cast<std::size_t>(hi - t_.begin());
  return gaps_before_[b] - gaps_before_[a - 1] > 0;
}

bool GyroHeadingPredictor::HeadingChange(double t0_s, double t1_s, double bias_dps,
                                         double* change_deg) const {
  double th0 = 0.0, th1 = 0.0;
  if (!Theta(t0_s, &th0) || !Theta(t1_s, &th1) || HasGap(t0_s, t1_s)) return false;
  *change_deg = sign_ * ((th1 - th0) * kRadToDeg - bias_dps * (t1_s - t0_s));
  return true;
}

double GyroHeadingPredictor::GyroVariance(double dt_s) const {
  const double dt = std::abs(dt_s);
  return arw_deg_rts_ * arw_deg_rts_ * dt + std::pow(b_flicker_dps_ * dt, 2);
}

GyroHeadingPredictor::BiasEstimate GyroHeadingPredictor::EstimateBias(double begin_s,
                                                                      double end_s) const {
  BiasEstimate e;
  e.begin_s = begin_s;
  e.end_s = end_s;
  if (!(end_s > begin_s)) {
    e.message = "empty interval";
    return e;
  }
  double th0 = 0.0, th1 = 0.0;
  if (!Theta(begin_s, &th0) || !Theta(end_s, &th1)) {
    e.message = "interval outside the IMU log";
    return e;
  }
  if (HasGap(begin_s, end_s)) {
    e.message = "IMU gap in the interval";
    return e;
  }
  const auto lo = std::lower_bound(t_.begin(), t_.end(), begin_s);
  const auto hi = std::upper_bound(t_.begin(), t_.end(), end_s);
  e.samples = static_cast<int>(hi - lo);
  if (e.samples < 2) {
    e.message = "fewer than 2 samples";
    return e;
  }
  const double duration = end_s - begin_s;
  e.bias_dps = (th1 - th0) / duration * kRadToDeg;
  e.sigma_dps = arw_deg_rts_ / std::sqrt(duration);
  e.ok = true;
  return e;
}

GyroHeadingPredictor::BiasEstimate GyroHeadingPredictor::DetectInitialStandstill() const {
  BiasEstimate none;
  if (t_.size() < 3) {
    none.message = "IMU log too short";
    return none;
  }
  // White-noise standard deviation of one sample: N sqrt(f).
  const double rate_hz = 1.0 / MedianSpacing_s(t_);
  const double white_dps = arw_deg_rts_ * std::sqrt(rate_hz);
  const double std_max_dps = options_.standstill_std_factor * std::max(white_dps, 1e-6);
  double end = t_.front();
  std::size_t i = 0;
  Eigen::Vector3d first_accel = Eigen::Vector3d::Zero();
  while (i < t_.size()) {
    const double w_end = t_[i] + options_.standstill_window_s;
    double sum = 0.0, sum2 = 0.0;
    Eigen::Vector3d accel = Eigen::Vector3d::Zero();
    std::size_t j = i, n = 0;
    for (; j < t_.size() && t_[j] < w_end; ++j, ++n) {
      const double w = gyro_z_[j] * kRadToDeg;
      sum += w;
      sum2 += w * w;
      accel += accel_mps2_[j];
    }
    if (j >= t_.size() || n < 2 || HasGap(t_[i], t_[j])) break;
    const double mean = sum / n;
    const double sd = std::sqrt(std::max(0.0, (sum2 - sum * sum / n) / (n - 1)));
    accel /= static_cast<double>(n);
    if (i == 0) first_accel = accel;
    if (sd > std_max_dps || std::abs(mean) > options_.standstill_max_rate_dps ||
        (accel - first_accel).norm() > options_.standstill_accel_change_mps2)
      break;
    end = t_[j];
    i = j;
  }
  // The last window may already contain the start of the motion: drop it.
  end -= options_.standstill_window_s;
  if (end - t_.front() < std::max(options_.standstill_min_duration_s, 1e-9)) {
    none.message = "no standstill of at least " +
                   std::to_string(options_.standstill_min_duration_s) + " s at the start";
    return none;
  }
  return EstimateBias(t_.front(), end);
}

void GyroHeadingPredictor::SetBias(double bias_dps, double sigma_dps) {
  x_(1) = bias_dps;
  p_(1, 1) = sigma_dps * sigma_dps;
  p_(0, 1) = p_(1, 0) = 0.0;
}

void GyroHeadingPredictor::Initialize(double time_s, double heading_deg, double sigma_deg) {
  initialized_ = true;
  time_s_ = time_s;
  x_(0) = io::Wrap360_deg(heading_deg);
  p_(0, 0) = sigma_deg * sigma_deg;
  p_(0, 1) = p_(1, 0) = 0.0;
}

void GyroHeadingPredictor::PropagateState(double dt_s, double change_deg, Eigen::Vector2d* x,
                                          Eigen::Matrix2d* p) const {
  // change_deg already has the bias of x removed; F = [1 -s dt; 0 1].
  (*x)(0) = io::Wrap360_deg((*x)(0) + change_deg);
  Eigen::Matrix2d f = Eigen::Matrix2d::Identity();
  f(0, 1) = -sign_ * dt_s;
  const double q_bias =
      b_flicker_dps_ * b_flicker_dps_ / options_.gyro.bias_correlation_time_s * std::abs(dt_s);
  Eigen::Matrix2d q = Eigen::Matrix2d::Zero();
  q(0, 0) = GyroVariance(dt_s) + std::pow(options_.scale_factor_sigma * change_deg, 2);
  q(1, 1) = q_bias;
  *p = f * (*p) * f.transpose() + q;
}

GyroHeadingPredictor::Prediction GyroHeadingPredictor::Predict(double time_s) const {
  Prediction out;
  out.time_s = time_s;
  out.bias_dps = x_(1);
  if (!initialized_) {
    out.message = "no heading to propagate yet";
    return out;
  }
  double change = 0.0;
  if (!HeadingChange(time_s_, time_s, x_(1), &change)) {
    out.message = time_s < imu_begin_s() || time_s > imu_end_s() || time_s_ < imu_begin_s()
                      ? "outside the IMU log"
                      : "IMU gap since the last heading";
    return out;
  }
  Eigen::Vector2d x = x_;
  Eigen::Matrix2d p = p_;
  out.dt_s = time_s - time_s_;
  PropagateState(out.dt_s, change, &x, &p);
  out.ok = true;
  out.heading_deg = x(0);
  out.baseline_heading_deg = io::Wrap360_deg(x(0) + options_.mounting_yaw_deg);
  out.sigma_deg = std::max(options_.min_sigma_deg, std::sqrt(std::max(0.0, p(0, 0))));
  out.sigma_gyro_deg = std::sqrt(GyroVariance(out.dt_s));
  return out;
}

bool GyroHeadingPredictor::Propagate(double time_s) {
  if (!initialized_) return false;
  double change = 0.0;
  if (!HeadingChange(time_s_, time_s, x_(1), &change)) return false;
  PropagateState(time_s - time_s_, change, &x_, &p_);
  time_s_ = time_s;
  return true;
}

bool GyroHeadingPredictor::Update(double time_s, double heading_deg, double sigma_deg) {
  if (!Propagate(time_s)) {
    Initialize(time_s, heading_deg, sigma_deg);
    return false;
  }
  const double r = sigma_deg * sigma_deg;
  const double s = p_(0, 0) + r;
  if (!(s > 0.0)) return true;
  const Eigen::Vector2d k = p_.col(0) / s;
  const double innovation = io::Wrap180_deg(heading_deg - x_(0));
  x_ += k * innovation;
  x_(0) = io::Wrap360_deg(x_(0));
  // Joseph form keeps P symmetric and positive.
  Eigen::Matrix2d ikh = Eigen::Matrix2d::Identity();
  ikh.col(0) -= k;
  p_ = ikh * p_ * ikh.transpose() + r * k * k.transpose();
  const double floor2 = options_.min_sigma_deg * options_.min_sigma_deg;
  if (p_(0, 0) < floor2) {
    // Scale the heading row and column: the correlation with the bias stays.
    const double f = std::sqrt(floor2 / std::max(p_(0, 0), 1e-300));
    p_(0, 0) = floor2;
    p_(0, 1) *= f;
    p_(1, 0) *= f;
  }
  return true;
}

}  // namespace dualheading::nav
