// FreeLengthFit on simulated epochs: the free fit of the true integers gives
// the true length within its sigma, rows without an integer are left out, and
// too few rows give no fit.
#include "dualheading/solver/heading/free_length_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dualheading/solver/sim/dd_simulation.h"

namespace dualheading::solver {
namespace {

DdSimulator::Result Simulate(double length_m, int sats, unsigned seed, bool noise = true) {
  std::mt19937 rng(seed);
  const auto sky = DdSimulator::RandomSky(sats, 15.0, rng);
  DdSimulator::Options opt;
  opt.add_noise = noise;
  return DdSimulator::Simulate(sky, DdSimulator::Baseline(length_m, 120.0, 3.0), opt, rng);
}

TEST(FreeLengthFitTest, NoiseFreeEpochGivesTheBaselineExactly) {
  const auto sim = Simulate(0.9902, 10, 7, /*noise=*/false);
  const FreeLengthFit fit = FreeLengthFit::Compute(sim.system, sim.true_integers);
  ASSERT_TRUE(fit.ok);
  EXPECT_EQ(fit.rows, sim.system.NumRows());
  EXPECT_NEAR(fit.length_m, 0.9902, 1e-9);
  EXPECT_LT((fit.b_enu_m - sim.b_enu_m).norm(), 1e-9);
  EXPECT_LT(fit.ssr, 1e-12);
  // 3 mm zenith phase, 10 satellites: a few millimetres, not zero.
  EXPECT_GT(fit.sigma_m, 0.0005);
  EXPECT_LT(fit.sigma_m, 0.01);
}

TEST(FreeLengthFitTest, SigmaCoversTheErrorOverManyEpochs) {
  int within_3sigma = 0, epochs = 200;
  double sum_ssr = 0.0, sum_dof = 0.0;
  for (int e = 0; e < epochs; ++e) {
    const auto sim = Simulate(0.5, 9, 100 + e);
    const FreeLengthFit fit = FreeLengthFit::Compute(sim.system, sim.true_integers);
    ASSERT_TRUE(fit.ok);
    if (std::abs(fit.length_m - 0.5) <= 3.0 * fit.sigma_m) ++within_3sigma;
    sum_ssr += fit.ssr;
    sum_dof += fit.rows - 3;
  }
  EXPECT_GE(within_3sigma, 0.97 * epochs);
  // The SSR is chi^2 with rows - 3 degrees of freedom.
  EXPECT_NEAR(sum_ssr / sum_dof, 1.0, 0.1);
}

TEST(FreeLengthFitTest, RowsWithoutIntegerAreLeftOutAndFewRowsGiveNoFit) {
  const auto sim = Simulate(1.0, 10, 11, /*noise=*/false);
  Eigen::VectorXd integers = sim.true_integers;
  integers(0) = std::numeric_limits<double>::quiet_NaN();
  integers(1) += 1.0;  // a wrong integer: the fit moves and its SSR grows
  const FreeLengthFit wrong = FreeLengthFit::Compute(sim.system, integers);
  ASSERT_TRUE(wrong.ok);
  EXPECT_EQ(wrong.rows, sim.system.NumRows() - 1);
  EXPECT_GT(wrong.ssr, 1.0);
  integers(1) = sim.true_integers(1);
  const FreeLengthFit right = FreeLengthFit::Compute(sim.system, integers);
  EXPECT_NEAR(right.length_m, 1.0, 1e-9);
  for (int i = 3; i < integers.size(); ++i) integers(i) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(FreeLengthFit::Compute(sim.system, integers).ok);            // 2 rows left
  EXPECT_FALSE(FreeLengthFit::Compute(sim.system, Eigen::VectorXd(2)).ok);  // size mismatch
}

}  // namespace
}  // namespace dualheading::solver
