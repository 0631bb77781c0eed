// Statistical tests of the whole constrained heading solver on synthetic
// epochs: fix rate, no wrong fixes, accuracy at the Cramer-Rao bound, honest
// sigma, weak geometry, baselines, mounting offset, search back-ends.
#include "dualheading/solver/heading/heading_solver.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dualheading/io/angles.h"
#include "dualheading/io/constants.h"
#include "dualheading/solver/sim/dd_simulation.h"

namespace dualheading::solver {
namespace {

struct Stats {
  int epochs = 0, fixed = 0, wrong_fixed = 0, within_2sigma = 0;
  double sum_err2 = 0, sum_crb2 = 0;
};

Stats RunEpochs(double length_m, int min_sats, int max_sats, int epochs, unsigned seed,
                HeadingSolver::Options opt = {}) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> heading(0, 360), pitch(-20, 20);
  std::uniform_int_distribution<int> nsat(min_sats, max_sats);
  opt.baseline_length_m = length_m;
  const HeadingSolver solver(opt);
  Stats s;
  for (int e = 0; e < epochs; ++e) {
    const double h = heading(rng), p = pitch(rng);
    const auto sky = DdSimulator::RandomSky(nsat(rng), 10.0, rng);
    const auto sim = DdSimulator::Simulate(sky, DdSimulator::Baseline(length_m, h, p),
                                           DdSimulator::Options{}, rng);
    HeadingSolver::Summary summary;
    const HeadingFix fix = solver.Solve(sim.system, &summary);
    ++s.epochs;
    if (fix.status != FixStatus::kFixed) continue;
    ++s.fixed;
    const double err = io::AngleDiff_deg(fix.heading_deg + opt.mounting_yaw_deg, h);
    // Wrong integers: beyond 3 deg, or beyond 5 Cramer-Rao sigmas on short
    // baselines where 3 deg is within the noise (0.2 m: sigma ~ 1.6 deg).
    if (std::abs(err) > std::max(3.0, 5.0 * fix.crb_heading_deg)) ++s.wrong_fixed;
    if (std::abs(err) < 2.0 * fix.sigma_heading_deg()) ++s.within_2sigma;
    s.sum_err2 += err * err;
    s.sum_crb2 += fix.crb_heading_deg * fix.crb_heading_deg;
    EXPECT_NEAR(fix.length_m, length_m, 1e-9);
    EXPECT_GE(fix.heading_deg, 0.0);
    EXPECT_LT(fix.heading_deg, 360.0);
  }
  return s;
}

TEST(HeadingSolverTest, OneMetreL1FixesAtTheCramerRaoBound) {
  const Stats s = RunEpochs(1.0, 8, 12, 200, 1234);
  // Single-epoch L1 at 1 m: the best candidate itself is wrong in ~2.5 % of
  // such epochs, so 99 % fixed is out of reach; the defaults fix ~88 %.
  EXPECT_GE(s.fixed, 160);
  EXPECT_EQ(s.wrong_fixed, 0);
  const double rmse = std::sqrt(s.sum_err2 / s.fixed);
  const double crb = std::sqrt(s.sum_crb2 / s.fixed);
  EXPECT_LT(rmse, 1.2 * crb) << "rmse " << rmse << " crb " << crb;
  EXPECT_GT(rmse, 0.8 * crb);
  const double frac = static_cast<double>(s.within_2sigma) / s.fixed;
  EXPECT_GT(frac, 0.90);
  EXPECT_LT(frac, 0.99);
}

TEST(HeadingSolverTest, ShortAndLongBaselines) {
  for (double length : {0.2, 2.0}) {
    const Stats s = RunEpochs(length, 8, 12, 60, 99);
    EXPECT_GE(s.fixed, 40) << length;
    EXPECT_EQ(s.wrong_fixed, 0) << length;
  }
}

// 5 and 10 m (ships): the code region keeps the cold search fast and the
// fixes right.
TEST(HeadingSolverTest, FiveAndTenMetreBaselinesFixRight) {
  for (double length : {5.0, 10.0}) {
    const Stats s = RunEpochs(length, 10, 16, 30, 314);
    EXPECT_GE(s.fixed, 24) << length;
    EXPECT_EQ(s.wrong_fixed, 0) << length;
  }
}

TEST(HeadingSolverTest, WeakGeometryGivesFloatOrNoneNotAWrongFix) {
  const Stats s = RunEpochs(1.0, 4, 5, 100, 77);
  EXPECT_EQ(s.wrong_fixed, 0);
  // 3 sats: too few rows -> none.
  std::mt19937 rng(3);
  HeadingSolver::Options opt;
  opt.baseline_length_m = 1.0;
  const auto sim =
      DdSimulator::Simulate(DdSimulator::RandomSky(3, 10, rng), DdSimulator::Baseline(1, 0, 0),
                            DdSimulator::Options{}, rng);
  HeadingSolver::Summary summary;
  const auto fix = HeadingSolver(opt).Solve(sim.system, &summary);
  EXPECT_EQ(fix.status, FixStatus::kNone);
  EXPECT_FALSE(summary.IsSolutionUsable());
  EXPECT_NE(summary.rejection.find("too few"), std::string::npos);
  EXPECT_EQ(fix.reason, FixReason::kTooFewSatellites);
}

// A wrong given length (0.35 m for a true 0.3305 m, the field case): the
// sphere search may still find integers and a heading that pass the ratio and
// chi^2 tests; the free-length test must keep every such fix from `fixed`.
// Receivers as good as the real Septentrio pair (1 mm zenith phase, 14
// satellites): the free length's sigma is ~1 mm, 20 mm are far beyond 5 sigma.
// (With 3 mm and 10 satellites its sigma reaches 4 mm and 0.35 m stays
// within 5 sigma: 37 of 60 epochs fixed, one of them 1.2 deg off.)
TEST(HeadingSolverTest, WrongGivenLengthIsNeverAWrongFix) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> heading(0, 360);
  DdSimulator::Options sim_opt;
  sim_opt.phase_sigma_m = 0.001;
  sim_opt.carriers.push_back({io::Signal{'2', 'W'}, DdSimulator::GpsL2Wavelength_m()});
  for (double given : {0.35, 0.31}) {
    HeadingSolver::Options opt;
    opt.baseline_length_m = given;
    const HeadingSolver solver(opt);
    int fixed = 0, wrong = 0, mismatch = 0;
    for (int e = 0; e < 60; ++e) {
      const double h = heading(rng);
      const auto sim = DdSimulator::Simulate(DdSimulator::RandomSky(14, 10, rng),
                                             DdSimulator::Baseline(0.3305, h, 2.0), sim_opt, rng);
      const auto fix = solver.Solve(sim.system);
      if (fix.status == FixStatus::kFixed) {
        ++fixed;
        EXPECT_EQ(fix.reason, FixReason::kNone);
        wrong += std::abs(io::AngleDiff_deg(fix.heading_deg, h)) >
                 std::max(1.0, 5.0 * fix.sigma_heading_deg());
      } else {
        mismatch += fix.reason == FixReason::kLengthMismatch;
      }
      if (std::isfinite(fix.free_length_m)) {
        EXPECT_NEAR(fix.free_length_m, 0.3305, 5.0 * fix.free_length_sigma_m + 1e-3);
      }
    }
    EXPECT_EQ(wrong, 0) << given;
    EXPECT_GT(mismatch, 30) << given << " (" << fixed << " fixed)";
  }
  // The right length: fixed, the free fit agrees, chi2_ratio within (0, 1].
  HeadingSolver::Options opt;
  opt.baseline_length_m = 0.3305;
  const auto sim = DdSimulator::Simulate(DdSimulator::RandomSky(10, 10, rng),
                                         DdSimulator::Baseline(0.3305, 40.0, 2.0), sim_opt, rng);
  const auto fix = HeadingSolver(opt).Solve(sim.system);
  ASSERT_EQ(fix.status, FixStatus::kFixed);
  EXPECT_NEAR(fix.free_length_m, 0.3305, 5.0 * fix.free_length_sigma_m);
  EXPECT_GT(fix.chi2_ratio, 0.0);
  EXPECT_LE(fix.chi2_ratio, 1.0);
}

