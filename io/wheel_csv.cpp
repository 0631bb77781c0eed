// WheelCsv: reading and writing the wheel tick CSV format of wheel_csv.h.
#include "io/wheel_csv.h"

#include <array>
#include <cstdio>

#include "io/csv_table.h"

namespace dualheading::io {

std::vector<WheelSample> WheelCsv::Read(const std::string& path, WarningLog* warnings) {
  CsvTable table(path);
  const std::array<std::string, 3> names = {"time_s", "left_ticks", "right_ticks"};
  std::array<int, 3> col{};
  for (std::size_t i = 0; i < names.size(); ++i) {
    col[i] = table.Find(names[i]);
    if (col[i] < 0) throw ParseError(path, table.header_line(), "missing column " + names[i]);
  }
  for (const auto& c : table.columns())
    if (c != names[0] && c != names[1] && c != names[2])
      throw ParseError(path, table.header_line(), "unknown column " + c);

  std::vector<WheelSample> out;
  ReorderWindow<WheelSample> reorder(kReorderWindow, path, warnings);
  CsvRow row;
  while (table.Next(&row)) {
    if (row.fields.size() != names.size()) {
      if (warnings) warnings->Add(path, row.line, "wrong number of fields, row skipped");
      continue;
    }
    WheelSample s;
    const auto field = [&](std::size_t i) -> const std::string& {
      return row.fields[static_cast<std::size_t>(col[i])];
    };
    if (!ParseFiniteDouble(field(0), &s.time_s) || !ParseInt64(field(1), &s.left_ticks) ||
        !ParseInt64(field(2), &s.right_ticks)) {
      if (warnings) warnings->Add(path, row.line, "non-numeric field, row skipped");
      continue;
    }
    reorder.Push(s, row.line, &out);
  }
  reorder.Flush(&out);
  return out;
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
