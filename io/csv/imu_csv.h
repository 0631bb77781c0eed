// IMU samples in CSV. Format (one header line, units in the column names):
//   time_s,gyro_x_dps,gyro_y_dps,gyro_z_dps,accel_x_mps2,accel_y_mps2,accel_z_mps2
// The gyro columns may instead be gyro_x_radps,gyro_y_radps,gyro_z_radps (all
// three in one unit). Columns may come in any order; every column listed is
// required and no others are allowed. Gyro rates are angular rates in the
// body frame (x forward, y left, z up), accelerations are specific force.
// Time convention: time_s is the END of the sample's averaging interval, the
// sample being the mean rate (mean specific force) over (t_{i-1}, t_i], as
// delta-angle IMUs and most drivers stamp it. Logs stamped at the start or the
// middle of the interval are read with nav::GyroModel::stamp (`--gyro-stamp
// start|middle` in `fuse` and `solve --imu`).
// Blank and '#' lines are skipped; rows up to 16 lines out of time order are
// re-sorted; rows with a non-numeric or non-finite field, a value beyond the
// physical limits below, a wrong field count or a time older than the window
// are skipped with a warning naming file and line.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "dualheading/io/csv/csv_table.h"
#include "dualheading/io/diagnostics.h"

namespace dualheading::io {

struct ImuSample {
  double time_s = 0.0;
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();  // always rad/s in memory
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();
};

class ImuCsv {
 public:
  enum class GyroUnit { kDps, kRadps };
  static constexpr std::size_t kReorderWindow = 16;
  // Physical limits of a row: beyond them a value is damage (1e308, a unit
  // slip), not motion, and the row is skipped with a warning. Vehicle and
  // handheld MEMS gyros saturate at 2000-4000 deg/s and accelerometers at
  // 16-200 g; no sensor time lies beyond ~300 years.
  static constexpr double kMaxAbsRate_dps = 5000.0;
  static constexpr double kMaxAbsSpecificForce_mps2 = 2000.0;
  static constexpr double kMaxAbsTime_s = 1e10;

  // Reads the whole file in time order. Throws ParseError when the file cannot
  // be opened, the header is missing, a required column is missing or an
  // unknown column is present.
  static std::vector<ImuSample> Read(const std::string& path, WarningLog* warnings = nullptr);
  // The row parser of `table`'s header (the checks above; nullptr for a good
  // row, else the warning), for reading a stream row by row
  // (io::CsvSampleStream). Throws ParseError as Read does for the header.
  static std::function<const char*(const CsvRow&, ImuSample*)> RowParser(const CsvTable& table);
  // Writes samples with the given gyro unit; returns false if the file cannot
  // be written.
  static bool Write(const std::string& path, const std::vector<ImuSample>& samples,
                    GyroUnit unit = GyroUnit::kDps);
};

}  // namespace dualheading::io
