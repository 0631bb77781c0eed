// HeadingPipeline::Process.
#include "solver/heading_pipeline.h"

namespace dualheading::solver {

HeadingPipeline::HeadingPipeline(const Options& options, const EphemerisStore& ephemeris)
    : options_(options),
      ephemeris_(ephemeris),
      spp_(options.spp),
      differencer_(options.dd),
      heading_solver_(options.heading) {}

HeadingPipeline::EpochResult HeadingPipeline::Process(const io::ObsEpoch& base,
                                                      const io::ObsEpoch* rover) {
  EpochResult out;
  out.fix.time = base.time;
  out.fix.status = FixStatus::kNone;
  if (rover == nullptr) {
    out.message = "no rover epoch with this time tag";
    return out;
  }
  out.base_spp = spp_.Solve(base, ephemeris_, last_base_ecef_m_ ? &*last_base_ecef_m_ : nullptr);
  out.rover_spp =
      spp_.Solve(*rover, ephemeris_, last_rover_ecef_m_ ? &*last_rover_ecef_m_ : nullptr);
  if (!out.base_spp.valid || !out.rover_spp.valid) {
    out.message = std::string("single-point position failed: ") +
                  (out.base_spp.valid ? "rover: " + out.rover_spp.message
                                      : "base: " + out.base_spp.message);
    return out;
  }
  last_base_ecef_m_ = out.base_spp.position_ecef_m;
  last_rover_ecef_m_ = out.rover_spp.position_ecef_m;
  const DdSystem dd =
      differencer_.Form(base, *rover, out.base_spp, out.rover_spp, ephemeris_, &out.dd_summary,
                        options_.base_position_ecef_m ? &*options_.base_position_ecef_m : nullptr);
  out.fix = heading_solver_.Solve(dd, &out.solver_summary);
  out.fix.time = base.time;
  if (out.fix.status != FixStatus::kFixed) out.message = out.solver_summary.rejection;
  return out;
}

}  // namespace dualheading::solver
