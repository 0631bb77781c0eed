// PairDifferencer::Difference.
#include "solver/pair_differencer.h"

namespace dualheading::solver {

PairDifferencer::PairDifferencer(const Options& options, const EphemerisStore& ephemeris)
    : options_(options), ephemeris_(ephemeris), spp_(options.spp), differencer_(options.dd) {}

PairDifferencer::Result PairDifferencer::Difference(const io::ObsEpoch& base,
                                                    const io::ObsEpoch& rover) {
  Result out;
  out.dd.time = base.time;
  out.base_spp = spp_.Solve(base, ephemeris_, last_base_ecef_m_ ? &*last_base_ecef_m_ : nullptr);
  out.rover_spp =
      spp_.Solve(rover, ephemeris_, last_rover_ecef_m_ ? &*last_rover_ecef_m_ : nullptr);
  if (!out.base_spp.valid || !out.rover_spp.valid) {
    out.message =
        std::string("single-point position failed: ") +
        (out.base_spp.valid ? "rover: " + out.rover_spp.message : "base: " + out.base_spp.message);
    return out;
  }
  last_base_ecef_m_ = out.base_spp.position_ecef_m;
  last_rover_ecef_m_ = out.rover_spp.position_ecef_m;
  out.dd =
      differencer_.Form(base, rover, out.base_spp, out.rover_spp, ephemeris_, &out.dd_summary,
                        options_.base_position_ecef_m ? &*options_.base_position_ecef_m : nullptr);
  out.ok = true;
  return out;
}

}  // namespace dualheading::solver