TEST(HeadingSolverTest, MountingOffsetIsApplied) {
  std::mt19937 rng(5);
  const auto sim =
      DdSimulator::Simulate(DdSimulator::RandomSky(11, 10, rng),
                            DdSimulator::Baseline(1.0, 10.0, 4.0), DdSimulator::Options{}, rng);
  HeadingSolver::Options opt;
  opt.baseline_length_m = 1.0;
  const auto plain = HeadingSolver(opt).Solve(sim.system);
  opt.mounting_yaw_deg = 25.0;
  opt.mounting_pitch_deg = 2.0;
  HeadingSolver::Summary summary;
  const auto mounted = HeadingSolver(opt).Solve(sim.system, &summary);
  ASSERT_EQ(plain.status, FixStatus::kFixed);
  ASSERT_EQ(mounted.status, FixStatus::kFixed) << summary.FullReport();
  EXPECT_NEAR(io::AngleDiff_deg(mounted.heading_deg, plain.heading_deg), -25.0, 1e-6);
  EXPECT_NEAR(mounted.heading_deg, 345.0, 1.0);  // wrapped to [0, 360)
  EXPECT_NEAR(mounted.pitch_deg, plain.pitch_deg - 2.0, 1e-6);
  EXPECT_LT((mounted.baseline_enu_m - plain.baseline_enu_m).norm(), 1e-9);
  EXPECT_FALSE(summary.BriefReport().empty());
  EXPECT_NE(summary.FullReport().find("candidate 0"), std::string::npos);
}

