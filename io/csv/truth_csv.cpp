// TruthCsv::Read.
#include "dualheading/io/csv/truth_csv.h"

#include <array>
#include <limits>

#include "dualheading/io/constants.h"
#include "dualheading/io/csv/csv_table.h"

namespace dualheading::io {

const char* TruthCsv::kHeader =
    "gps_week,tow_s,heading_deg,pitch_deg,baseline_e_m,baseline_n_m,baseline_u_m,num_sats,"
    "crb_heading_deg,crb_pitch_deg";

std::vector<TruthRecord> TruthCsv::Read(const std::string& path, WarningLog* warnings) {
  CsvTable table(path, warnings);
  const auto col = table.RequireColumns(
      {"gps_week", "tow_s", "heading_deg", "pitch_deg", "baseline_e_m", "baseline_n_m",
       "baseline_u_m", "num_sats", "crb_heading_deg", "crb_pitch_deg"},
      /*allow_extra_columns=*/true);
  // The bound is optional per epoch: "nan" or empty means none; anything
  // else unparsable is read as NaN with a warning, without dropping the row.
  const auto parse = [&](const CsvRow& row, TruthRecord* r) -> const char* {
    const auto f = [&](std::size_t i) -> const std::string& { return row.fields[col[i]]; };
    long long week = 0, sats = 0;
    if (!ParseInt64(f(0), &week) || week < 0 || !ParseFiniteDouble(f(1), &r->tow_s))
      return "bad gps_week or tow_s, row skipped";
    r->gps_week = static_cast<int>(week);
    r->time_s = static_cast<double>(week) * kSecondsPerWeek + r->tow_s;
    const std::array<double*, 5> required = {&r->heading_deg, &r->pitch_deg, &r->baseline_e_m,
                                             &r->baseline_n_m, &r->baseline_u_m};
    bool ok = ParseInt64(f(7), &sats) && sats >= 0;
    for (std::size_t i = 0; i < required.size(); ++i)
      ok = ParseFiniteDouble(f(2 + i), required[i]) && ok;
    if (!ok) return "non-numeric or non-finite truth field, row skipped";
    r->num_sats = static_cast<int>(sats);
    for (auto [i, v] : {std::pair{std::size_t{8}, &r->crb_heading_deg},
                        std::pair{std::size_t{9}, &r->crb_pitch_deg}}) {
      if (!ParseFiniteDouble(f(i), v)) {
        if (f(i) != "nan" && !f(i).empty() && warnings != nullptr)
          warnings->Add(path, row.line, "bad Cramer-Rao field, read as NaN");
        *v = std::numeric_limits<double>::quiet_NaN();
      }
    }
    return nullptr;
  };
  return ReadRows<TruthRecord>(table, kReorderWindow, warnings, parse);
}

}  // namespace dualheading::io
