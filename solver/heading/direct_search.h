// DirectSearch: the NLopt comparator to the grid search. DIRECT-L (Gablonsky
// & Kelley's locally biased DIRECT) over azimuth in [0, 2 pi) and elevation
// in the pitch band minimises the same WrappedPhaseCost of b = L u(az, el);
// the azimuth range is split into sectors, each searched by its own DIRECT-L
// run (see Options::azimuth_sectors); every evaluated point is recorded, the best mutually
// separated ones are polished by a local BOBYQA each and returned as seeds for the sphere refiner,
// so the two global searches compare on equal terms.
#pragma once

#include <string>
#include <vector>

#include "dualheading/solver/dd/dd_system.h"
#include "dualheading/solver/heading/search_seed.h"

namespace dualheading::solver {

class DirectSearch {
 public:
  // What a composing solver passes through unchanged (HeadingSolver holds
  // only this; the pitch band it derives from its own fields).
  struct Tuning {
    // Total cost evaluations, DIRECT and polish together.
    int max_evaluations = 20000;
    // Wall-clock limit of the DIRECT stage [s].
    double max_time_s = 0.2;
    // Number of best distinct seeds returned.
    int max_seeds = 8;
    // Evaluations of the local BOBYQA polish per candidate (0: no polish,
    // the raw DIRECT points are returned).
    int polish_evaluations = 60;
    // Seeds closer than this angle are one minimum [rad]; 0 = half the cost
    // period 1 / (max|h| L), about half a basin's width.
    double min_separation_rad = 0.0;
    // DIRECT-L runs once per azimuth sector, each with its share of the
    // budgets. DIRECT divides the box scaled to a unit square, and over the
    // whole 2 pi x 60 deg band its locally biased splitting settles in one
    // region: on simulated L1 epochs (L = 1-2 m) the true basin was found in
    // 22/40 epochs with 1 sector, 38/40 with 4 and 40/40 with 16; at L = 5 m
    // 31/40 with 16 and 36/40 with 32 (raise max_evaluations there).
    int azimuth_sectors = 16;
  };
  struct Options : Tuning {
    // Pitch prior of the baseline [deg]; the elevation bounds of the search.
    double pitch_min_deg = -30.0;
    double pitch_max_deg = 30.0;

    bool IsValid(std::string* error) const;
  };

  struct Result {
    std::vector<SearchSeed> seeds;  // best first, azimuth in [0, 2 pi)
    int evaluations = 0;            // cost evaluations, DIRECT + polish
    int direct_evaluations = 0;
    double elapsed_s = 0.0;  // wall time of the whole run
    std::string message;     // how DIRECT stopped; why no seeds
  };

  static Result Run(const DdSystem& system, double length_m, const Options& options);
};

}  // namespace dualheading::solver
