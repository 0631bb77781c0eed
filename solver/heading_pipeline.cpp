// HeadingPipeline::Process.
#include "solver/heading_pipeline.h"

namespace dualheading::solver {

namespace {
PairDifferencer::Options DifferencingOptions(const HeadingPipeline::Options& o) {
  PairDifferencer::Options d;
  d.spp = o.spp;
  d.dd = o.dd;
  // The tracker needs to see slip-flagged phases (marked, not dropped).
  if (o.mode == HeadingMode::kContinuous) d.dd.exclude_slip_flagged = false;
  d.base_position_ecef_m = o.base_position_ecef_m;
  return d;
}

AmbiguityTracker::Options TrackerOptions(const HeadingPipeline::Options& o) {
  AmbiguityTracker::Options t = o.tracker;
  t.heading = o.heading;
  return t;
}
}  // namespace

HeadingPipeline::HeadingPipeline(const Options& options, const EphemerisStore& ephemeris)
    : options_(options),
      differencer_(DifferencingOptions(options), ephemeris),
      heading_solver_(options.heading),
      tracker_(TrackerOptions(options)) {}

HeadingPipeline::EpochResult HeadingPipeline::Process(const io::ObsEpoch& base,
                                                      const io::ObsEpoch* rover) {
  EpochResult out;
  out.fix.time = base.time;
  out.fix.status = FixStatus::kNone;
  if (rover == nullptr) {
    out.message = "no rover epoch with this time tag";
    return out;
  }
  PairDifferencer::Result diff = differencer_.Difference(base, *rover);
  out.base_spp = std::move(diff.base_spp);
  out.rover_spp = std::move(diff.rover_spp);
  out.dd_summary = diff.dd_summary;
  if (!diff.ok) {
    out.message = diff.message;
    return out;
  }
  if (options_.mode == HeadingMode::kContinuous) {
    out.fix = tracker_.Process(diff.dd, &out.tracker_summary);
    if (out.tracker_summary.searched) out.solver_summary = out.tracker_summary.search;
    out.fix.time = base.time;
    if (out.fix.status != FixStatus::kFixed) out.message = out.tracker_summary.message;
    return out;
  }
  out.fix = heading_solver_.Solve(diff.dd, &out.solver_summary);
  out.fix.time = base.time;
  if (out.fix.status != FixStatus::kFixed) out.message = out.solver_summary.rejection;
  return out;
}

}  // namespace dualheading::solver
