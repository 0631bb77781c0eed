// PositionCsv: a time series of antenna or vehicle positions in CSV, the GNSS
// distance source of the wheel circumference calibration
// (nav::WheelCalibration). It reads the simulator's trajectory.csv as it is
// and any position log with these columns (one header line, any order):
//   time:     time_s [s]            or  gps_week, tow_s [s]
//   position: east_m, north_m, up_m  (a local ENU frame)
//             or x_ecef_m, y_ecef_m, z_ecef_m (ECEF)
// Any other columns (speed_mps, heading_deg, ...) are ignored. Only distances
// between positions are used downstream, so any Cartesian metre frame works.
// Blank and '#' lines are skipped; rows up to 16 lines out of time order are
// re-sorted; rows with a non-numeric or non-finite field or a wrong field
// count are skipped with a warning.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dualheading/io/diagnostics.h"

namespace dualheading::io {

struct PositionRecord {
  // From time_s, or gps_week * 604800 + tow_s when the file has week/tow [s].
  double time_s = 0.0;
  int gps_week = -1;   // -1 when the file has a time_s column instead
  double tow_s = 0.0;  // equals time_s when the file has a time_s column
  Eigen::Vector3d pos_m = Eigen::Vector3d::Zero();  // ENU or ECEF, see frame
};

class PositionCsv {
 public:
  enum class Frame { kEnu, kEcef };
  static constexpr std::size_t kReorderWindow = 16;

  // Throws ParseError when the file cannot be opened, has no header, lacks a
  // time or position column set, or has both position column sets.
  static std::vector<PositionRecord> Read(const std::string& path, WarningLog* warnings = nullptr,
                                          Frame* frame = nullptr);
  // Writes time_s,east_m,north_m,up_m (or the ECEF names); false on failure.
  static bool Write(const std::string& path, const std::vector<PositionRecord>& records,
                    Frame frame = Frame::kEnu);
};

}  // namespace dualheading::io
