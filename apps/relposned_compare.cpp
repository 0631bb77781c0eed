// RelPosNedComparison: NAV-RELPOSNED read ahead, matched by time tag.
#include "apps/relposned_compare.h"

#include <cmath>

#include "dualheading/io/angles.h"
#include "dualheading/io/obs_epoch.h"
#include "dualheading/io/obs_source_factory.h"
#include "dualheading/io/ubx/ubx_reader.h"

namespace dualheading::apps {
namespace {

std::int64_t TimeMs(const io::GnssTime& t) {
  return static_cast<std::int64_t>(std::llround(t.Week() * 604800000.0 + t.Tow() * 1e3));
}

std::map<std::int64_t, io::UbxRelPosNed> ReadRelPosNed(const std::string& path,
                                                       io::WarningLog* warnings) {
  io::UbxReader reader(path, warnings);
  std::map<std::int64_t, io::UbxRelPosNed> out;
  io::ObsEpoch epoch;
  auto take = [&] {
    for (const auto& r : reader.TakeRelPosNed())
      if (r.time != io::GnssTime()) out[TimeMs(r.time)] = r;  // undated: before any RAWX
  };
  while (reader.Next(&epoch)) take();
  take();
  return out;
}

}  // namespace

RelPosNedComparison::RelPosNedComparison(const std::string& base_path,
                                         const std::string& rover_path, io::WarningLog* warnings) {
  const bool base_ubx = io::DetectObsFormat(base_path) == io::ObsFormat::kUbx;
  const bool rover_ubx = io::DetectObsFormat(rover_path) == io::ObsFormat::kUbx;
  if (!base_ubx && !rover_ubx)
    throw io::ParseError(base_path, 0,
                         "--compare-relposned needs a UBX log (NAV-RELPOSNED), but neither "
                         "this nor " +
                             rover_path + " is UBX");
  if (rover_ubx) {
    source_ = rover_path;
    by_time_ms_ = ReadRelPosNed(rover_path, warnings);
  }
  if (by_time_ms_.empty() && base_ubx) {
    source_ = base_path;
    by_time_ms_ = ReadRelPosNed(base_path, warnings);
  }
}

std::vector<io::ExtraColumn> RelPosNedComparison::Columns() {
  return {{"relposned_heading_deg", 5}, {"relposned_valid", 0}, {"heading_minus_relposned_deg", 4}};
}

std::vector<double> RelPosNedComparison::Compare(const io::GnssTime& time,
                                                 const io::HeadingRecord& ours) {
  const auto it = by_time_ms_.find(TimeMs(time));
  if (it == by_time_ms_.end()) return {io::kMissing, 0.0, io::kMissing};
  const io::UbxRelPosNed& r = it->second;
  ++matched_;
  const bool valid = r.gnss_fix_ok && r.rel_pos_valid && r.rel_pos_heading_valid;
  double diff = io::kMissing;
  if (valid) {
    ++matched_valid_;
    if (ours.status != io::HeadingStatus::kNone) {
      diff = io::AngleDiff_deg(ours.heading_deg, r.rel_pos_heading_deg);
      if (ours.status == io::HeadingStatus::kFixed) {
        ++compared_;
        diff_sum_ += diff;
        diff_sq_sum_ += diff * diff;
      }
    }
  }
  return {r.rel_pos_heading_deg, valid ? 1.0 : 0.0, diff};
}

void RelPosNedComparison::PrintSummary(std::FILE* out) const {
  std::fprintf(out, "RELPOSNED (%s): %zu messages, %ld epochs matched, %ld valid", source_.c_str(),
               by_time_ms_.size(), matched_, matched_valid_);
  if (compared_ > 0)
    std::fprintf(out,
                 "; ours fixed and theirs valid %ld: heading - RELPOSNED mean %.3f deg, "
                 "RMS %.3f deg\n",
                 compared_, diff_sum_ / compared_, std::sqrt(diff_sq_sum_ / compared_));
  else
    std::fprintf(out, "; no epoch with ours fixed and theirs valid\n");
}

}  // namespace dualheading::apps
