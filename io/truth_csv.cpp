// TruthCsv::Read.
#include "io/truth_csv.h"

#include <array>
#include <limits>

#include "io/constants.h"
#include "io/csv_table.h"

namespace dualheading::io {

const char* TruthCsv::kHeader =
    "gps_week,tow_s,heading_deg,pitch_deg,baseline_e_m,baseline_n_m,baseline_u_m,num_sats,"
    "crb_heading_deg,crb_pitch_deg";

namespace {
constexpr std::size_t kColumns = 10;
const std::array<const char*, kColumns> kNames = {
    "gps_week",     "tow_s",        "heading_deg", "pitch_deg",       "baseline_e_m",
    "baseline_n_m", "baseline_u_m", "num_sats",    "crb_heading_deg", "crb_pitch_deg"};
}  // namespace

std::vector<TruthRecord> TruthCsv::Read(const std::string& path, WarningLog* warnings) {
  CsvTable table(path);
  std::array<std::size_t, kColumns> col{};
  for (std::size_t i = 0; i < kColumns; ++i) {
    const int c = table.Find(kNames[i]);
    if (c < 0)
      throw ParseError(path, table.header_line(), std::string("missing column ") + kNames[i]);
    col[i] = static_cast<std::size_t>(c);
  }
  const std::size_t num_fields = table.columns().size();
  const auto warn = [&](long line, const char* msg) {
    if (warnings) warnings->Add(path, line, msg);
  };

  std::vector<TruthRecord> out;
  ReorderWindow<TruthRecord> reorder(kReorderWindow, path, warnings);
  CsvRow row;
  while (table.Next(&row)) {
    if (row.fields.size() != num_fields) {
      warn(row.line, "wrong number of fields, row skipped");
      continue;
    }
    const auto f = [&](std::size_t i) -> const std::string& { return row.fields[col[i]]; };
    TruthRecord r;
    long long week = 0, sats = 0;
    if (!ParseInt64(f(0), &week) || week < 0 || !ParseFiniteDouble(f(1), &r.tow_s)) {
      warn(row.line, "bad gps_week or tow_s, row skipped");
      continue;
    }
    r.gps_week = static_cast<int>(week);
    r.time_s = static_cast<double>(week) * kSecondsPerWeek + r.tow_s;
    const std::array<double*, 5> required = {&r.heading_deg, &r.pitch_deg, &r.baseline_e_m,
                                             &r.baseline_n_m, &r.baseline_u_m};
    bool ok = ParseInt64(f(7), &sats) && sats >= 0;
    for (std::size_t i = 0; i < required.size(); ++i)
      ok = ParseFiniteDouble(f(2 + i), required[i]) && ok;
    if (!ok) {
      warn(row.line, "non-numeric or non-finite truth field, row skipped");
      continue;
    }
    r.num_sats = static_cast<int>(sats);
    // The bound is optional per epoch: "nan" or empty means none.
    for (auto [i, v] : {std::pair{std::size_t{8}, &r.crb_heading_deg},
                        std::pair{std::size_t{9}, &r.crb_pitch_deg}}) {
      if (!ParseFiniteDouble(f(i), v)) {
        if (f(i) != "nan" && !f(i).empty()) warn(row.line, "bad Cramer-Rao field, read as NaN");
        *v = std::numeric_limits<double>::quiet_NaN();
      }
    }
    reorder.Push(r, row.line, &out);
  }
  reorder.Flush(&out);
  return out;
}

}  // namespace dualheading::io
