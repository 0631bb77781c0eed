// AllanDeviation: white rate noise of known ARW is recovered; a rate random
// walk added on top produces an interior minimum at the predicted level.
#include "dualheading/nav/sensors/allan_deviation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace dualheading::nav {
namespace {

constexpr double kRateHz = 200.0;
constexpr double kTau0 = 1.0 / kRateHz;
constexpr double kArw = 1.54e-3;  // deg/s * sqrt(s) = 1.54 mdps/sqrt(Hz)

std::vector<double> WhiteRates(std::size_t n, double arw, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, arw * std::sqrt(kRateHz));
  std::vector<double> r(n);
  for (auto& x : r) x = 0.01 + g(rng);  // a constant offset must not matter
  return r;
}

TEST(AllanDeviation, WhiteNoiseGivesArwAtOneSecond) {
  const auto rates = WhiteRates(static_cast<std::size_t>(3600 * kRateHz), kArw, 42);
  const auto curve = AllanDeviation::Compute(rates, kTau0);
  ASSERT_GT(curve.tau_s.size(), 30u);
  EXPECT_DOUBLE_EQ(curve.tau_s.front(), kTau0);
  EXPECT_LE(curve.tau_s.back(), 360.0);  // T/10
  EXPECT_GT(curve.tau_s.back(), 250.0);
  // Slope -1/2 everywhere for white noise.
  const double slope = std::log(curve.adev.back() / curve.adev.front()) /
                       std::log(curve.tau_s.back() / curve.tau_s.front());
  EXPECT_NEAR(slope, -0.5, 0.05);
  const auto fit = AllanDeviation::Fit(curve);
  EXPECT_TRUE(fit.arw_found);
  EXPECT_GT(fit.arw_points, 20);
  EXPECT_NEAR(fit.arw / kArw, 1.0, 0.05) << fit.arw;
  std::printf("ARW recovered %.4f mdps/rtHz (true %.4f)\n", fit.arw * 1e3, kArw * 1e3);
}

TEST(AllanDeviation, RateRandomWalkMakesAnInteriorMinimum) {
  // sigma^2 = N^2/tau + K^2 tau / 3: minimum at tau* = sqrt(3) N / K with
  // sigma_min^2 = 2 N K / sqrt(3).
  const double k = 2e-5;  // deg/s/sqrt(s)
  auto rates = WhiteRates(static_cast<std::size_t>(3600 * kRateHz), kArw, 7);
  std::mt19937 rng(99);
  std::normal_distribution<double> g(0.0, k * std::sqrt(kTau0));
  double bias = 0.0;
  for (auto& r : rates) {
    bias += g(rng);
    r += bias;
  }
  const auto fit = AllanDeviation::Fit(AllanDeviation::Compute(rates, kTau0));
  ASSERT_TRUE(fit.minimum_found) << fit.message;
  const double tau_star = std::sqrt(3.0) * kArw / k;
  const double sigma_min = std::sqrt(2.0 * kArw * k / std::sqrt(3.0));
  EXPECT_GT(fit.tau_at_minimum_s, tau_star / 3.0);
  EXPECT_LT(fit.tau_at_minimum_s, tau_star * 3.0);
  EXPECT_NEAR(fit.bis / sigma_min, 1.0, 0.3) << fit.bis << " vs " << sigma_min;
  EXPECT_NEAR(fit.bias_instability, fit.bis / 0.6643, 1e-4 * fit.bis);
  EXPECT_NEAR(fit.arw / kArw, 1.0, 0.05);
  std::printf("minimum %.3g at %.0f s (predicted %.3g at %.0f s)\n", fit.bis, fit.tau_at_minimum_s,
              sigma_min, tau_star);
}

TEST(AllanDeviation, PureWhiteNoiseHasNoMinimumAndSaysSo) {
  const auto fit = AllanDeviation::Fit(AllanDeviation::Compute(WhiteRates(200000, kArw, 3), kTau0));
  EXPECT_FALSE(fit.minimum_found);
  EXPECT_FALSE(fit.message.empty());
}

TEST(AllanDeviation, DegenerateInput) {
  EXPECT_TRUE(AllanDeviation::Compute({1.0, 2.0}, kTau0).tau_s.empty());
  EXPECT_TRUE(AllanDeviation::Compute({1.0, 2.0, 3.0, 4.0}, 0.0).tau_s.empty());
  EXPECT_FALSE(AllanDeviation::Fit(AllanDeviation::Curve{}).arw_found);
}

}  // namespace
}  // namespace dualheading::nav
