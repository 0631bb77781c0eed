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

// Position epochs kept for the calibration, with their middle-wheel ticks.
// brk[i]: a data gap or an unmatched epoch lies between kept epochs i-1 and i.
struct KeptEpochs {
  std::vector<double> tk, ck;
  std::vector<Eigen::Vector3d> pk;
  std::vector<char> brk;
};

// Every matched epoch, or with min_chord_m the next one that has moved that
// far from the last one kept (short chords are dominated by position noise).
KeptEpochs KeepEpochs(const std::vector<io::PositionRecord>& positions,
                      const std::vector<double>& ticks, const std::vector<char>& matched,
                      const WheelCalibrationOptions& o) {
  KeptEpochs e;
  bool gap = true;
  for (std::size_t k = 0; k < positions.size(); ++k) {
    if (k > 0 && positions[k].time_s - positions[k - 1].time_s > o.max_position_gap_s) gap = true;
    if (!matched[k]) {
      gap = true;
      continue;
    }
    if (!gap && o.min_chord_m > 0.0 && (positions[k].pos_m - e.pk.back()).norm() < o.min_chord_m)
      continue;
    e.tk.push_back(positions[k].time_s);
    e.pk.push_back(positions[k].pos_m);
    e.ck.push_back(ticks[k]);
    e.brk.push_back(gap);
    gap = false;
  }
  return e;
}

// Interval k joins kept epochs k-1 and k. turn[k]: direction change at epoch
// k (between intervals k and k+1), -1 where a neighbouring interval is invalid.
struct Intervals {
  std::vector<char> valid;
  std::vector<Eigen::Vector3d> chord;
  std::vector<double> turn;
};

// Valid while moving forward; too sharp a turn invalidates both intervals.
Intervals ClassifyIntervals(const KeptEpochs& e, const WheelCalibrationOptions& o) {
  const std::size_t n = e.tk.size();
  Intervals iv;
  iv.valid.assign(n, 0);
  iv.chord.assign(n, Eigen::Vector3d::Zero());
  std::vector<char>& valid = iv.valid;
  for (std::size_t k = 1; k < n; ++k) {
    const double dt = e.tk[k] - e.tk[k - 1];
    iv.chord[k] = e.pk[k] - e.pk[k - 1];
    valid[k] = !e.brk[k] && dt > 0.0 && iv.chord[k].norm() >= o.min_speed_mps * dt &&
               e.ck[k] > e.ck[k - 1];
  }
  const double max_turn = o.max_turn_per_epoch_deg * io::kDegToRad;
  iv.turn.assign(n, -1.0);
  std::vector<double>& turn = iv.turn;
  for (std::size_t k = 1; k + 1 < n; ++k)
    if (valid[k] && valid[k + 1]) turn[k] = Angle(iv.chord[k], iv.chord[k + 1]);
  for (std::size_t k = 1; k + 1 < n; ++k)
    if (turn[k] > max_turn) valid[k] = valid[k + 1] = 0;
  for (std::size_t k = 1; k + 1 < n; ++k)
    if (turn[k] >= 0.0 && !(valid[k] && valid[k + 1])) turn[k] = -1.0;
  return iv;
}

// Chord -> arc of interval k with the mean turn at its ends (equal chords on a
// circle turn by the central angle they subtend).
double ArcLength_m(const Intervals& iv, std::size_t k, const WheelCalibrationOptions& o) {
  const std::size_t n = iv.turn.size();
  double theta = 0.0;
  int m = 0;
  if (iv.turn[k - 1] >= 0.0 && k >= 2) theta += iv.turn[k - 1], ++m;
  if (k + 1 < n && iv.turn[k] >= 0.0) theta += iv.turn[k], ++m;
  if (m > 0) theta /= m;
  // Position noise lengthens a chord: E|c|^2 = |d|^2 + 6 sigma^2 (two epochs, 3 axes).
  const double var = 6.0 * o.position_sigma_m * o.position_sigma_m;
  const double len = std::sqrt(std::max(iv.chord[k].squaredNorm() - var, 0.0));
  const double half = 0.5 * theta;
  return half < 1e-6 ? len : len * half / std::sin(half);
}

// Runs of valid intervals cut into segments of about segment_length_m; those
// shorter than min_segment_length_m are dropped.
void CutSegments(const KeptEpochs& e, const Intervals& iv, const WheelCalibrationOptions& o,
                 std::vector<WheelCalibration::Segment>* segs) {
  const std::size_t n = e.tk.size();
  WheelCalibration::Segment cur;
  bool open = false;
  std::size_t begin = 0;
  const auto close = [&](std::size_t end) {
    if (open && cur.gnss_distance_m >= o.min_segment_length_m) {
      cur.t_begin_s = e.tk[begin];
      cur.t_end_s = e.tk[end];
      cur.revolutions = (e.ck[end] - e.ck[begin]) / o.ticks_per_revolution;
      segs->push_back(cur);
    }
    open = false;
    cur = WheelCalibration::Segment();
  };
  for (std::size_t k = 1; k < n; ++k) {
    if (!iv.valid[k]) {
      close(k - 1);
      continue;
    }
    if (!open) {
      open = true;
      begin = k - 1;
    }
    cur.gnss_distance_m += ArcLength_m(iv, k, o);
    if (cur.gnss_distance_m >= o.segment_length_m) close(k);
  }
  close(n - 1);
}

// Robust slope through the origin, d = c r: least squares, then re-fit
// without segments beyond outlier_threshold robust (MAD) sigmas until the
// used set settles. Sets used and residual_m of every segment.
double RobustSlope(const WheelCalibrationOptions& o, std::vector<WheelCalibration::Segment>* segs) {
  for (auto& s : *segs) s.used = true;
  double c = 0.0;
  for (int iter = 0; iter < 50; ++iter) {
    double srd = 0.0, srr = 0.0;
    for (const auto& s : *segs)
      if (s.used) srd += s.revolutions * s.gnss_distance_m, srr += s.revolutions * s.revolutions;
    if (!(srr > 0.0)) break;
    c = srd / srr;
    std::vector<double> abs_res;
    for (auto& s : *segs) {
      s.residual_m = s.gnss_distance_m - c * s.revolutions;
      if (s.used) abs_res.push_back(std::abs(s.residual_m));
    }
    const double sigma = std::max(1.4826 * Median(abs_res), o.min_residual_sigma_m);
    bool changed = false;
    for (auto& s : *segs) {
      const bool keep = std::abs(s.residual_m) <= o.outlier_threshold * sigma;
      changed = changed || keep != s.used;
      s.used = keep;
    }
    if (!changed) break;
  }
  return c;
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

  const KeptEpochs kept = KeepEpochs(positions, ticks, matched, options_);
  const Intervals intervals = ClassifyIntervals(kept, options_);
  std::vector<Segment>& segs = result.segments;
  CutSegments(kept, intervals, options_, &segs);
  if (static_cast<int>(segs.size()) < options_.min_segments) {
    sum.message = "only " + std::to_string(segs.size()) + " segments while moving (need " +
                  std::to_string(options_.min_segments) + "): no motion, or no overlap";
    return result;
  }

  const double c = RobustSlope(options_, &segs);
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
