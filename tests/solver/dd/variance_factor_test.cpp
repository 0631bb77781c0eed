// Tests of VarianceFactorEstimator: warm-up, convergence, forgetting, clamps,
// the AR(1)-corrected bound under time-correlated residuals.
#include "dualheading/solver/dd/variance_factor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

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
  EXPECT_NEAR(v.point_estimate(), 1.0 / 16, 1e-12);
  // 32 dof: the 10% bound lies above the point estimate, but not far.
  EXPECT_GT(v.factor(), 1.0 / 16);
  EXPECT_LT(v.factor(), 1.6 / 16);
  o.confidence_quantile = 0.5;  // the point estimate itself
  VarianceFactorEstimator point(o);
  for (int i = 0; i < 4; ++i) point.Add(0.5, 8);
  EXPECT_NEAR(point.factor(), 1.0 / 16, 1e-12);
}

TEST(VarianceFactorTest, RecoversTheNoiseRatioOfChiSquareDraws) {
  // SSR of a model whose sigma is 4x the true one: sigma0^2 = 1/16.
  std::mt19937 rng(7);
  std::chi_squared_distribution<double> chi2(8);
  VarianceFactorEstimator::Options o;
  o.min_factor = 0.01;
  VarianceFactorEstimator v(o);
  for (int i = 0; i < 2000; ++i) v.Add(chi2(rng) / 16.0, 8);
  // White residuals: no autocorrelation, the bound within ~5% of the estimate.
  EXPECT_LT(v.autocorrelation(), 0.2);
  EXPECT_NEAR(v.factor(), 1.0 / 16, 0.15 / 16);
}

TEST(VarianceFactorTest, ForgetsOldEpochs) {
  std::mt19937 rng(9);
  std::chi_squared_distribution<double> chi2(8);
  VarianceFactorEstimator::Options o;
  o.memory_epochs = 20;
  VarianceFactorEstimator v(o);
  for (int i = 0; i < 200; ++i) v.Add(chi2(rng), 8);
  EXPECT_NEAR(v.factor(), 1.0, 0.35);
  for (int i = 0; i < 400; ++i) v.Add(chi2(rng) / 4, 8);
  EXPECT_NEAR(v.factor(), 0.25, 0.08);
}

// Residuals that follow a first-order Gauss-Markov process (multipath with a
// correlation time of ~30 epochs): the window holds few independent samples,
// so the applied factor is raised above the point estimate; white residuals
// of the same variance are left near it.
TEST(VarianceFactorTest, CorrelatedResidualsRaiseTheBound) {
  auto run = [](double rho, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n01;
    std::vector<double> e(8);
    for (double& x : e) x = n01(rng);
    VarianceFactorEstimator v;
    for (int k = 0; k < 600; ++k) {
      double ssr = 0.0;
      for (double& x : e) {
        x = rho * x + std::sqrt(1.0 - rho * rho) * n01(rng);
        ssr += x * x;
      }
      v.Add(ssr / 4.0, 8);
    }
    return v;
  };
  const VarianceFactorEstimator white = run(0.0, 1), slow = run(std::exp(-1.0 / 30.0), 1);
  EXPECT_LT(white.autocorrelation(), 0.2);
  EXPECT_GT(slow.autocorrelation(), 0.7);
  EXPECT_LT(slow.effective_dof(), 0.2 * slow.accumulated_dof());
  EXPECT_LT(white.factor() / white.point_estimate(), 1.1);
  EXPECT_GT(slow.factor() / slow.point_estimate(), 1.2);
  // Over many windows the raised factor falls short of the true 1/4 far
  // less often than the point estimate does.
  int point_low = 0, bound_low = 0;
  for (unsigned seed = 10; seed < 50; ++seed) {
    const VarianceFactorEstimator v = run(std::exp(-1.0 / 30.0), seed);
    point_low += v.point_estimate() < 0.25;
    bound_low += v.factor() < 0.25;
  }
  EXPECT_LE(bound_low, 8);
  EXPECT_GT(point_low, bound_low);
}

TEST(VarianceFactorTest, ClampsAndIgnoresMeaninglessInput) {
  VarianceFactorEstimator v;
  for (int i = 0; i < 50; ++i) v.Add(0.0, 8);
  // The floor: sigma never shrinks more than ~3.2x below the nominal model.
  EXPECT_DOUBLE_EQ(v.factor(), VarianceFactorEstimator::Options().min_factor);
  const double dof = v.accumulated_dof();
  v.Add(1.0, 0);
  v.Add(-1.0, 5);
  v.Add(std::numeric_limits<double>::quiet_NaN(), 5);
  EXPECT_DOUBLE_EQ(v.accumulated_dof(), dof);
}

TEST(VarianceFactorTest, ScalesOnlyWhatItShould) {
  VarianceFactorEstimator::Options o;
  o.confidence_quantile = 0.5;
  VarianceFactorEstimator v(o);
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

// Few rows: an error the fit absorbs does not show in the residuals, so the
// factor applied to such a fix stays higher (min_factor_rows / rows).
TEST(VarianceFactorTest, FewRowsKeepAHigherFloor) {
  VarianceFactorEstimator v;
  for (int i = 0; i < 100; ++i) v.Add(0.0, 30);  // window factor at the floor, 0.1
  auto applied = [&](int rows) {
    HeadingFix f;
    f.status = FixStatus::kFloat;  // scaled, not added
    f.num_rows = rows;
    f.covariance_deg2 = Eigen::Matrix2d::Identity();
    return v.AddAndScale(&f, 2);
  };
  EXPECT_NEAR(applied(5), 0.25, 1e-12);
  EXPECT_NEAR(applied(10), 0.125, 1e-12);
  EXPECT_NEAR(applied(32), 0.1, 1e-12);
  HeadingFix none;
  none.status = FixStatus::kNone;
  EXPECT_DOUBLE_EQ(v.AddAndScale(&none, 2), 1.0);
}

TEST(VarianceFactorTest, InvalidOptionsAreReported) {
  std::string why;
  EXPECT_TRUE(VarianceFactorEstimator::Options().IsValid(&why)) << why;
  VarianceFactorEstimator::Options o;
  o.confidence_quantile = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("confidence_quantile"), std::string::npos);
  o = {};
  o.min_factor = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.memory_epochs = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.max_factor = 0.5;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.min_factor_rows = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.min_effective_dof = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace
}  // namespace dualheading::solver
