// HeadingPipeline: one epoch pair from observations to a HeadingFix:
// SPP of each receiver (clock bias = its sampling instant), double
// differences at those instants, then HeadingSolver. Usable from a
// navigation program with epochs from any ObsSource.
#pragma once

#include <optional>
#include <string>

#include "io/obs_epoch.h"
#include "solver/dd_system.h"
#include "solver/double_difference.h"
#include "solver/ephemeris_store.h"
#include "solver/heading_fix.h"
#include "solver/heading_solver.h"
#include "solver/spp.h"

namespace dualheading::solver {

class HeadingPipeline {
 public:
  struct Options {
    SppSolver::Options spp;
    DoubleDifferencer::Options dd;
    HeadingSolver::Options heading;
    // A surveyed base position [ECEF m] to difference around instead of the
    // per-epoch SPP (an SPP error of metres changes nothing at short baselines).
    std::optional<Eigen::Vector3d> base_position_ecef_m;
  };

  struct EpochResult {
    HeadingFix fix;
    HeadingSolver::Summary solver_summary;
    DoubleDifferencer::Summary dd_summary;
    SppSolution base_spp, rover_spp;
    std::string message;  // why there is no solution, if there is none
  };

  HeadingPipeline(const Options& options, const EphemerisStore& ephemeris);

  // `rover` null: the base epoch has no partner (status none).
  EpochResult Process(const io::ObsEpoch& base, const io::ObsEpoch* rover);
  const Options& options() const { return options_; }

 private:
  Options options_;
  const EphemerisStore& ephemeris_;
  SppSolver spp_;
  DoubleDifferencer differencer_;
  HeadingSolver heading_solver_;
  // Last good SPP positions: only a starting point for the next iteration.
  std::optional<Eigen::Vector3d> last_base_ecef_m_, last_rover_ecef_m_;
};

}  // namespace dualheading::solver
