// RobustMean: outliers set aside, the weighted mean, and a sigma of the mean
// that grows with the epochs' correlation instead of shrinking as 1/sqrt(N).
#include "dualheading/solver/dd/robust_mean.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dualheading::solver {
namespace {

TEST(RobustMean, SetsOutliersAsideAndWeightsByVariance) {
  std::vector<double> values = {1.0, 1.0, 1.0, 1.0, 3.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  std::vector<double> sigmas(values.size(), 0.1);
  const auto r = RobustMean::Of(values, sigmas, 4.0);
  EXPECT_EQ(r.outliers, 1);
  EXPECT_EQ(r.used, 9);
  EXPECT_DOUBLE_EQ(r.mean, 1.0);
  // No scatter: the formal sigma is the floor of one epoch's.
  EXPECT_DOUBLE_EQ(r.scatter, 0.1);
  const auto weighted = RobustMean::Of({0.0, 1.0}, {1.0, 0.5}, 100.0);
  EXPECT_NEAR(weighted.mean, 0.8, 1e-12);  // weights 1 and 4
}

TEST(RobustMean, AR1SamplesGiveTheirEffectiveCount) {
  std::mt19937 rng(5);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double rho = 0.9;
  std::vector<double> values, sigmas;
  double x = 0.0;
  for (int i = 0; i < 2000; ++i) {
    x = rho * x + std::sqrt(1.0 - rho * rho) * unit(rng);
    values.push_back(x);
    sigmas.push_back(0.5);
  }
  const auto r = RobustMean::Of(values, sigmas, 5.0);
  EXPECT_NEAR(r.lag1_correlation, rho, 0.03);
  // N (1 - rho) / (1 + rho) = 105 of 2000.
  EXPECT_NEAR(r.effective_samples, 2000 * 0.1 / 1.9, 25.0);
  EXPECT_NEAR(r.sigma, 1.0 / std::sqrt(105.0), 0.02);
}

TEST(RobustMean, EmptyOrMismatchedInputGivesNoMean) {
  EXPECT_TRUE(std::isnan(RobustMean::Of({}, {}, 4.0).mean));
  EXPECT_TRUE(std::isnan(RobustMean::Of({1.0}, {}, 4.0).mean));
}

}  // namespace
}  // namespace dualheading::solver
