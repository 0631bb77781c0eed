// GridSearch: the global search of the heading solver. It evaluates the
// ambiguity-free WrappedPhaseCost on a near-uniform Fibonacci lattice over the
// part of the sphere |b| = L inside the pitch band, keeps the lattice's local
// minima, polishes the best of them (integers rounded at the lattice point,
// then a constrained Gauss-Newton on the sphere: the "fine" stage of a
// coarse-to-fine search) and returns the K best distinct ones as seeds.
//
// Spacing. Row i of the wrapped cost goes through a full cycle when the
// baseline turns by 1 / (|h_i| L) rad (|h| = |e_sat - e_ref| / lambda <= 2 /
// lambda), so the cost's basins are about period = 1 / (max|h| L) wide. The
// lattice spacing is spacing_factor * period; a lattice point then lies within
// ~0.6 spacing of every basin's minimum, close enough that rounding the
// integers there gives that basin's integer vector for factors up to ~0.6.
//
// Long baselines. The number of basins grows with L^2 (10 m: ~10^5 lattice
// points). The DD code alone puts the baseline within ~0.5 m: beyond ~2 m
// that is a small part of the sphere, and only its lattice points are
// evaluated (Tuning::code_region_sigmas).
#pragma once

#include <string>
#include <vector>

#include "dualheading/solver/dd/dd_system.h"
#include "dualheading/solver/heading/search_seed.h"

namespace dualheading::solver {

class GridSearch {
 public:
  // What a composing solver passes through unchanged (HeadingSolver holds
  // only this; the pitch band it derives from its own fields).
  struct Tuning {
    // Number of best distinct seeds returned (K).
    int max_seeds = 8;
    // Lattice spacing as a fraction of the cost period 1 / (max|h| L). 0.5
    // keeps every basin's rounding region hit (see above) and, with the
    // polish, ranks the true basin first as reliably as 0.25 does (tested)
    // at a quarter of the points.
    double spacing_factor = 0.5;
    // Upper bound on lattice points in the band; the spacing grows to fit.
    int max_points = 2'000'000;
    // Evaluate the lattice with OpenMP threads.
    bool parallel = true;
    // Seeds closer than this many lattice spacings are one minimum.
    double min_separation_spacings = 2.0;
    // Best lattice minima polished on the sphere (0: return raw lattice minima).
    int polish_candidates = 32;
    // Code region (long baselines): only lattice points whose baseline L u
    // lies within this many sigmas (Mahalanobis) of the DD-code baseline are
    // evaluated; the code covariance is scaled up by the code fit's variance
    // factor when that exceeds 1. Taken from code_region_min_length_m on and
    // only when it leaves out more than half of the band (the code's ~0.5 m
    // sigma covers most of the band up to ~2 m). 0: off. The second best
    // candidate is then the best one the code allows (see DESIGN.md, "Long
    // baselines"). 6 sigma: chi^2(3) tail 1e-7.
    double code_region_sigmas = 6.0;
    // Shorter baselines search the whole band: their search is fast anyway
    // and their ratio keeps its meaning against every candidate.
    double code_region_min_length_m = 2.5;
  };
  struct Options : Tuning {
    // Pitch prior of the baseline [deg]: only this band of the sphere is searched.
    double pitch_min_deg = -30.0;
    double pitch_max_deg = 30.0;

    bool IsValid(std::string* error) const;
  };

  struct Result {
    // Best first; azimuth/elevation of the (polished) minimum and its cost.
    std::vector<SearchSeed> seeds;
    int num_points = 0;             // lattice points evaluated
    int num_local_minima = 0;       // lattice points no worse than all neighbours
    double spacing_rad = 0.0;       // lattice spacing used
    double period_rad = 0.0;        // 1 / (max|h| L)
    int num_band_points = 0;        // lattice points in the pitch band
    bool code_region_used = false;  // only the code region's points evaluated
    std::string message;            // empty on success, else why no seeds
  };

  static Result Run(const DdSystem& system, double length_m, const Options& options);

  // 1 / (max_i |h_i| L): the angle over which the fastest row's wrapped
  // residual goes through one cycle.
  static double CostPeriod_rad(const DdSystem& system, double length_m);

  // The Fibonacci lattice with `total_points` on the whole sphere: point i
  // has z = 1 - (2i + 1) / total_points and azimuth i * golden angle.
  static void LatticePoint(long long i, long long total_points, double* azimuth_rad,
                           double* elevation_rad);
};

}  // namespace dualheading::solver
