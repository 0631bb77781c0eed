// PairDifferencer: SPP of each receiver (its clock bias is its sampling
// instant), then the double differences of the pair at those instants. The
// first half of every heading epoch, and all of a zero-baseline check.
#pragma once

#include <optional>
#include <string>

#include "io/obs_epoch.h"
#include "solver/dd_system.h"
#include "solver/double_difference.h"
#include "solver/ephemeris_store.h"
#include "solver/spp.h"

namespace dualheading::solver {

class PairDifferencer {
 public:
  struct Options {
    SppSolver::Options spp;
    DoubleDifferencer::Options dd;
    // A surveyed base position [ECEF m] to difference around instead of the
    // per-epoch SPP (an SPP error of metres changes nothing at short baselines).
    std::optional<Eigen::Vector3d> base_position_ecef_m;
  };

  struct Result {
    bool ok = false;  // false: SPP of a receiver failed (see message)
    DdSystem dd;
    DoubleDifferencer::Summary dd_summary;
    SppSolution base_spp, rover_spp;
    std::string message;
  };

  PairDifferencer(const Options& options, const EphemerisStore& ephemeris);

  Result Difference(const io::ObsEpoch& base, const io::ObsEpoch& rover);
  const Options& options() const { return options_; }

 private:
  Options options_;
  const EphemerisStore& ephemeris_;
  SppSolver spp_;
  DoubleDifferencer differencer_;
  // Last good SPP positions: only a starting point for the next iteration.
  std::optional<Eigen::Vector3d> last_base_ecef_m_, last_rover_ecef_m_;
};

}  // namespace dualheading::solver
