// PositionCsv: reading and writing the position CSV format of position_csv.h.
#include "dualheading/io/csv/position_csv.h"

#include <array>
#include <cstdio>

#include "dualheading/io/constants.h"
#include "dualheading/io/csv/csv_table.h"

namespace dualheading::io {

std::vector<PositionRecord> PositionCsv::Read(const std::string& path, WarningLog* warnings,
                                              Frame* frame) {
  CsvTable table(path, warnings);
  const bool enu =
      table.Find("east_m") >= 0 || table.Find("north_m") >= 0 || table.Find("up_m") >= 0;
  const bool ecef =
      table.Find("x_ecef_m") >= 0 || table.Find("y_ecef_m") >= 0 || table.Find("z_ecef_m") >= 0;
  if (enu && ecef)
    throw ParseError(path, table.header_line(), "both ENU and ECEF position columns");
  if (!enu && !ecef)
    throw ParseError(
        path, table.header_line(),
        "missing position columns (east_m,north_m,up_m or x_ecef_m,y_ecef_m,z_ecef_m)");
  const std::array<std::string, 3> pos_names =
      enu ? std::array<std::string, 3>{"east_m", "north_m", "up_m"}
          : std::array<std::string, 3>{"x_ecef_m", "y_ecef_m", "z_ecef_m"};
  std::array<int, 3> pos_col{};
  for (std::size_t i = 0; i < 3; ++i) {
    pos_col[i] = table.Find(pos_names[i]);
    if (pos_col[i] < 0)
      throw ParseError(path, table.header_line(), "missing column " + pos_names[i]);
  }
  const int time_col = table.Find("time_s");
  const int week_col = table.Find("gps_week"), tow_col = table.Find("tow_s");
  if (time_col < 0 && (week_col < 0 || tow_col < 0))
    throw ParseError(path, table.header_line(), "missing time columns (time_s or gps_week,tow_s)");
  if (frame != nullptr) *frame = enu ? Frame::kEnu : Frame::kEcef;

  std::vector<PositionRecord> out;
  ReorderWindow<PositionRecord> reorder(kReorderWindow, path, warnings);
  CsvRow row;
  while (table.Next(&row)) {
    if (row.fields.size() != table.columns().size()) {
      if (warnings) warnings->Add(path, row.line, "wrong number of fields, row skipped");
      continue;
    }
    const auto field = [&](int c) -> const std::string& {
      return row.fields[static_cast<std::size_t>(c)];
    };
    PositionRecord r;
    bool ok = true;
    if (time_col >= 0) {
      ok = ParseFiniteDouble(field(time_col), &r.time_s);
      r.tow_s = r.time_s;
    } else {
      long long week = 0;
      ok = ParseInt64(field(week_col), &week) && week >= 0 &&
           ParseFiniteDouble(field(tow_col), &r.tow_s);
      r.gps_week = static_cast<int>(week);
      r.time_s = static_cast<double>(week) * kSecondsPerWeek + r.tow_s;
    }
    for (std::size_t i = 0; i < 3 && ok; ++i)
      ok = ParseFiniteDouble(field(pos_col[i]), &r.pos_m[i]);
    if (!ok) {
      if (warnings) warnings->Add(path, row.line, "non-numeric or non-finite field, row skipped");
      continue;
    }
    reorder.Push(r, row.line, &out);
  }
  reorder.Flush(&out);
  return out;
}

bool PositionCsv::Write(const std::string& path, const std::vector<PositionRecord>& records,
                        Frame frame) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  std::fprintf(f, frame == Frame::kEnu ? "time_s,east_m,north_m,up_m\n"
                                       : "time_s,x_ecef_m,y_ecef_m,z_ecef_m\n");
  for (const auto& r : records)
    std::fprintf(f, "%.6f,%.4f,%.4f,%.4f\n", r.time_s, r.pos_m.x(), r.pos_m.y(), r.pos_m.z());
  return std::fclose(f) == 0;
}

}  // namespace dualheading::io
