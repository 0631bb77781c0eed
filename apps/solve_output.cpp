// Fix -> record conversion and the solve summary.
#include "apps/solve_output.h"

#include <cmath>

#include "io/constants.h"
#include "io/obs_epoch.h"

namespace dualheading::apps {

io::HeadingRecord ToRecord(const solver::HeadingFix& fix) {
  io::HeadingRecord r;
  r.gps_week = fix.time.Week();
  r.tow_s = fix.time.Tow();
  r.status = fix.status == solver::FixStatus::kFixed   ? io::HeadingStatus::kFixed
             : fix.status == solver::FixStatus::kFloat ? io::HeadingStatus::kFloat
                                                       : io::HeadingStatus::kNone;
  r.num_sats = fix.num_sats;
  if (r.status == io::HeadingStatus::kNone) {
    r.heading_deg = r.pitch_deg = r.sigma_heading_deg = r.sigma_pitch_deg = io::kMissing;
    r.baseline_e_m = r.baseline_n_m = r.baseline_u_m = r.length_m = r.ratio = io::kMissing;
    return r;
  }
  r.heading_deg = fix.heading_deg;
  r.pitch_deg = fix.pitch_deg;
  r.sigma_heading_deg = fix.sigma_heading_deg();
  r.sigma_pitch_deg = fix.sigma_pitch_deg();
  r.baseline_e_m = fix.baseline_enu_m.x();
  r.baseline_n_m = fix.baseline_enu_m.y();
  r.baseline_u_m = fix.baseline_enu_m.z();
  r.length_m = fix.length_m;
  r.ratio = fix.ratio;
  return r;
}

void SolveTally::Add(const solver::HeadingFix& fix) {
  ++epochs;
  if (fix.status == solver::FixStatus::kFixed) {
    ++fixed;
    sats_sum += fix.num_sats;
    sin_sum += std::sin(fix.heading_deg * io::kDegToRad);
    cos_sum += std::cos(fix.heading_deg * io::kDegToRad);
  } else if (fix.status == solver::FixStatus::kFloat) {
    ++floats;
  }
}

void SolveTally::Print(std::FILE* out) const {
  std::fprintf(out, "epochs %ld  fixed %ld (%.1f%%)  float %ld  none %ld\n", epochs, fixed,
               epochs ? 100.0 * fixed / epochs : 0.0, floats, epochs - fixed - floats);
  if (fixed > 0) {
    double mean = std::atan2(sin_sum, cos_sum) * io::kRadToDeg;
    if (mean < 0) mean += 360.0;
    std::fprintf(out, "mean heading of fixed epochs %.3f deg, mean satellites %.1f\n", mean,
                 static_cast<double>(sats_sum) / fixed);
  }
}

}  // namespace dualheading::apps
