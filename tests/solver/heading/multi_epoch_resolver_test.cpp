// MultiEpochResolver on simulated weak-geometry sequences (5 GPS satellites,
// a turning 0.32 m baseline): the single-epoch search cannot fix most epochs,
// the accumulated window does, with the right integers; slips restart it, the
// window stays bounded, a wrong integer set is never accepted; and through
// HeadingPipeline (continuous mode) on GnssSimulator runs of the accuracy
// benchmark's weak-geometry rows: first fix, availability, no wrong fix.
#include "dualheading/solver/heading/multi_epoch_resolver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "dualheading/io/angles.h"
#include "dualheading/io/constants.h"
#include "dualheading/io/rinex/rinex_nav_reader.h"
#include "dualheading/solver/heading/heading_pipeline.h"
#include "dualheading/solver/heading/heading_solver.h"
#include "dualheading/solver/heading/sphere_fit.h"
#include "dualheading/solver/sim/dd_simulation.h"
#include "dualheading/solver/sim/gnss_simulator.h"
#include "test_paths.h"

namespace dualheading::solver {
namespace {

struct Epoch {
  DdSystem system;
  Eigen::VectorXd truth;  // DD integers per row
  double heading_deg = 0.0;
};

// 5 GPS satellites drifting slowly (0.01 deg/s), the pair turning at
// rate_dps; the integers stay those of the first epoch.
std::vector<Epoch> Sequence(int epochs, double length_m, double rate_dps, unsigned seed) {
  std::mt19937 rng(seed);
  const double az0[] = {20, 110, 200, 260, 330}, el0[] = {75, 40, 32, 55, 35};
  DdSimulator::Options opt;
  std::vector<Epoch> out;
  Eigen::VectorXd integers;
  for (int k = 0; k < epochs; ++k) {
    std::vector<SimSatellite> sky;
    for (int s = 0; s < 5; ++s)
      sky.push_back({io::SatId{io::GnssSystem::kGps, s + 1}, (az0[s] + 0.01 * k) * io::kDegToRad,
                     (el0[s] - 0.005 * k) * io::kDegToRad});
    Epoch e;
    e.heading_deg = io::Wrap360_deg(30.0 + rate_dps * k);
    const auto sim =
        DdSimulator::Simulate(sky, DdSimulator::Baseline(length_m, e.heading_deg, 0.0), opt, rng);
    if (k == 0) integers = sim.true_integers;
    e.system = sim.system;
    e.system.time = io::GnssTime::FromWeekTow(2300, 100000.0 + k);
    for (int i = 0; i < e.system.NumRows(); ++i)
      e.system.rows[i].dd_cycles += integers(i) - sim.true_integers(i);
    e.truth = integers;
    out.push_back(std::move(e));
  }
  return out;
}

HeadingSolver::Options SolverOptions(double length_m) {
  HeadingSolver::Options o;
  o.baseline_length_m = length_m;
  return o;
}

MultiEpochResolver::Options ResolverOptions(double length_m) {
  MultiEpochResolver::Options o;
  o.heading = SolverOptions(length_m);
  return o;
}

// What HeadingPipeline passes: the epoch's candidates and second best SSR.
MultiEpochResolver::Result AddEpoch(MultiEpochResolver* resolver, const HeadingSolver& solver,
                                    const DdSystem& system, bool* single_fixed = nullptr) {
  HeadingSolver::Summary s;
  const HeadingFix single = solver.Solve(system, &s);
  if (single_fixed) *single_fixed = single.status == FixStatus::kFixed;
  std::vector<Eigen::VectorXd> candidates;
  for (const auto& c : s.candidates) candidates.push_back(c.integers);
  return resolver->Add(system, candidates, s.validation.ssr_second);
}

TEST(SphereFitTest, MatchesABruteForceMinimumOnTheSphere) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix<double, 5, 3> h;
    for (int i = 0; i < 15; ++i) h(i / 3, i % 3) = 5.0 * g(rng);
    Eigen::Matrix<double, 5, 1> y;
    for (int i = 0; i < 5; ++i) y(i) = 3.0 * g(rng);
    const Eigen::Matrix3d a = h.transpose() * h;
    const Eigen::Vector3d gv = h.transpose() * y;
    const SphereFit fit = SphereFit::Minimize(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(a), gv,
                                              y.squaredNorm(), 0.5);
    ASSERT_TRUE(fit.ok);
    EXPECT_NEAR(fit.b.norm(), 0.5, 1e-9);
    EXPECT_NEAR(fit.ssr, (y - h * fit.b).squaredNorm(), 1e-6);
    double brute = 1e300;
    for (int i = 0; i < 400; ++i)
      for (int j = 0; j < 200; ++j) {
        const double az = 2.0 * io::kPi * i / 400, el = io::kPi * (j + 0.5) / 200 - io::kPi / 2;
        const Eigen::Vector3d b = 0.5 * Eigen::Vector3d(std::cos(el) * std::sin(az),
                                                        std::cos(el) * std::cos(az), std::sin(el));
        brute = std::min(brute, (y - h * b).squaredNorm());
      }
    EXPECT_LE(fit.ssr, brute + 1e-9);
    EXPECT_GE(fit.ssr, brute - 0.05 * (1.0 + brute));  // the grid is ~0.5 deg
  }
}

