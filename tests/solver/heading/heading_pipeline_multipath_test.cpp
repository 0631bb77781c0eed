// HeadingPipeline in continuous mode on short fixed-seed simulations (issue
// 14, "multipath-robust tracking" and "honest sigma"): G+E above 30 deg with
// time-correlated (Gauss-Markov) phase multipath of 3-4 mm on 0.32-0.5 m
// baselines keeps >= 99% fixed with no wrong fix, and the reported sigma
// covers the error (2 sigma: 0.90-0.98 of the epochs) from a quiet 1 mm
// receiver to 4 mm multipath, all under the default 3 mm phase model (the
// user does not know the multipath).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "dualheading/io/angles.h"
#include "dualheading/io/rinex/rinex_nav_reader.h"
#include "dualheading/solver/heading/heading_pipeline.h"
#include "dualheading/solver/sim/gnss_simulator.h"
#include "test_paths.h"

namespace dualheading::solver {
namespace {

const io::NavData& MultiNav() {
  static const io::NavData nav =
      io::ReadRinexNav(test::DataPath("real/septentrio_static_1m/base.nav"));
  return nav;
}

struct Case {
  std::string name;
  double length_m;
  double white_sigma_m;
  double multipath_sigma_m;
  double multipath_tau_s;
  bool turntable;
  std::uint64_t seed;
};

// The benchmark's scenarios (benchmarks/accuracy.py, *_ge_mask30_*_dflt).
Scenario MultipathScenario(const Case& c) {
  Scenario s;
  s.lat_deg = 35.1347;
  s.lon_deg = 136.9776;
  s.height_m = 105.0;
  s.start = io::GnssTime::FromCalendar({2024, 6, 24, 8, 30, 0.0});
  s.baseline_length_m = c.length_m;
  s.motion.heading_deg = 37.0;
  if (c.turntable) {
    s.motion.kind = io::ScenarioMotion::Kind::kTurntable;
    s.motion.rate_dps = 6.0;
  }
  s.duration_s = 600.0;
  s.elevation_mask_deg = 30.0;
  s.noise.phase_sigma_m = c.white_sigma_m;
  s.noise.multipath_phase_sigma_m = c.multipath_sigma_m;
  s.noise.multipath_code_sigma_m = c.multipath_sigma_m > 0.0 ? 0.5 : 0.0;
  s.noise.multipath_correlation_s = c.multipath_tau_s;
  using io::GnssSystem;
  using io::Signal;
  s.signals = {{GnssSystem::kGps, {Signal{'1', 'C'}, Signal{'2', 'W'}, Signal{'5', 'Q'}}},
               {GnssSystem::kGalileo, {Signal{'1', 'C'}, Signal{'5', 'Q'}, Signal{'7', 'Q'}}}};
  s.seed = c.seed;
  return s;
}

struct Score {
  int epochs = 0, fixed = 0, wrong = 0, covered = 0;
  double sq_err = 0.0, sum_sigma = 0.0;
  double Availability() const { return static_cast<double>(fixed) / epochs; }
  double Coverage() const { return static_cast<double>(covered) / (fixed - wrong); }
  double Rmse() const { return std::sqrt(sq_err / (fixed - wrong)); }
  double MeanSigma() const { return sum_sigma / (fixed - wrong); }
};

Score RunCase(const Case& c) {
  const Scenario s = MultipathScenario(c);
  const GnssSimulator sim(MultiNav());
  const GnssSimulator::Result sr = sim.Run(s);
  EXPECT_TRUE(sr.ok) << sr.message;
  HeadingPipeline::Options po;  // continuous, default 3 mm phase model
  po.heading.baseline_length_m = c.length_m;
  po.dd.elevation_mask_deg = 30.0;
  po.dd.systems = {io::GnssSystem::kGps, io::GnssSystem::kGalileo};
  HeadingPipeline pipeline(po, sim.ephemeris());
  std::map<double, const io::ObsEpoch*> rover;
  for (const auto& e : sr.rover) rover[e.time.Tow()] = &e;
  std::map<double, const SimTruthEpoch*> truth;
  for (const auto& t : sr.truth) truth[t.time.Tow()] = &t;
  Score score;
  for (const io::ObsEpoch& b : sr.base) {
    const auto it = rover.find(b.time.Tow());
    const auto r = pipeline.Process(b, it == rover.end() ? nullptr : it->second);
    ++score.epochs;
    if (r.fix.status != FixStatus::kFixed) continue;
    ++score.fixed;
    const double err = io::AngleDiff_deg(r.fix.heading_deg, truth.at(b.time.Tow())->heading_deg);
    const double sigma = r.fix.sigma_heading_deg();
    // The benchmark's definition of a wrong fix.
    if (std::abs(err) > std::max(3.0, 5.0 * sigma)) {
      ++score.wrong;
      continue;
    }
    score.sq_err += err * err;
    score.sum_sigma += sigma;
    score.covered += std::abs(err) <= 2.0 * sigma;
  }
  std::printf("%s: %d/%d fixed, %d wrong, RMSE %.3f deg, mean sigma %.3f deg, 2 sigma %.3f\n",
              c.name.c_str(), score.fixed, score.epochs, score.wrong, score.Rmse(),
              score.MeanSigma(), score.Coverage());
  return score;
}

class MultipathTest : public ::testing::TestWithParam<Case> {};

TEST_P(MultipathTest, KeepsTheFixWithAnHonestSigma) {
  const Score s = RunCase(GetParam());
  EXPECT_GE(s.Availability(), 0.99);
  EXPECT_EQ(s.wrong, 0);
  // 600 epochs of errors correlated over 20-40 s are ~10 independent
  // samples: the 2 sigma share of one run scatters by a few percent around
  // the 0.90-0.98 the benchmark asks for.
  EXPECT_GE(s.Coverage(), 0.88);
  EXPECT_LE(s.Coverage(), 0.99);
}

INSTANTIATE_TEST_SUITE_P(
    CorrelatedMultipath, MultipathTest,
    ::testing::Values(Case{"static_L0.32_gm4mm_tau40", 0.32, 0.001, 0.004, 40.0, false, 23},
                      Case{"static_L0.5_gm3mm_tau20", 0.5, 0.001, 0.003, 20.0, false, 24},
                      Case{"turntable_L0.5_gm4mm_tau30", 0.5, 0.001, 0.004, 30.0, true, 25},
                      Case{"quiet_1mm_white_L0.5", 0.5, 0.001, 0.0, 20.0, false, 26}),
    [](const auto& info) {
      std::string n = info.param.name;
      for (char& ch : n)
        if (ch == '.') ch = '_';
      return n;
    });

}  // namespace
}  // namespace dualheading::solver
