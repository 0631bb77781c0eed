// `solve --compare-relposned`: the heading a u-blox F9 moving-base rover
// reports itself (UBX NAV-RELPOSNED) next to ours, epoch by epoch. The
// RELPOSNED vector runs from the moving base to the rover, like our baseline
// from antenna 1 (--base) to antenna 2 (--rover); mounting corrections
// (--mounting-yaw-deg) are not applied to it.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "dualheading/io/csv/heading_csv.h"
#include "dualheading/io/diagnostics.h"
#include "dualheading/io/gnss_time.h"
#include "dualheading/io/output/heading_writer.h"
#include "dualheading/io/ubx/ubx_messages.h"

namespace dualheading::apps {

class RelPosNedComparison {
 public:
  // Reads every NAV-RELPOSNED of the UBX logs among the two: the rover's
  // (where an F9 moving-base rover puts it) or, if the rover log has none,
  // the base's. Throws io::ParseError when neither log is UBX.
  RelPosNedComparison(const std::string& base_path, const std::string& rover_path,
                      io::WarningLog* warnings);

  // relposned_heading_deg, relposned_valid, heading_minus_relposned_deg.
  static std::vector<io::ExtraColumn> Columns();
  // Values of Columns() for our record of the epoch at `time`: NaN heading
  // and valid 0 when no RELPOSNED has this time tag; the difference (wrapped
  // to [-180, 180)) only where ours is not none and theirs is valid
  // (gnssFixOK, relPosValid and relPosHeadingValid).
  std::vector<double> Compare(const io::GnssTime& time, const io::HeadingRecord& ours);
  // Messages read, epochs matched, and mean / RMS of the difference over the
  // epochs where ours is fixed and theirs valid.
  void PrintSummary(std::FILE* out) const;

  const std::string& source() const { return source_; }
  std::size_t messages() const { return by_time_ms_.size(); }
  long compared() const { return compared_; }
  double mean_difference_deg() const { return compared_ ? diff_sum_ / compared_ : 0.0; }

 private:
  std::string source_;                                   // the log the messages come from
  std::map<std::int64_t, io::UbxRelPosNed> by_time_ms_;  // GPS time [ms]
  long matched_ = 0, matched_valid_ = 0, compared_ = 0;
  double diff_sum_ = 0, diff_sq_sum_ = 0;
};

}  // namespace dualheading::apps
