// WheelCalibration: the rear-wheel circumference from GNSS distance (the
// paper's Fig. 2 "wheel ticks to distance" preprocessing). The rear-axle
// virtual middle wheel turns (left + right) / 2 ticks; over a stretch of road
// driven while moving, the GNSS path length d_i and the middle-wheel
// revolutions r_i = ticks_i / ticks_per_revolution satisfy d_i = c * r_i, so
// the circumference c is the least-squares slope through the origin over
// many such segments, after rejecting outlier segments (GNSS multipath, wheel
// slip) with a robust (median absolute deviation) threshold.
//
// The GNSS path length of a segment is the sum of the chords between
// consecutive position epochs, each lengthened to its circular arc using the
// direction change at its ends (a chord of a curve is shorter than the road:
// 0.26 % for 5 m chords on a 20 m radius). Positions should be accurate to
// centimetres or decimetres (RTK, the reference point of a dual-antenna
// solution, the simulator's trajectory.csv): noise lengthens every chord and
// biases c upward (measured on the simulated loop with 1 Hz positions: +0.005 %
// at 5 cm, +0.7 % at 30 cm, +4.6 % at 1 m per axis). For noisier positions set
// position_sigma_m (removes the mean chord lengthening) and min_chord_m
// (longer chords, smaller relative noise).
#pragma once

#include <string>
#include <vector>

#include "dualheading/io/csv/position_csv.h"
#include "dualheading/io/csv/wheel_csv.h"

namespace dualheading::nav {

struct WheelCalibrationOptions {
  double ticks_per_revolution = 1000.0;
  // Segments are cut after about this much GNSS path length [m].
  double segment_length_m = 50.0;
  // Shorter segments (at a break) are discarded [m].
  double min_segment_length_m = 20.0;
  // Moving: every epoch-to-epoch GNSS speed of a segment is at least this
  // [m/s]; standing GNSS jitter would otherwise add distance.
  double min_speed_mps = 1.0;
  // Position epochs farther apart than this break the segment [s].
  double max_position_gap_s = 2.5;
  // Wheel ticks are interpolated at position times between wheel samples at
  // most this far apart [s]; farther is a break.
  double max_wheel_gap_s = 0.5;
  // A direction change above this between consecutive chords breaks the
  // segment (too sharp to reconstruct the arc) [deg].
  double max_turn_per_epoch_deg = 45.0;
  // Use only epochs at least this far from the previous one used [m]; 0 =
  // every epoch. Longer chords dilute position noise (corners sharper than
  // max_turn_per_epoch_deg per chord are then skipped).
  double min_chord_m = 0.0;
  // Position noise per axis [m], removed from each chord's squared length;
  // 0 = positions taken as exact.
  double position_sigma_m = 0.0;
  // Segments whose residual exceeds this many robust sigmas are rejected
  // (iterated until none is).
  double outlier_threshold = 4.0;
  // Floor of the robust residual sigma [m], so perfect data does not reject
  // segments over sub-millimetre rounding.
  double min_residual_sigma_m = 0.01;
  int min_segments = 3;
  bool IsValid(std::string* why) const;
};

class WheelCalibration {
 public:
  using Options = WheelCalibrationOptions;

  struct Segment {
    double t_begin_s = 0.0, t_end_s = 0.0;
    double gnss_distance_m = 0.0;  // arc-corrected path length
    double revolutions = 0.0;      // middle-wheel revolutions
    double residual_m = 0.0;       // gnss_distance_m - c * revolutions
    bool used = false;             // false: rejected as an outlier
  };

  struct Summary {
    bool usable = false;
    std::string message;           // why not usable, empty when it is
    double circumference_m = 0.0;  // estimate
    double sigma_m = 0.0;          // 1-sigma of the estimate from the residual scatter
    double distance_m = 0.0;       // GNSS path length of the used segments
    int segments_used = 0;
    int segments_rejected = 0;    // outliers
    int position_epochs = 0;      // position records matched to wheel ticks
    double residual_rms_m = 0.0;  // of the used segments
    std::string BriefReport() const;
  };

  struct Result {
    Summary summary;
    std::vector<Segment> segments;
  };

  explicit WheelCalibration(const Options& options = Options()) : options_(options) {}

  // `wheels` and `positions` in time order on the same time scale (their
  // time_s fields; see io::PositionRecord for how it is formed).
  Result Estimate(const std::vector<io::WheelSample>& wheels,
                  const std::vector<io::PositionRecord>& positions) const;

 private:
  Options options_;
};

}  // namespace dualheading::nav
