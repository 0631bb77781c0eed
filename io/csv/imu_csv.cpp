// ImuCsv: reading and writing the IMU CSV format described in imu_csv.h.
#include "dualheading/io/csv/imu_csv.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "dualheading/io/constants.h"
#include "dualheading/io/csv/csv_table.h"

namespace dualheading::io {

std::function<const char*(const CsvRow&, ImuSample*)> ImuCsv::RowParser(const CsvTable& table) {
  const std::string& path = table.path();
  const bool dps = table.Find("gyro_x_dps") >= 0 || table.Find("gyro_y_dps") >= 0 ||
                   table.Find("gyro_z_dps") >= 0;
  const bool radps = table.Find("gyro_x_radps") >= 0 || table.Find("gyro_y_radps") >= 0 ||
                     table.Find("gyro_z_radps") >= 0;
  if (dps && radps)
    throw ParseError(path, table.header_line(), "gyro columns mix _dps and _radps units");
  const std::string g = radps ? "_radps" : "_dps";
  const auto col = table.RequireColumns({"time_s", "gyro_x" + g, "gyro_y" + g, "gyro_z" + g,
                                         "accel_x_mps2", "accel_y_mps2", "accel_z_mps2"});
  const double to_radps = radps ? 1.0 : kDegToRad;
  return [col, radps, to_radps](const CsvRow& row, ImuSample* s) -> const char* {
    std::array<double, 7> v{};
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!ParseFiniteDouble(row.fields[col[i]], &v[i]))
        return "non-numeric or non-finite field, row skipped";
    if (!(std::abs(v[0]) <= kMaxAbsTime_s)) return "absurd time (beyond 1e10 s), row skipped";
    const double max_rate = radps ? kMaxAbsRate_dps * kDegToRad : kMaxAbsRate_dps;
    for (int i = 1; i <= 3; ++i)
      if (!(std::abs(v[i]) <= max_rate))
        return "gyro rate beyond 5000 deg/s (not a motion, a damaged value), row skipped";
    for (int i = 4; i <= 6; ++i)
      if (!(std::abs(v[i]) <= kMaxAbsSpecificForce_mps2))
        return "specific force beyond 2000 m/s^2 (not a motion, a damaged value), row skipped";
    s->time_s = v[0];
    s->gyro_radps = Eigen::Vector3d(v[1], v[2], v[3]) * to_radps;
    s->accel_mps2 = Eigen::Vector3d(v[4], v[5], v[6]);
    return nullptr;
  };
}

std::vector<ImuSample> ImuCsv::Read(const std::string& path, WarningLog* warnings) {
  CsvTable table(path, warnings);
  return ReadRows<ImuSample>(table, kReorderWindow, warnings, RowParser(table));
}

bool ImuCsv::Write(const std::string& path, const std::vector<ImuSample>& samples, GyroUnit unit) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  const bool dps = unit == GyroUnit::kDps;
  const char* g = dps ? "dps" : "radps";
  std::fprintf(f, "time_s,gyro_x_%s,gyro_y_%s,gyro_z_%s,accel_x_mps2,accel_y_mps2,accel_z_mps2\n",
               g, g, g);
  const double scale = dps ? kRadToDeg : 1.0;
  for (const auto& s : samples) {
    const Eigen::Vector3d w = s.gyro_radps * scale;
    std::fprintf(f, "%.6f,%.9g,%.9g,%.9g,%.7g,%.7g,%.7g\n", s.time_s, w.x(), w.y(), w.z(),
                 s.accel_mps2.x(), s.accel_mps2.y(), s.accel_mps2.z());
  }
  return std::fclose(f) == 0;
}

}  // namespace dualheading::io