// Over seeds: the single epoch fixes few epochs; the window fixes within
// 10 epochs and always with the true integers.
TEST(MultiEpochResolverTest, TurningFiveSatellitePairFixesWithinTenEpochsWithTrueIntegers) {
  constexpr double kLength = 0.32;
  const HeadingSolver solver(SolverOptions(kLength));
  int runs_fixed = 0, single_fixed = 0, single_epochs = 0;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const std::vector<Epoch> seq = Sequence(12, kLength, 6.0, seed);
    MultiEpochResolver resolver(ResolverOptions(kLength));
    for (std::size_t k = 0; k < seq.size(); ++k) {
      bool alone = false;
      const auto r = AddEpoch(&resolver, solver, seq[k].system, &alone);
      single_fixed += alone;
      ++single_epochs;
      EXPECT_LE(r.epochs, static_cast<int>(k) + 1);
      if (!r.fixed) continue;
      // Every fix has the true integers and a heading within 5 sigma.
      EXPECT_EQ(r.fix.ambiguities, seq[k].truth) << "seed " << seed << " epoch " << k;
      EXPECT_LT(std::abs(io::AngleDiff_deg(r.fix.heading_deg, seq[k].heading_deg)),
                5.0 * r.fix.sigma_heading_deg());
      EXPECT_GE(r.epochs, 2);
      EXPECT_GE(r.ratio, 2.0);
      EXPECT_LE(r.ssr_best, r.chi2_threshold);
      ++runs_fixed;
      break;
    }
  }
  std::printf("single epoch fixed %d/%d; window fixed %d/8 runs within 12 epochs\n", single_fixed,
              single_epochs, runs_fixed);
  EXPECT_GE(runs_fixed, 7);
}

TEST(MultiEpochResolverTest, SlipRestartsTheWindowAndItStaysBounded) {
  constexpr double kLength = 0.32;
  const HeadingSolver solver(SolverOptions(kLength));
  std::vector<Epoch> seq = Sequence(8, kLength, 6.0, 21);
  MultiEpochResolver::Options o = ResolverOptions(kLength);
  o.max_epochs = 3;
  o.max_candidates = 1000;
  // Ratio out of reach: the window keeps accumulating.
  o.heading.ratio_threshold = 1e6;
  MultiEpochResolver resolver(o);
  for (int k = 0; k < 5; ++k) {
    const auto r = AddEpoch(&resolver, solver, seq[k].system);
    EXPECT_FALSE(r.fixed);
    EXPECT_EQ(r.epochs, std::min(k + 1, 3));
  }
  seq[5].system.rows[1].slip = true;
  const auto r = AddEpoch(&resolver, solver, seq[5].system);
  EXPECT_EQ(r.epochs, 1);
  EXPECT_NE(r.restart.find("LLI slip"), std::string::npos) << r.restart;
  // An unflagged jump of one integer: the Doppler check sees it.
  for (auto& e : seq)
    for (auto& row : e.system.rows) row.dd_doppler_hz = 0.0;
  MultiEpochResolver fresh(o);
  AddEpoch(&fresh, solver, seq[6].system);
  DdSystem jumped = seq[7].system;
  for (auto& row : jumped.rows)
    row.dd_cycles = seq[6].system.rows[&row - &jumped.rows[0]].dd_cycles;
  jumped.rows[2].dd_cycles += 1.0;
  const auto rj = AddEpoch(&fresh, solver, jumped);
  EXPECT_NE(rj.restart.find("Doppler"), std::string::npos) << rj.restart;
}

