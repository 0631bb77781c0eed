// Tests of the lattice search: lattice properties and that the true minimum is
// never missed over random skies, baselines and attitudes.
#include "dualheading/solver/heading/grid_search.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "dualheading/io/constants.h"
#include "dualheading/solver/dd/wrapped_phase_cost.h"
#include "dualheading/solver/heading/code_baseline.h"
#include "dualheading/solver/sim/dd_simulation.h"

namespace dualheading::solver {
namespace {

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

Eigen::Vector3d SeedDirection(const SearchSeed& s) {
  return WrappedPhaseCost::Direction(s.azimuth_rad, s.elevation_rad);
}

TEST(GridSearchTest, FibonacciLatticeIsNearUniform) {
  const long long total = 2000;
  std::vector<Eigen::Vector3d> p(total);
  for (long long i = 0; i < total; ++i) {
    double az, el;
    GridSearch::LatticePoint(i, total, &az, &el);
    p[i] = WrappedPhaseCost::Direction(az, el);
  }
  const double spacing = std::sqrt(4.0 * io::kPi / total);
  double worst_nn = 0, best_nn = 10;
  for (long long i = 0; i < total; ++i) {
    double nn = 10;
    for (long long j = 0; j < total; ++j)
      if (j != i) nn = std::min(nn, (p[i] - p[j]).norm());
    worst_nn = std::max(worst_nn, nn);
    best_nn = std::min(best_nn, nn);
  }
  EXPECT_LT(worst_nn, 1.3 * spacing);
  EXPECT_GT(best_nn, 0.6 * spacing);
}

TEST(GridSearchTest, RejectsBadInput) {
  GridSearch::Options opt;
  opt.pitch_min_deg = 10;
  opt.pitch_max_deg = 0;
  std::string err;
  EXPECT_FALSE(opt.IsValid(&err));
  DdSystem empty;
  const auto r = GridSearch::Run(empty, 1.0, GridSearch::Options{});
  EXPECT_TRUE(r.seeds.empty());
  EXPECT_FALSE(r.message.empty());
}

struct Case {
  double length_m;
  double spacing_factor;
  int polish;
};

class GridSearchTruthTest : public ::testing::TestWithParam<Case> {};

// Over random epochs (8-12 satellites, 3 mm, heading uniform, pitch +-20 deg)
// a seed lies in the true basin every time, nothing is better than the best
// seed, and the best seed is the truth's basin in almost every epoch.
TEST_P(GridSearchTruthTest, NeverMissesTheTrueMinimum) {
  const Case c = GetParam();
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> heading(0, 360), pitch(-20, 20);
  std::uniform_int_distribution<int> nsat(8, 12);
  GridSearch::Options opt;
  opt.spacing_factor = c.spacing_factor;
  opt.polish_candidates = c.polish;
  const int trials = c.polish > 0 ? 100 : 40;  // the unpolished dense lattice is slow
  int in_basin = 0, best_is_true = 0;
  for (int t = 0; t < trials; ++t) {
    const auto sky = DdSimulator::RandomSky(nsat(rng), 10.0, rng);
    const Eigen::Vector3d b = DdSimulator::Baseline(c.length_m, heading(rng), pitch(rng));
    const auto sim = DdSimulator::Simulate(sky, b, DdSimulator::Options{}, rng);
    const auto r = GridSearch::Run(sim.system, c.length_m, opt);
    ASSERT_FALSE(r.seeds.empty()) << r.message;
    EXPECT_GT(r.num_points, 0);
    EXPECT_LT(r.spacing_rad, 0.7 * r.period_rad);
    // A seed is in the true basin when rounding there gives the true integers.
    const WrappedPhaseCost cost(sim.system);
    auto in_true_basin = [&](const SearchSeed& s) {
      return cost.NearestIntegers(c.length_m * SeedDirection(s)) == sim.true_integers;
    };
    bool found = false;
    for (const auto& s : r.seeds) found = found || in_true_basin(s);
    in_basin += found;
    best_is_true += in_true_basin(r.seeds[0]);
    // The global minimum is never missed: nothing beats the best seed,
    // not even the truth (whose basin minimum is <= its cost).
    if (c.polish > 0) {
      EXPECT_LE(r.seeds[0].cost, cost(b) + 1e-9) << "trial " << t;
    }
    // Seeds are sorted and distinct.
    for (std::size_t k = 1; k < r.seeds.size(); ++k) {
      EXPECT_LE(r.seeds[k - 1].cost, r.seeds[k].cost);
      EXPECT_GT(AngleBetween(SeedDirection(r.seeds[k - 1]), SeedDirection(r.seeds[k])),
                1.5 * r.spacing_rad);
    }
  }
  EXPECT_EQ(in_basin, trials);
  // With 7-8 rows a wrong candidate sometimes fits better than the truth
  // (the validation's job to reject); with more rows the truth wins.
  EXPECT_GE(best_is_true, 0.94 * trials);
}

INSTANTIATE_TEST_SUITE_P(Baselines, GridSearchTruthTest,
                         ::testing::Values(Case{0.32, 0.5, 32}, Case{1.0, 0.5, 32},
                                           Case{2.0, 0.5, 32}, Case{1.0, 0.25, 0},
                                           Case{2.0, 0.25, 0}));

// The lattice minimum is the global minimum of the cost: a 4x denser lattice
// without polish finds nothing better than the polished best seed.
TEST(GridSearchTest, NoBetterMinimumOnADenserLattice) {
  std::mt19937 rng(7);
  for (int t = 0; t < 10; ++t) {
    const auto sky = DdSimulator::RandomSky(10, 10.0, rng);
    const Eigen::Vector3d b = DdSimulator::Baseline(1.0, 360.0 * t / 10, 3.0 * t - 15);
    const auto sim = DdSimulator::Simulate(sky, b, DdSimulator::Options{}, rng);
    const auto coarse = GridSearch::Run(sim.system, 1.0, GridSearch::Options{});
    GridSearch::Options dense;
    dense.spacing_factor = 0.125;
    dense.polish_candidates = 0;
    const auto fine = GridSearch::Run(sim.system, 1.0, dense);
    EXPECT_GT(fine.num_points, 10 * coarse.num_points);
    EXPECT_LE(coarse.seeds[0].cost, fine.seeds[0].cost + 1e-9);
  }
}

TEST(GridSearchTest, ParallelAndSerialAgree) {
  std::mt19937 rng(9);
  const auto sky = DdSimulator::RandomSky(12, 10.0, rng);
  const auto sim =
      DdSimulator::Simulate(sky, DdSimulator::Baseline(2.0, 200, 4), DdSimulator::Options{}, rng);
  GridSearch::Options opt;
  opt.spacing_factor = 0.25;  // big enough a lattice to run threaded
  const auto a = GridSearch::Run(sim.system, 2.0, opt);
  EXPECT_GT(a.num_points, 16384);
  opt.parallel = false;
  const auto b = GridSearch::Run(sim.system, 2.0, opt);
  ASSERT_EQ(a.seeds.size(), b.seeds.size());
  EXPECT_EQ(a.num_local_minima, b.num_local_minima);
  for (std::size_t k = 0; k < a.seeds.size(); ++k) EXPECT_EQ(a.seeds[k].cost, b.seeds[k].cost);
}

TEST(GridSearchTest, PitchBandLimitsTheLattice) {
  std::mt19937 rng(11);
  const auto sky = DdSimulator::RandomSky(10, 10.0, rng);
  const auto sim =
      DdSimulator::Simulate(sky, DdSimulator::Baseline(1.0, 50, 0), DdSimulator::Options{}, rng);
  GridSearch::Options narrow;
  narrow.pitch_min_deg = -5;
  narrow.pitch_max_deg = 5;
  const auto n = GridSearch::Run(sim.system, 1.0, narrow);
  const auto w = GridSearch::Run(sim.system, 1.0, GridSearch::Options{});
  EXPECT_NEAR(static_cast<double>(n.num_points) / w.num_points,
              std::sin(5 * io::kDegToRad) / std::sin(30 * io::kDegToRad), 0.01);
  GridSearch::Options capped;
  capped.max_points = 1000;
  const auto c = GridSearch::Run(sim.system, 1.0, capped);
  EXPECT_LE(c.num_points, 1001);
  EXPECT_GT(c.spacing_rad, w.spacing_rad);
}

// The local minima (count and the best seed's lattice point) are those of the
// plain definition: every Fibonacci offset within 1.5 spacings in z tried,
// costs from WrappedPhaseCost (whitening) at GridSearch::LatticePoint, so
// neither the pruning of offsets that cannot be neighbours, nor the azimuth
// recurrence, nor the O(n) cost of the grouped DD covariance changes them;
// also with a covariance of no such structure (the whitening path).
TEST(GridSearchTest, LocalMinimaMatchTheUnprunedDefinition) {
  std::mt19937 rng(21);
  for (const double pitch_max : {30.0, 60.0, 90.0}) {
    for (const double length : {0.5, 2.0}) {
      const auto sky = DdSimulator::RandomSky(14, 10.0, rng);
      auto sim = DdSimulator::Simulate(sky, DdSimulator::Baseline(length, 77, 5),
                                       DdSimulator::Options{}, rng);
      if (pitch_max == 60.0) {  // no longer diagonal + constant per group
        auto& q = sim.system.covariance_cycles2;
        const int last = static_cast<int>(q.rows()) - 1;
        q(0, last) = q(last, 0) = q(0, last) + 0.01 * std::sqrt(q(0, 0) * q(last, last));
      }
      GridSearch::Options opt;
      opt.pitch_min_deg = -pitch_max;
      opt.pitch_max_deg = pitch_max;
      opt.polish_candidates = 0;
      const auto r = GridSearch::Run(sim.system, length, opt);
      const long long total = std::llround(4.0 * io::kPi / (r.spacing_rad * r.spacing_rad));
      const double z_min = std::sin(opt.pitch_min_deg * io::kDegToRad);
      const double z_max = std::sin(opt.pitch_max_deg * io::kDegToRad);
      const WrappedPhaseCost cost(sim.system);
      std::vector<long long> index;
      std::vector<Eigen::Vector3d> dir;
      std::vector<double> c;
      for (long long i = 0; i < total; ++i) {
        const double z = 1.0 - (2.0 * i + 1.0) / total;
        if (z < z_min || z > z_max) continue;
        double az, el;
        GridSearch::LatticePoint(i, total, &az, &el);
        index.push_back(i);
        dir.push_back(WrappedPhaseCost::Direction(az, el));
        c.push_back(cost(length * dir.back()));
      }
      ASSERT_EQ(static_cast<int>(c.size()), r.num_points);
      const long long n = static_cast<long long>(c.size());
      int minima = 0;
      long long best = -1;
      for (long long k = 0; k < n; ++k) {
        bool minimum = true;
        for (long long a = 1, b = 2; a < total && minimum; std::swap(a, b), b += a) {
          if (2.0 * a / total > 1.5 * r.spacing_rad) break;
          for (long long j : {k - a, k + a})
            if (j >= 0 && j < n && c[j] < c[k] && (dir[j] - dir[k]).norm() <= 1.5 * r.spacing_rad)
              minimum = false;
        }
        if (!minimum) continue;
        ++minima;
        if (best < 0 || c[k] < c[best]) best = k;
      }
      EXPECT_EQ(r.num_local_minima, minima) << "pitch " << pitch_max << " length " << length;
      ASSERT_FALSE(r.seeds.empty());
      EXPECT_NEAR(r.seeds[0].cost, c[best], 1e-6 * (1.0 + c[best]));
      EXPECT_LT(AngleBetween(SeedDirection(r.seeds[0]), dir[best]), 1e-9);
    }
  }
}

// Long baselines: the code region leaves out most of the band, and inside it
// the search finds what the full search finds there: the same best and no
// worse a second best (the full search's best two seeds of those inside the
// region, with a margin for minima whose basin straddles its edge).
TEST(GridSearchTest, CodeRegionFindsTheFullSearchsMinimaInsideIt) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> heading(0, 360), pitch(-20, 20);
  for (const double length : {5.0, 10.0}) {
    for (int t = 0; t < 4; ++t) {
      const auto sky = DdSimulator::RandomSky(10 + 2 * t, 10.0, rng);
      const Eigen::Vector3d b = DdSimulator::Baseline(length, heading(rng), pitch(rng));
      const auto sim = DdSimulator::Simulate(sky, b, DdSimulator::Options{}, rng);
      GridSearch::Options full_opt;
      full_opt.code_region_sigmas = 0.0;
      const auto full = GridSearch::Run(sim.system, length, full_opt);
      const auto fast = GridSearch::Run(sim.system, length, GridSearch::Options{});
      ASSERT_FALSE(full.code_region_used);
      ASSERT_TRUE(fast.code_region_used) << length;
      EXPECT_EQ(fast.num_band_points, full.num_points);
      EXPECT_LT(fast.num_points, full.num_points / (length > 6.0 ? 8 : 2)) << length;
      ASSERT_GE(fast.seeds.size(), 2u);
      // The region of GridSearch (6 sigma, variance factor >= 1), shrunk to 5.
      const CodeBaseline::Result code = CodeBaseline::Compute(sim.system);
      ASSERT_TRUE(code.ok);
      const double scale = 25.0 * std::max(1.0, code.ssr / (code.num_rows - 3));
      auto inside = [&](const SearchSeed& s) {
        const Eigen::Vector3d d = length * SeedDirection(s) - code.b_enu_m;
        return d.dot(code.information_per_m2 * d) <= scale;
      };
      std::vector<double> full_inside;
      for (const auto& s : full.seeds)
        if (inside(s)) full_inside.push_back(s.cost);
      ASSERT_FALSE(full_inside.empty()) << "the truth's basin is inside";
      EXPECT_LE(fast.seeds[0].cost, full_inside[0] + 1e-9) << length << " " << t;
      if (full_inside.size() > 1) {
        EXPECT_LE(fast.seeds[1].cost, full_inside[1] + 1e-9);
      }
      const WrappedPhaseCost cost(sim.system);
      EXPECT_EQ(cost.NearestIntegers(length * SeedDirection(fast.seeds[0])), sim.true_integers)
          << length << " " << t;
    }
  }
}

// Short baselines: the code's sigma covers the whole band, the region is not
// taken and the search is the plain one; without code rows there is no region.
TEST(GridSearchTest, CodeRegionIsNotUsedWhereItCannotHelp) {
  std::mt19937 rng(33);
  const auto sky = DdSimulator::RandomSky(12, 10.0, rng);
  for (const double length : {0.2, 1.0, 2.0}) {
    auto sim = DdSimulator::Simulate(sky, DdSimulator::Baseline(length, 300, -4),
                                     DdSimulator::Options{}, rng);
    GridSearch::Options off;
    off.code_region_sigmas = 0.0;
    const auto a = GridSearch::Run(sim.system, length, GridSearch::Options{});
    const auto b = GridSearch::Run(sim.system, length, off);
    EXPECT_FALSE(a.code_region_used) << length;
    EXPECT_EQ(a.num_points, b.num_points);
    ASSERT_EQ(a.seeds.size(), b.seeds.size());
    for (std::size_t k = 0; k < a.seeds.size(); ++k) EXPECT_EQ(a.seeds[k].cost, b.seeds[k].cost);
  }
  auto sim =
      DdSimulator::Simulate(sky, DdSimulator::Baseline(10.0, 300, -4), DdSimulator::Options{}, rng);
  sim.system.code_covariance_m2.resize(0, 0);
  const auto no_code = GridSearch::Run(sim.system, 10.0, GridSearch::Options{});
  EXPECT_FALSE(no_code.code_region_used);
  EXPECT_EQ(no_code.num_points, no_code.num_band_points);
  GridSearch::Options bad;
  bad.code_region_sigmas = -1.0;
  EXPECT_FALSE(bad.IsValid(nullptr));
}

// GLONASS FDMA rows (one wavelength per channel, the reference's noise scaled
// by lambda_ref / lambda_k in every row): the grouped O(n) cost equals the
// whitened one, and the true basin is found as for CDMA.
TEST(GridSearchTest, GlonassFdmaRowsSearchLikeAnyOther) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> heading(0, 360), pitch(-20, 20);
  DdSimulator::Options sim_opt;
  sim_opt.carriers = {SimCarrier{io::Signal{'1', 'C'}, 0.0}, SimCarrier{io::Signal{'2', 'C'}, 0.0}};
  GridSearch::Options unpolished;
  unpolished.polish_candidates = 0;
  int best_is_true = 0;
  const int trials = 40;
  for (int t = 0; t < trials; ++t) {
    auto sky = DdSimulator::RandomSky(9, 10.0, rng);
    for (std::size_t i = 0; i < sky.size(); ++i) {
      sky[i].sat.system = io::GnssSystem::kGlonass;
      sky[i].glonass_k = static_cast<int>((5 * i) % 14) - 7;
    }
    const Eigen::Vector3d b = DdSimulator::Baseline(1.0, heading(rng), pitch(rng));
    const auto sim = DdSimulator::Simulate(sky, b, sim_opt, rng);
    ASSERT_EQ(sim.system.NumRows(), 16);
    const WrappedPhaseCost cost(sim.system);
    const auto raw = GridSearch::Run(sim.system, 1.0, unpolished);
    ASSERT_FALSE(raw.seeds.empty());
    for (const auto& seed : raw.seeds)
      EXPECT_NEAR(seed.cost, cost(SeedDirection(seed)), 1e-9 * (1.0 + seed.cost));
    const auto r = GridSearch::Run(sim.system, 1.0, GridSearch::Options{});
    ASSERT_FALSE(r.seeds.empty());
    bool found = false;
    for (const auto& seed : r.seeds)
      found = found || cost.NearestIntegers(SeedDirection(seed)) == sim.true_integers;
    EXPECT_TRUE(found) << "trial " << t;
    best_is_true += cost.NearestIntegers(SeedDirection(r.seeds[0])) == sim.true_integers;
  }
  EXPECT_GE(best_is_true, 0.94 * trials);
}

}  // namespace
}  // namespace dualheading::solver
