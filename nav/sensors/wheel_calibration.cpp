// WheelCalibration: epochs -> valid intervals -> arc-corrected segments ->
// robust least-squares slope through the origin.
#include "dualheading/nav/sensors/wheel_calibration.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dualheading/io/constants.h"

namespace dualheading::nav {
namespace {

// Middle-wheel ticks at time t, interpolated; false outside the log or across
// a wheel gap.
bool MiddleTicksAt(const std::vector<io::WheelSample>& w, double t, double max_gap_s,
                   double* ticks) {
  if (w.empty() || t < w.front().time_s || t > w.back().time_s) return false;
  const auto it = std::lower_bound(w.begin(), w.end(), t,
                                   [](const io::WheelSample& s, double x) { return s.time_s < x; });
  const auto mid = [](const io::WheelSample& s) {
    return 0.5 * (static_cast<double>(s.left_ticks) + static_cast<double>(s.right_ticks));
  };
  if (it->time_s == t) {
    *ticks = mid(*it);
    return true;
  }
  const auto& b = *it;
  const auto& a = *(it - 1);  // it != begin: t > front
  if (b.time_s - a.time_s > max_gap_s) return false;
  const double u = (t - a.time_s) / (b.time_s - a.time_s);
  *ticks = (1.0 - u) * mid(a) + u * mid(b);
  return true;
}

double Angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

bool WheelCalibrationOptions::IsValid(std::string* why) const {
  const auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(ticks_per_revolution > 0.0) || !std::isfinite(ticks_per_revolution))
    return fail("ticks_per_revolution must be > 0");
  if (!(segment_length_m > 0.0)) return fail("segment_length_m must be > 0");
  if (!(min_segment_length_m >= 0.0) || min_segment_length_m > segment_length_m)
    return fail("min_segment_length_m must be in [0, segment_length_m]");
  if (!(min_speed_mps > 0.0)) return fail("min_speed_mps must be > 0");
  if (!(max_position_gap_s > 0.0)) return fail("max_position_gap_s must be > 0");
  if (!(max_wheel_gap_s > 0.0)) return fail("max_wheel_gap_s must be > 0");
  if (!(max_turn_per_epoch_deg > 0.0) || max_turn_per_epoch_deg >= 180.0)
    return fail("max_turn_per_epoch_deg must be in (0, 180)");
  if (!(outlier_threshold > 0.0)) return fail("outlier_threshold must be > 0");
  if (!(min_chord_m >= 0.0) || !std::isfinite(min_chord_m)) return fail("min_chord_m must be >= 0");
  if (!(position_sigma_m >= 0.0) || !std::isfinite(position_sigma_m))
    return fail("position_sigma_m must be >= 0");
  if (!(min_residual_sigma_m > 0.0)) return fail("min_residual_sigma_m must be > 0");
  if (min_segments < 2) return fail("min_segments must be >= 2");
  return true;
}

std::string WheelCalibration::Summary::BriefReport() const {
  char b[320];
  std::snprintf(b, sizeof b,
                "WheelCalibration: %s, circumference %.6f m (sigma %.6f m), %d segments used, %d "
                "rejected, %.1f m GNSS distance, residual rms %.4f m%s%s",
                usable ? "usable" : "UNUSABLE", circumference_m, sigma_m, segments_used,
                segments_rejected, distance_m, residual_rms_m, message.empty() ? "" : ": ",
                message.c_str());
  return b;
}

WheelCalibration::Result WheelCalibration::Estimate(
    const std::vector<io::WheelSample>& wheels,
    const std::vector<io::PositionRecord>& positions) const {
  Result result;
  Summary& sum = result.summary;
  if (!options_.IsValid(&sum.message)) return result;
  const std::size_t n_all = positions.size();
  if (wheels.size() < 2 || n_all < 2) {
    sum.message = "need at least two wheel samples and two positions";
    return result;
  }

  // Middle-wheel ticks at every position epoch.
  std::vector<double> ticks(n_all, 0.0);
  std::vector<char> matched(n_all, 0);
  for (std::size_t k = 0; k < n_all; ++k) {
    matched[k] = MiddleTicksAt(wheels, positions[k].time_s, options_.max_wheel_gap_s, &ticks[k]);
    sum.position_epochs += matched[k];
  }
  if (sum.position_epochs < 2) {
    sum.message = "the position and wheel logs do not overlap in time (check the time scale)";
    return result;
  }

  // Epochs used: every matched one, or with min_chord_m the next one that has
  // moved that far from the last one kept. brk[i]: a data gap or an
  // unmatched epoch lies between kept epochs i-1 and i.
  std::vector<double> tk, ck;
  std::vector<Eigen::Vector3d> pk;
  std::vector<char> brk;
  bool gap = true;
  for (std::size_t k = 0; k < n_all; ++k) {
    if (k > 0 && positions[k].time_s - positions[k - 1].time_s > options_.max_position_gap_s)
      gap = true;
    if (!matched[k]) {
      gap = true;
      continue;
    }
    if (!gap && options_.min_chord_m > 0.0 &&
        (positions[k].pos_m - pk.back()).norm() < options_.min_chord_m)
      continue;
    tk.push_back(positions[k].time_s);
    pk.push_back(positions[k].pos_m);
    ck.push_back(ticks[k]);
    brk.push_back(gap);
    gap = false;
  }
  const std::size_t n = tk.size();

  // Interval k joins kept epochs k-1 and k; valid while moving forward.
  std::vector<char> valid(n, 0);
  std::vector<Eigen::Vector3d> chord(n, Eigen::Vector3d::Zero());
  for (std::size_t k = 1; k < n; ++k) {
    const double dt = tk[k] - tk[k - 1];
    chord[k] = pk[k] - pk[k - 1];
    valid[k] =
        !brk[k] && dt > 0.0 && chord[k].norm() >= options_.min_speed_mps * dt && ck[k] > ck[k - 1];
  }
  // Direction change at epoch k (between intervals k and k+1); too sharp a
  // turn invalidates both.
  const double max_turn = options_.max_turn_per_epoch_deg * io::kDegToRad;
  std::vector<double> turn(n, -1.0);  // -1: no neighbouring interval
  for (std::size_t k = 1; k + 1 < n; ++k)
    if (valid[k] && valid[k + 1]) turn[k] = Angle(chord[k], chord[k + 1]);
  for (std::size_t k = 1; k + 1 < n; ++k)
    if (turn[k] > max_turn) valid[k] = valid[k + 1] = 0;
  for (std::size_t k = 1; k + 1 < n; ++k)
    if (turn[k] >= 0.0 && !(valid[k] && valid[k + 1])) turn[k] = -1.0;

  // Chord -> arc with the mean turn at its ends (equal chords on a circle
  // turn by the central angle they subtend).
  const auto arc = [&](std::size_t k) {
    double theta = 0.0;
    int m = 0;
    if (turn[k - 1] >= 0.0 && k >= 2) theta += turn[k - 1], ++m;
    if (k + 1 < n && turn[k] >= 0.0) theta += turn[k], ++m;
    if (m > 0) theta /= m;
    // Position noise lengthens a chord: E|c|^2 = |d|^2 + 6 sigma^2 (two epochs, 3 axes).
    const double var = 6.0 * options_.position_sigma_m * options_.position_sigma_m;
    const double len = std::sqrt(std::max(chord[k].squaredNorm() - var, 0.0));
    const double half = 0.5 * theta;
    return half < 1e-6 ? len : len * half / std::sin(half);
  };

  std::vector<Segment>& segs = result.segments;
  Segment cur;
  bool open = false;
  std::size_t begin = 0;
  const auto close = [&](std::size_t end) {
    if (open && cur.gnss_distance_m >= options_.min_segment_length_m) {
      cur.t_begin_s = tk[begin];
      cur.t_end_s = tk[end];
      cur.revolutions = (ck[end] - ck[begin]) / options_.ticks_per_revolution;
      segs.push_back(cur);
    }
    open = false;
    cur = Segment();
  };
  for (std::size_t k = 1; k < n; ++k) {
    if (!valid[k]) {
      close(k - 1);
      continue;
    }
    if (!open) {
      open = true;
      begin = k - 1;
    }
    cur.gnss_distance_m += arc(k);
    if (cur.gnss_distance_m >= options_.segment_length_m) close(k);
  }
  close(n - 1);
  if (static_cast<int>(segs.size()) < options_.min_segments) {
    sum.message = "only " + std::to_string(segs.size()) + " segments while moving (need " +
                  std::to_string(options_.min_segments) + "): no motion, or no overlap";
    return result;
  }

  // Robust slope through the origin: d = c r.
  for (auto& s : segs) s.used = true;
  double c = 0.0;
  for (int iter = 0; iter < 50; ++iter) {
    double srd = 0.0, srr = 0.0;
    for (const auto& s : segs)
      if (s.used) srd += s.revolutions * s.gnss_distance_m, srr += s.revolutions * s.revolutions;
    if (!(srr > 0.0)) break;
    c = srd / srr;
    std::vector<double> abs_res;
    for (auto& s : segs) {
      s.residual_m = s.gnss_distance_m - c * s.revolutions;
      if (s.used) abs_res.push_back(std::abs(s.residual_m));
    }
    const double sigma = std::max(1.4826 * Median(abs_res), options_.min_residual_sigma_m);
    bool changed = false;
    for (auto& s : segs) {
      const bool keep = std::abs(s.residual_m) <= options_.outlier_threshold * sigma;
      changed = changed || keep != s.used;
      s.used = keep;
    }
    if (!changed) break;
  }

  double srr = 0.0, sres2 = 0.0;
  for (const auto& s : segs) {
    if (s.used) {
      ++sum.segments_used;
      srr += s.revolutions * s.revolutions;
      sres2 += s.residual_m * s.residual_m;
      sum.distance_m += s.gnss_distance_m;
    } else {
      ++sum.segments_rejected;
    }
  }
  if (sum.segments_used < options_.min_segments || !(srr > 0.0) || !(c > 0.0)) {
    sum.message = "too few consistent segments after outlier rejection";
    return result;
  }
  sum.circumference_m = c;
  sum.residual_rms_m = std::sqrt(sres2 / sum.segments_used);
  sum.sigma_m = std::sqrt(sres2 / (sum.segments_used - 1) / srr);
  sum.usable = true;
  return result;
}

}  // namespace dualheading::nav
