// WheelCsv: reading and writing the wheel tick CSV format of wheel_csv.h.
#include "dualheading/io/csv/wheel_csv.h"

#include <array>
#include <cmath>
#include <cstdio>

#include "dualheading/io/csv/csv_table.h"

namespace dualheading::io {

std::function<const char*(const CsvRow&, WheelSample*)> WheelCsv::RowParser(const CsvTable& table) {
  const auto col = table.RequireColumns({"time_s", "left_ticks", "right_ticks"});
  return [col](const CsvRow& row, WheelSample* s) -> const char* {
    if (!ParseFiniteDouble(row.fields[col[0]], &s->time_s) ||
        !ParseInt64(row.fields[col[1]], &s->left_ticks) ||
        !ParseInt64(row.fields[col[2]], &s->right_ticks))
      return "non-numeric field, row skipped";
    if (!(std::abs(s->time_s) <= kMaxAbsTime_s)) return "absurd time (beyond 1e10 s), row skipped";
    if (s->left_ticks > kMaxAbsTicks || s->left_ticks < -kMaxAbsTicks ||
        s->right_ticks > kMaxAbsTicks || s->right_ticks < -kMaxAbsTicks)
      return "tick count beyond 2^53 (a damaged value), row skipped";
    return nullptr;
  };
}

std::vector<WheelSample> WheelCsv::Read(const std::string& path, WarningLog* warnings) {
  CsvTable table(path, warnings);
  return ReadRows<WheelSample>(table, kReorderWindow, warnings, RowParser(table));
}

bool WheelCsv::Write(const std::string& path, const std::vector<WheelSample>& samples) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  std::fprintf(f, "time_s,left_ticks,right_ticks\n");
  for (const auto& s : samples)
    std::fprintf(f, "%.6f,%lld,%lld\n", s.time_s, s.left_ticks, s.right_ticks);
  return std::fclose(f) == 0;
}

}  // namespace dualheading::io
