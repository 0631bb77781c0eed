// Rear-wheel encoder ticks in CSV. Format (one header line):
//   time_s,left_ticks,right_ticks
// Tick counts are cumulative integers (they may decrease when reversing).
// Columns may come in any order; all three are required and no others are
// allowed. Blank and '#' lines are skipped; rows up to 16 lines out of time
// order are re-sorted; rows with a non-integer tick, a non-finite time or a
// wrong field count are skipped with a warning.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "dualheading/io/csv/csv_table.h"
#include "dualheading/io/diagnostics.h"

namespace dualheading::io {

struct WheelSample {
  double time_s = 0.0;
  long long left_ticks = 0;   // cumulative
  long long right_ticks = 0;  // cumulative
};

class WheelCsv {
 public:
  static constexpr std::size_t kReorderWindow = 16;
  // Tick counts beyond 2^53 are not exact as doubles (and no counter gets
  // there), times beyond ~300 years are damage: such rows are skipped with a
  // warning.
  static constexpr long long kMaxAbsTicks = 1LL << 53;
  static constexpr double kMaxAbsTime_s = 1e10;
  // Throws ParseError on an unreadable file, missing header, missing or
  // unknown column.
  static std::vector<WheelSample> Read(const std::string& path, WarningLog* warnings = nullptr);
  // The row parser of `table`'s header (see ImuCsv::RowParser).
  static std::function<const char*(const CsvRow&, WheelSample*)> RowParser(const CsvTable& table);
  static bool Write(const std::string& path, const std::vector<WheelSample>& samples);
};

}  // namespace dualheading::io