// Integers that change unseen (no flag, no Doppler): the window must not
// accept either set; the accumulated chi^2 of the old integers fails and
// restarts it.
TEST(MultiEpochResolverTest, UnseenIntegerChangeIsNeverFixedWrongly) {
  constexpr double kLength = 0.32;
  const HeadingSolver solver(SolverOptions(kLength));
  for (unsigned seed = 30; seed < 34; ++seed) {
    std::vector<Epoch> seq = Sequence(16, kLength, 6.0, seed);
    for (std::size_t k = 4; k < seq.size(); ++k) {
      seq[k].system.rows[0].dd_cycles += 1.0;
      seq[k].truth(0) += 1.0;
    }
    MultiEpochResolver::Options o = ResolverOptions(kLength);
    MultiEpochResolver resolver(o);
    for (std::size_t k = 0; k < seq.size(); ++k) {
      const auto r = AddEpoch(&resolver, solver, seq[k].system);
      if (r.fixed) {
        EXPECT_EQ(r.fix.ambiguities, seq[k].truth) << "seed " << seed << " epoch " << k;
        resolver.Reset();
      }
    }
  }
}

TEST(MultiEpochResolverTest, OptionsAreChecked) {
  MultiEpochResolver::Options o = ResolverOptions(0.5);
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.max_epochs = 1;
  EXPECT_FALSE(o.IsValid(&why));
  o = ResolverOptions(0.5);
  o.min_epochs = 1;
  EXPECT_FALSE(o.IsValid(&why));
  o = ResolverOptions(0.5);
  o.max_candidates = 1;
  EXPECT_FALSE(o.IsValid(&why));
  o = ResolverOptions(0.5);
  o.max_gap_s = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = ResolverOptions(0.0);
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("heading"), std::string::npos);
}

// The accuracy benchmark's GPS sky (benchmarks/accuracy.py "gps"), GPS L1 only.
io::Scenario GpsL1Scenario(double length_m, double mask_deg, bool turning, std::uint64_t seed,
                           double duration_s) {
  io::Scenario s;
  s.lat_deg = 48.1;
  s.lon_deg = 11.6;
  s.height_m = 520.0;
  s.start = io::GnssTime::FromCalendar({2012, 10, 31, 2, 0, 0.0});
  s.signals = {{io::GnssSystem::kGps, {io::Signal{'1', 'C'}}}};
  s.baseline_length_m = length_m;
  s.elevation_mask_deg = mask_deg;
  s.motion.kind =
      turning ? io::ScenarioMotion::Kind::kTurntable : io::ScenarioMotion::Kind::kStatic;
  s.motion.heading_deg = turning ? 0.0 : 37.0;
  s.motion.rate_dps = turning ? 6.0 : 0.0;
  s.duration_s = duration_s;
  s.seed = seed;
  return s;
}

struct PipelineScore {
  int epochs = 0, fixed = 0, wrong = 0, multi_epoch_fixes = 0;
  double first_fix_s = -1.0;
};

