// Tests of VarianceFactorEstimator: warm-up, convergence, forgetting, clamps.
#include "dualheading/solver/dd/variance_factor.h"

#include <gtest/gtest.h>

#include <random>

namespace dualheading::solver {
namespace {

TEST(VarianceFactorTest, IsOneUntilEnoughDegreesOfFreedom) {
  VarianceFactorEstimator::Options o;
  o.min_dof = 30;
  o.min_factor = 0.01;
  VarianceFactorEstimator v(o);
  v.Add(0.5, 8);
  v.Add(0.5, 8);
  EXPECT_DOUBLE_EQ(v.factor(), 1.0);
  v.Add(0.5, 8);
  v.Add(0.5, 8);
  EXPECT_NEAR(v.factor(), 1.0 / 16, 1e-12);
}

TEST(VarianceFactorTest, RecoversTheNoiseRatioOfChiSquareDraws) {
  // SSR of a model whose sigma is 4x the true one: sigma0^2 = 1/16.
  std::mt19937 rng(7);
  std::chi_squared_distribution<double> chi2(8);
  VarianceFactorEstimator::Options o;
  o.min_factor = 0.01;
  VarianceFactorEstimator v(o);
  for (int i = 0; i < 2000; ++i) v.Add(chi2(rng) / 16.0, 8);
  EXPECT_NEAR(v.factor(), 1.0 / 16, 0.2 / 16);
}

TEST(VarianceFactorTest, ForgetsOldEpochs) {
  VarianceFactorEstimator::Options o;
  o.memory_epochs = 20;
  VarianceFactorEstimator v(o);
  for (int i = 0; i < 200; ++i) v.Add(8.0, 8);
  EXPECT_NEAR(v.factor(), 1.0, 1e-9);
  for (int i = 0; i < 200; ++i) v.Add(8.0 / 4, 8);
  EXPECT_NEAR(v.factor(), 0.25, 0.01);
}

TEST(VarianceFactorTest, ClampsAndIgnoresMeaninglessInput) {
  VarianceFactorEstimator v;
  for (int i = 0; i < 50; ++i) v.Add(0.0, 8);
  // The floor: sigma never shrinks more than 2x below the nominal model.
  EXPECT_DOUBLE_EQ(v.factor(), 0.25);
  const double dof = v.accumulated_dof();
  v.Add(1.0, 0);
  v.Add(-1.0, 5);
  v.Add(std::numeric_limits<double>::quiet_NaN(), 5);
  EXPECT_DOUBLE_EQ(v.accumulated_dof(), dof);
}

TEST(VarianceFactorTest, ScalesOnlyWhatItShould) {
  VarianceFactorEstimator v;
  for (int i = 0; i < 10; ++i) v.Add(2.0, 8);  // factor 0.25
  HeadingFix fixed;
  fixed.status = FixStatus::kFixed;
  fixed.ssr = 2.0;
  fixed.num_rows = 10;
  fixed.covariance_deg2 = Eigen::Matrix2d::Identity();
  fixed.crb_heading_deg = 0.2;
  v.AddAndScale(&fixed, 2);
  EXPECT_NEAR(fixed.covariance_deg2(0, 0), 0.25, 1e-12);
  EXPECT_NEAR(fixed.crb_heading_deg, 0.1, 1e-12);
  EXPECT_NEAR(fixed.sigma_heading_deg(), 0.5, 1e-12);

  HeadingFix floating = fixed;
  floating.status = FixStatus::kFloat;
  floating.ssr = 1e6;  // a wrong candidate's chi^2 must not enter the factor
  floating.covariance_deg2 = Eigen::Matrix2d::Identity();
  v.AddAndScale(&floating, 2);
  EXPECT_NEAR(v.factor(), 0.25, 1e-12);
  EXPECT_NEAR(floating.covariance_deg2(0, 0), 0.25, 1e-12);

  VarianceFactorEstimator::Options off;
  off.enabled = false;
  VarianceFactorEstimator disabled(off);
  HeadingFix untouched = fixed;
  untouched.covariance_deg2 = Eigen::Matrix2d::Identity();
  disabled.AddAndScale(&untouched, 2);
  EXPECT_DOUBLE_EQ(untouched.covariance_deg2(0, 0), 1.0);
}

}  // namespace
}  // namespace dualheading::solver
