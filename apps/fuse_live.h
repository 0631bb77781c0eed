// LiveFusion: the fused output of the live chain (`solve --live --imu`): the
// heading fixes of the live pipeline, the IMU and the wheel streams go into
// nav::OnlineHeadingFilter; each row it releases is written at once through
// the io::HeadingWriter, with its latency: wall time from the arrival of the
// IMU sample the row belongs to until the row was written (waiting for the
// wheels and for the GNSS solution included).
//
// Rows: time = the IMU sample's (GPS seconds of week, the week of the GNSS
// epochs), heading and sigma the filter's, status float once aligned (a
// fused, gyro-propagated heading is not a validated single-epoch fix; NMEA
// THS mode E, no HDT) and none with reason gyro_alignment before the first
// fix; extra columns east_m, north_m (dead reckoned from the alignment),
// gyro_bias_dps, since_fix_s.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dualheading/io/output/heading_writer.h"
#include "dualheading/nav/fusion/online_heading_filter.h"
#include "dualheading/solver/heading/heading_fix.h"

namespace dualheading::apps {

// A row of `solve`'s output as the fusion takes it, at `time_s` (the IMU's
// time scale).
nav::HeadingMeasurement ToMeasurement(const io::HeadingRecord& record, double time_s);
// A solver fix as the live chain gives it to the filter: heading and sigma
// rounded as the solve CSV writes them (4 decimals, 1e-4 deg, far below any
// fix's sigma), time the GPS seconds of week (`fuse --heading-time tow`), so
// that `fuse --causal` over that CSV sees the same numbers and writes the same
// rows.
nav::HeadingMeasurement ToMeasurement(const solver::HeadingFix& fix);

// The extra columns of a fused row (after latency_ms in the live chain).
std::vector<io::ExtraColumn> FusedColumns();
// Writes one fused row with `extras_before` ahead of its own extra columns.
void WriteFusedRow(const nav::OnlineHeadingFilter::State& s, int gps_week,
                   const std::vector<double>& extras_before,
                   const std::optional<io::NmeaPosition>& position, io::HeadingWriter* writer);

// The online filter's own options (--output-interval-s, --fix-delay-s), in
// `fuse --causal` and `solve --live --imu` alike.
void AddOnlineFilterOptions(CLI::App* cmd, nav::OnlineHeadingFilter::Options* o,
                            const std::string& help_prefix);
// The heading-fix error model (--fix-gm-sigma-deg, --fix-gm-time-s,
// --independent-standstill-fixes), of the smoother and the filter alike.
void AddFixErrorModelOptions(CLI::App* cmd, double* gm_sigma_deg, double* gm_time_s,
                             bool* standstill_fixes_share_error, const std::string& help_prefix);
// What `fuse` has for its smoother and `solve --live --imu` needs for the
// filter: wheels, standstill and fix handling (GaoSmoother's option names).
void AddOnlineFixOptions(CLI::App* cmd, nav::OnlineHeadingFilter::Options* o,
                         const std::string& help_prefix);

class LiveFusion {
 public:
  // The extra columns of the live rows: latency_ms, then FusedColumns().
  static std::vector<io::ExtraColumn> Columns();

  // gnss_silence_s: an IMU sample that has waited this long (wall time) for
  // the heading or wheel stream is let go: the GNSS is taken as silent up to
  // its time less the fix delay and the wheels up to its time, so that the
  // rows go on, carried by the gyro, when both receivers or the wheel ticks go
  // quiet (0: wait for them however long).
  LiveFusion(const nav::OnlineHeadingFilter::Options& options, double gnss_silence_s,
             io::HeadingWriter* writer);

  void AddImu(const io::ImuSample& sample, double arrival_s);
  void AddWheel(const io::WheelSample& sample) { filter_.AddWheel(sample); }
  // One per GNSS epoch, fixed or not (a none epoch tells the filter the
  // GNSS stream has reached its time).
  void AddFix(const solver::HeadingFix& fix, const std::optional<io::NmeaPosition>& position);
  // A heading from another source (`fuse --live`'s heading stream), of GPS
  // week `gps_week` (the rows' week).
  void AddHeading(const nav::HeadingMeasurement& heading, int gps_week);
  void EndImu() { filter_.EndImu(); }
  void EndWheels() { filter_.EndWheels(); }
  void EndHeadings() { filter_.EndHeadings(); }
  // Writes the rows the filter releases; `now_s` is the wall time.
  void Flush(double now_s);
  // An IMU sample waits for the other streams.
  bool Waiting() const { return std::isfinite(filter_.PendingImuTime()); }

  const nav::OnlineHeadingFilter::Summary& summary() const { return filter_.summary(); }
  const std::vector<double>& latencies_ms() const { return latencies_ms_; }

 private:
  nav::OnlineHeadingFilter filter_;
  double gnss_silence_s_;
  io::HeadingWriter* writer_;
  std::deque<std::pair<double, double>> arrivals_;  // (IMU time, wall arrival)
  int gps_week_ = 0;
  std::optional<io::NmeaPosition> position_;
  std::vector<nav::OnlineHeadingFilter::State> rows_;
  std::vector<double> latencies_ms_;
};

}  // namespace dualheading::apps