PipelineScore RunPipeline(const io::Scenario& s, bool multi_epoch,
                          SearchMethod search = SearchMethod::kGrid) {
  static const io::NavData nav = io::ReadRinexNav(test::DataPath("nav/brdc3050.12n"));
  const GnssSimulator sim(nav);
  const GnssSimulator::Result sr = sim.Run(s);
  EXPECT_TRUE(sr.ok) << sr.message;
  HeadingPipeline::Options o;
  o.mode = HeadingMode::kContinuous;
  o.dd.systems = {io::GnssSystem::kGps};
  o.spp.systems = o.dd.systems;
  o.dd.elevation_mask_deg = s.elevation_mask_deg;
  o.heading.baseline_length_m = s.baseline_length_m;
  o.multi_epoch.enabled = multi_epoch;
  o.heading.search = search;
  HeadingPipeline pipeline(o, sim.ephemeris());
  PipelineScore score;
  const double t0 = sr.base.front().time.Tow();
  for (std::size_t k = 0; k < sr.base.size() && k < sr.rover.size(); ++k) {
    const auto r = pipeline.Process(sr.base[k], &sr.rover[k]);
    ++score.epochs;
    if (r.fix.status != FixStatus::kFixed) continue;
    ++score.fixed;
    if (r.multi_epoch && r.multi_epoch->fixed) ++score.multi_epoch_fixes;
    if (score.first_fix_s < 0.0) score.first_fix_s = sr.base[k].time.Tow() - t0;
    const double err = io::AngleDiff_deg(r.fix.heading_deg, sr.truth[k].heading_deg);
    // accuracy.py's "wrong": beyond max(3 deg, 5 CRB) (5 satellites at 0.32 m: CRB ~1.3 deg).
    if (std::abs(err) > std::max(3.0, 5.0 * sr.truth[k].crb_heading_deg)) ++score.wrong;
  }
  std::printf("%s: %d/%d fixed (%d by the window), %d wrong, first fix %.0f s\n",
              multi_epoch ? "multi-epoch" : "tracker alone", score.fixed, score.epochs,
              score.multi_epoch_fixes, score.wrong, score.first_fix_s);
  return score;
}

// accuracy.py turntable_gps_l1_mask30_L0.32: 5 satellites, 0.32 m, 6 deg/s.
TEST(MultiEpochPipelineTest, FiveSatelliteTurntableFirstFixWithinTenSeconds) {
  const io::Scenario s = GpsL1Scenario(0.32, 30.0, true, 23, 40.0);
  const PipelineScore with = RunPipeline(s, true);
  EXPECT_EQ(with.wrong, 0);
  EXPECT_GE(with.first_fix_s, 0.0);
  EXPECT_LE(with.first_fix_s, 10.0);
  EXPECT_GE(with.fixed, with.epochs - 11);
}

// accuracy.py static_gps_l1_L0.5: 6 satellites, 0.5 m, static.
TEST(MultiEpochPipelineTest, SixSatelliteStaticFixesAlmostEveryEpoch) {
  const io::Scenario s = GpsL1Scenario(0.5, 10.0, false, 14, 60.0);
  const PipelineScore without = RunPipeline(s, false);
  const PipelineScore with = RunPipeline(s, true);
  EXPECT_EQ(with.wrong, 0);
  EXPECT_EQ(without.wrong, 0);
  EXPECT_GE(with.fixed, 0.9 * with.epochs);
  EXPECT_GT(with.fixed, without.fixed);
  EXPECT_GE(with.multi_epoch_fixes, 1);
}

// The same data with --search lambda and the tracker alone: LAMBDA's best
// validated against its own second best (float metric) fixed epochs 2-8
// wrong (138 deg off, ratio +inf: both refined into one sphere candidate);
// against the grid's candidates too it does not.
TEST(MultiEpochPipelineTest, LambdaSearchIsValidatedAgainstTheSpheresRunnerUp) {
  const io::Scenario s = GpsL1Scenario(0.5, 10.0, false, 14, 20.0);
  EXPECT_EQ(RunPipeline(s, false, SearchMethod::kLambda).wrong, 0);
  EXPECT_EQ(RunPipeline(s, true, SearchMethod::kLambda).wrong, 0);
}

}  // namespace
}  // namespace dualheading::solver
