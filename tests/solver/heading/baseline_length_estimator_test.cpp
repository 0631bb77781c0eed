// BaselineLengthEstimator on simulated DD epochs (the length found without
// being given) and on hand-made samples (outliers, correlated epochs, too
// few epochs).
#include "dualheading/solver/heading/baseline_length_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dualheading/solver/sim/dd_simulation.h"

namespace dualheading::solver {
namespace {

DdSimulator::Options DualFrequency() {
  DdSimulator::Options o;
  o.carriers = {SimCarrier{io::Signal{'1', 'C'}, DdSimulator::GpsL1Wavelength_m()},
                SimCarrier{io::Signal{'2', 'W'}, DdSimulator::GpsL2Wavelength_m()}};
  o.phase_sigma_m = 0.003;
  o.code_sigma_m = 0.3;
  return o;
}

// `epochs` independent epochs of 12 GPS satellites, L1 + L2.
BaselineLengthEstimator::Result EstimateSimulated(double length_m, int epochs, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> heading(0.0, 360.0);
  BaselineLengthEstimator estimator;
  for (int e = 0; e < epochs; ++e) {
    const auto sky = DdSimulator::RandomSky(12, 10.0, rng);
    const auto sim = DdSimulator::Simulate(sky, DdSimulator::Baseline(length_m, heading(rng), 2.0),
                                           DualFrequency(), rng);
    estimator.Add(sim.system);
  }
  return estimator.Estimate();
}

TEST(BaselineLengthEstimator, FindsTheSimulatedLengthsWithinTwoMillimetres) {
  for (const double length_m : {0.3, 1.0, 5.0}) {
    const auto r = EstimateSimulated(length_m, 40, 7);
    ASSERT_TRUE(r.ok) << length_m << ": " << r.message;
    EXPECT_NEAR(r.length_m, length_m, 0.002) << r.Brief();
    // Independent epochs: the sigma is honest, the truth inside 4 sigma.
    EXPECT_LE(std::abs(r.length_m - length_m), 4.0 * r.sigma_m) << r.Brief();
    EXPECT_GE(r.epochs_used, 30) << r.Brief();  // most epochs fix with 24 DDs
    EXPECT_EQ(r.epochs_seen, 40);
  }
}

TEST(BaselineLengthEstimator, SetsWrongIntegerLengthsAside) {
  BaselineLengthEstimator estimator;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.001);
  for (int i = 0; i < 50; ++i) estimator.AddSample(1.0 + noise(rng), 0.001);
  // Wrong integer sets: a wavelength-scale error in the length.
  for (const double wrong : {1.19, 0.81, 1.05}) estimator.AddSample(wrong, 0.001);
  const auto r = estimator.Estimate();
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.outliers, 3);
  EXPECT_EQ(r.epochs_used, 50);
  EXPECT_EQ(r.epochs_seen, 53);
  EXPECT_NEAR(r.length_m, 1.0, 0.0006);
}

TEST(BaselineLengthEstimator, CorrelatedEpochsGiveALargerSigma) {
  // The same scatter once white and once as an AR(1) process with rho 0.95
  // (multipath of a static antenna): the second sigma must be several times
  // larger, not sigma / sqrt(N).
  std::mt19937 rng(11);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<BaselineLengthEstimator::Sample> white, correlated;
  double ar = 0.0;
  const double rho = 0.95;
  for (int i = 0; i < 300; ++i) {
    white.push_back({1.0 + 0.002 * unit(rng), 0.001});
    ar = rho * ar + std::sqrt(1.0 - rho * rho) * 0.002 * unit(rng);
    correlated.push_back({1.0 + ar, 0.001});
  }
  const BaselineLengthEstimator::Options options;
  const auto w = BaselineLengthEstimator::FromSamples(white, options, 300);
  const auto c = BaselineLengthEstimator::FromSamples(correlated, options, 300);
  ASSERT_TRUE(w.ok && c.ok) << w.message << " / " << c.message;
  EXPECT_LT(w.lag1_correlation, 0.2);
  EXPECT_GT(c.lag1_correlation, 0.85);
  EXPECT_GT(c.sigma_m, 3.0 * w.sigma_m) << w.Brief() << " / " << c.Brief();
  EXPECT_LT(c.effective_epochs, 30.0);
  // White: sigma of the mean close to 2 mm / sqrt(300).
  EXPECT_NEAR(w.sigma_m, 0.002 / std::sqrt(300.0), 0.00005);
}

TEST(BaselineLengthEstimator, TooFewEpochsGiveNoEstimateAndSayWhy) {
  BaselineLengthEstimator estimator;
  for (int i = 0; i < 5; ++i) estimator.AddSample(1.0, 0.001);
  for (int i = 0; i < 20; ++i) estimator.AddSample(std::nan(""), 0.001);  // no fix
  const auto r = estimator.Estimate();
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.epochs_seen, 25);
  EXPECT_NE(r.message.find("only 5 of 25 epochs"), std::string::npos) << r.message;
  const auto none = BaselineLengthEstimator::FromSamples({}, BaselineLengthEstimator::Options{}, 9);
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.message.find("no epoch of 9"), std::string::npos) << none.message;
}

TEST(BaselineLengthEstimator, ScatterBeyondTheLimitGivesNoEstimate) {
  BaselineLengthEstimator::Options options;
  options.max_sigma_m = 0.001;
  std::vector<BaselineLengthEstimator::Sample> samples;
  for (int i = 0; i < 20; ++i) samples.push_back({1.0 + (i % 2 ? 0.02 : -0.02), 0.02});
  const auto r = BaselineLengthEstimator::FromSamples(samples, options, 20);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("scatter too much"), std::string::npos) << r.message;
}

TEST(BaselineLengthEstimator, OptionsAreChecked) {
  BaselineLengthEstimator::Options o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.lambda.constrain_length = true;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("constrain_length"), std::string::npos);
  o = {};
  o.min_epochs = 0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.outlier_sigma_factor = 0.5;
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace
}  // namespace dualheading::solver
