// TruthCsv: the simulator's per-epoch truth (`dualheading simulate` writes
// truth.csv). Format (one header line, all 10 columns required, any order):
//   gps_week,tow_s,heading_deg,pitch_deg,baseline_e_m,baseline_n_m,
//   baseline_u_m,num_sats,crb_heading_deg,crb_pitch_deg
// The Cramer-Rao columns may be "nan" (no bound for that epoch: too few
// satellites); every other field must be finite, else the row is skipped with
// a warning. Rows up to 16 lines out of time order are re-sorted.
#pragma once

#include <string>
#include <vector>

#include "dualheading/io/diagnostics.h"

namespace dualheading::io {

struct TruthRecord {
  int gps_week = 0;
  double tow_s = 0.0;
  double time_s = 0.0;  // continuous GPS time gps_week * 604800 + tow_s [s]
  double heading_deg = 0.0;
  double pitch_deg = 0.0;
  double baseline_e_m = 0.0, baseline_n_m = 0.0, baseline_u_m = 0.0;
  int num_sats = 0;
  double crb_heading_deg = 0.0;  // Cramer-Rao sigma [deg]; NaN when absent
  double crb_pitch_deg = 0.0;
};

class TruthCsv {
 public:
  static constexpr std::size_t kReorderWindow = 16;
  static const char* kHeader;  // the header line, without newline
  // Throws ParseError on an unreadable file, missing header or missing column.
  static std::vector<TruthRecord> Read(const std::string& path, WarningLog* warnings = nullptr);
};

}  // namespace dualheading::io