TEST(HeadingSolverTest, FreeLengthAndOtherSearchBackEnds) {
  for (SearchMethod m : {SearchMethod::kGrid, SearchMethod::kDirect, SearchMethod::kLambda}) {
    HeadingSolver::Options opt;
    opt.search = m;
    if (m == SearchMethod::kGrid) opt.baseline_sigma_m = 0.003;
    std::mt19937 rng(8);
    opt.baseline_length_m = 1.0;
    const HeadingSolver solver(opt);
    int fixed = 0, wrong = 0;
    for (int e = 0; e < 20; ++e) {
      const double h = 18.0 * e;
      const auto sim =
          DdSimulator::Simulate(DdSimulator::RandomSky(12, 10, rng),
                                DdSimulator::Baseline(1.0, h, 5), DdSimulator::Options{}, rng);
      const auto fix = solver.Solve(sim.system);
      if (fix.status != FixStatus::kFixed) continue;
      ++fixed;
      wrong += std::abs(io::AngleDiff_deg(fix.heading_deg, h)) > 3.0;
    }
    EXPECT_EQ(wrong, 0) << ToString(m);
    if (m != SearchMethod::kLambda) {
      EXPECT_GE(fixed, 16) << ToString(m);
    }
  }
}

TEST(HeadingSolverTest, InvalidOptions) {
  HeadingSolver::Options opt;  // no length
  std::string err;
  EXPECT_FALSE(opt.IsValid(&err));
  EXPECT_NE(err.find("baseline_length_m"), std::string::npos);
  HeadingSolver::Summary summary;
  const auto fix = HeadingSolver(opt).Solve(DdSystem{}, &summary);
  EXPECT_EQ(fix.status, FixStatus::kNone);
  EXPECT_EQ(ToString(FixStatus::kFloat), "float");
}

}  // namespace
}  // namespace dualheading::solver
