// DirectSearch (NLopt DIRECT-L + BOBYQA polish) on simulated DD epochs: the
// true heading is among the seeds, and the budget rules hold.
#include "dualheading/solver/heading/direct_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "dualheading/io/angles.h"
#include "dualheading/io/constants.h"
#include "dualheading/solver/dd/wrapped_phase_cost.h"
#include "dualheading/solver/sim/dd_simulation.h"

namespace dualheading::solver {
namespace {

struct Case {
  DdSimulator::Result sim;
  double heading_deg;
  double pitch_deg;
};

Case MakeCase(double length_m, double heading_deg, double pitch_deg, std::mt19937& rng) {
  DdSimulator::Options o;  // GPS L1, 3 mm phase
  const auto sky = DdSimulator::RandomSky(10, 10.0, rng);
  return {
      DdSimulator::Simulate(sky, DdSimulator::Baseline(length_m, heading_deg, pitch_deg), o, rng),
      heading_deg, pitch_deg};
}

TEST(DirectSearch, FindsTrueHeadingOnCleanCases) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> heading(0.0, 360.0), pitch(-10.0, 10.0);
  for (double length_m : {0.5, 1.0, 2.0}) {
    const int epochs = 8;
    int best_hit = 0, any_hit = 0;
    long long evaluations = 0;
    double time_s = 0.0, max_time_s = 0.0;
    for (int e = 0; e < epochs; ++e) {
      const Case c = MakeCase(length_m, heading(rng), pitch(rng), rng);
      const DirectSearch::Result r =
          DirectSearch::Run(c.sim.system, length_m, DirectSearch::Options{});
      ASSERT_FALSE(r.seeds.empty()) << r.message;
      EXPECT_LE(r.evaluations, DirectSearch::Options{}.max_evaluations);
      evaluations += r.evaluations;
      time_s += r.elapsed_s;
      max_time_s = std::max(max_time_s, r.elapsed_s);
      auto hit = [&](const SearchSeed& s) {
        return std::abs(io::AngleDiff_deg(s.azimuth_rad * io::kRadToDeg, c.heading_deg)) < 3.0 &&
               std::abs(s.elevation_rad * io::kRadToDeg - c.pitch_deg) < 3.0;
      };
      best_hit += hit(r.seeds.front());
      bool any = false;
      for (const auto& s : r.seeds) any = any || hit(s);
      any_hit += any;
      // Seeds come best first and their cost is the cost at the seed.
      for (std::size_t i = 1; i < r.seeds.size(); ++i) {
        EXPECT_LE(r.seeds[i - 1].cost, r.seeds[i].cost);
      }
    }
    std::printf(
        "L = %.1f m: best seed within 3 deg in %d/%d, any seed in %d/%d, mean %lld "
        "evaluations, mean %.1f ms, max %.1f ms\n",
        length_m, best_hit, epochs, any_hit, epochs, evaluations / epochs, 1e3 * time_s / epochs,
        1e3 * max_time_s);
    EXPECT_EQ(any_hit, epochs) << "L = " << length_m;
    EXPECT_GE(best_hit, epochs - 1) << "L = " << length_m;
  }
}

TEST(DirectSearch, HeadingAcrossTheAzimuthWrap) {
  std::mt19937 rng(22);
  for (double heading_deg : {0.2, 359.6}) {
    const Case c = MakeCase(1.0, heading_deg, 2.0, rng);
    const DirectSearch::Result r = DirectSearch::Run(c.sim.system, 1.0, DirectSearch::Options{});
    ASSERT_FALSE(r.seeds.empty()) << r.message;
    const SearchSeed& best = r.seeds.front();
    EXPECT_GE(best.azimuth_rad, 0.0);
    EXPECT_LT(best.azimuth_rad, 2.0 * io::kPi);
    EXPECT_LT(std::abs(io::AngleDiff_deg(best.azimuth_rad * io::kRadToDeg, heading_deg)), 3.0);
  }
}

TEST(DirectSearch, SeedsAreDistinctAndInsideThePitchBand) {
  std::mt19937 rng(23);
  const Case c = MakeCase(1.0, 77.0, 5.0, rng);
  DirectSearch::Options o;
  o.pitch_min_deg = -15.0;
  o.pitch_max_deg = 15.0;
  o.max_seeds = 6;
  const DirectSearch::Result r = DirectSearch::Run(c.sim.system, 1.0, o);
  ASSERT_EQ(static_cast<int>(r.seeds.size()), 6) << r.message;
  const WrappedPhaseCost cost(c.sim.system);
  for (std::size_t i = 0; i < r.seeds.size(); ++i) {
    const auto& s = r.seeds[i];
    EXPECT_GE(s.elevation_rad, -15.0 * io::kDegToRad - 1e-12);
    EXPECT_LE(s.elevation_rad, 15.0 * io::kDegToRad + 1e-12);
    EXPECT_NEAR(s.cost, cost(WrappedPhaseCost::Direction(s.azimuth_rad, s.elevation_rad)), 1e-9);
    for (std::size_t j = 0; j < i; ++j) {
      const double sep = std::acos(std::clamp(
          WrappedPhaseCost::Direction(s.azimuth_rad, s.elevation_rad)
              .dot(WrappedPhaseCost::Direction(r.seeds[j].azimuth_rad, r.seeds[j].elevation_rad)),
          -1.0, 1.0));
      EXPECT_GT(sep, 1e-3);
    }
  }
}

TEST(DirectSearch, RespectsBudgets) {
  std::mt19937 rng(24);
  const Case c = MakeCase(2.0, 200.0, 0.0, rng);
  DirectSearch::Options o;
  o.max_evaluations = 500;
  o.polish_evaluations = 0;
  DirectSearch::Result r = DirectSearch::Run(c.sim.system, 2.0, o);
  EXPECT_LE(r.evaluations, 500);
  EXPECT_FALSE(r.seeds.empty());
  o.max_evaluations = 1'000'000;
  o.max_time_s = 0.02;
  r = DirectSearch::Run(c.sim.system, 2.0, o);
  EXPECT_LT(r.elapsed_s, 0.5);
  EXPECT_FALSE(r.seeds.empty()) << r.message;
}

TEST(DirectSearch, ReportsBadInput) {
  std::mt19937 rng(25);
  const Case c = MakeCase(1.0, 10.0, 0.0, rng);
  EXPECT_TRUE(DirectSearch::Run(c.sim.system, 0.0, DirectSearch::Options{}).seeds.empty());
  DirectSearch::Options o;
  o.pitch_min_deg = 10.0;
  o.pitch_max_deg = -10.0;
  const DirectSearch::Result r = DirectSearch::Run(c.sim.system, 1.0, o);
  EXPECT_TRUE(r.seeds.empty());
  EXPECT_NE(r.message.find("pitch"), std::string::npos);
  EXPECT_TRUE(DirectSearch::Run(DdSystem{}, 1.0, DirectSearch::Options{}).seeds.empty());
}

}  // namespace
}  // namespace dualheading::solver
