// HeadingPipeline: one epoch pair from observations to a HeadingFix:
// SPP of each receiver (clock bias = its sampling instant), double
// differences at those instants, then HeadingSolver. Usable from a
// navigation program with epochs from any ObsSource.
#pragma once

#include <optional>
#include <string>

#include "io/obs_epoch.h"
#include "solver/ambiguity_tracker.h"
#include "solver/dd_system.h"
#include "solver/double_difference.h"
#include "solver/ephemeris_store.h"
#include "solver/heading_fix.h"
#include "solver/heading_solver.h"
#include "solver/pair_differencer.h"
#include "solver/spp.h"

namespace dualheading::solver {

// kInstantaneous: every epoch searched on its own; kContinuous: integers
// kept across epochs by an AmbiguityTracker (DESIGN.md solver::track).
enum class HeadingMode { kInstantaneous, kContinuous };

class HeadingPipeline {
 public:
  struct Options {
    HeadingMode mode = HeadingMode::kInstantaneous;
    SppSolver::Options spp;
    DoubleDifferencer::Options dd;
    HeadingSolver::Options heading;
    // Tracking thresholds for kContinuous; its `heading` is taken from the
    // field above, and slip-flagged phases are kept (marked) for it.
    AmbiguityTracker::Options tracker;
    // A surveyed base position [ECEF m] to difference around instead of the
    // per-epoch SPP (an SPP error of metres changes nothing at short baselines).
    std::optional<Eigen::Vector3d> base_position_ecef_m;
  };

  struct EpochResult {
    HeadingFix fix;
    HeadingSolver::Summary solver_summary;      // when a search ran
    AmbiguityTracker::Summary tracker_summary;  // kContinuous only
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
  PairDifferencer differencer_;
  HeadingSolver heading_solver_;
  AmbiguityTracker tracker_;
};

}  // namespace dualheading::solver
