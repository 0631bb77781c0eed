// The ctest-sized Monte-Carlo of the fused heading's sigma (the full one is
// benchmarks/gao_fused_sigma.cpp, results in benchmarks/results/
// gao_fused_sigma.md): a few seeds of the paper's loop with Gauss-Markov fix
// errors through GaoSmoother.
//
// Why the bounds hold with so few runs: in dead reckoning every state of a run
// shares the start error, so coverage over 8 runs moves in steps of 1/8 and
// is no test of a 0.95 target; what is tested is that the reported sigma
// equals the start error's sigma (0.4 deg) and that the errors divided by
// sigma have an RMS near 1 (stratified start errors: 0.94 for 8 quantiles),
// against 0.13 deg and ~3 when the fixes are taken as white. With fixes
// throughout the errors decorrelate within tens of seconds, and 4 runs give
// ~100 nearly independent samples per region. The live chain's causal
// filter (OnlineHeadingFilter) told the same model passes the same checks,
// with the RMSE bound of a causal estimator (0.4 x the fix sigma: it sees only
// the fixes before t; the smoother, 0.3, averages both sides).
#include "dualheading/nav/experiment/fused_heading_experiment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace dualheading::nav {
namespace {

struct Pooled {
  double sum_e2 = 0.0, sum_z2 = 0.0;
  long covered = 0, n = 0;
  void Add(double e, double s) {
    sum_e2 += e * e;
    sum_z2 += (e / s) * (e / s);
    covered += std::abs(e) <= 2.0 * s ? 1 : 0;
    ++n;
  }
  double Rmse() const { return std::sqrt(sum_e2 / n); }
  double NormalisedRms() const { return std::sqrt(sum_z2 / n); }
  double Coverage() const { return static_cast<double>(covered) / n; }
};

TEST(FusedHeadingExperiment, StandstillAlignmentSigmaIsTheSharedError) {
  const FusedHeadingExperiment ex(StandstillAlignmentScenario());
  ASSERT_TRUE(ex.ok());
  const int runs = 8;
  const std::vector<double> e0 = ex.paper().HeadingErrors(runs, /*stratified=*/true, 7);
  for (const bool model : {true, false}) {
    auto opt = ex.EstimatorOptions(/*causal=*/false, model);
    opt.standstill_fixes_share_error = false;  // "off": every fix independent
    Pooled drive;
    double sigma_start = 0.0;
    for (int i = 0; i < runs; ++i) {
      const auto r =
          ex.Run(static_cast<std::uint64_t>(300 + i), e0[static_cast<std::size_t>(i)], opt);
      ASSERT_TRUE(r.ok) << r.message;
      for (std::size_t k = 0; k < r.time_s.size(); k += 10) {
        if (r.time_s[k] < 10.0) continue;
        drive.Add(r.error_deg[k], r.sigma_deg[k]);
        if (std::abs(r.time_s[k] - 12.0) < 1e-6) sigma_start += r.sigma_deg[k] / runs;
      }
    }
    std::printf(
        "GM state %s: sigma at 12 s %.3f deg, error/sigma RMS %.2f, 2-sigma coverage %.3f\n",
        model ? "on " : "off", sigma_start, drive.NormalisedRms(), drive.Coverage());
    if (model) {
      EXPECT_NEAR(sigma_start, 0.4, 0.04);
      EXPECT_NEAR(drive.NormalisedRms(), 0.94, 0.15);
      EXPECT_GT(drive.Coverage(), 0.9);
    } else {
      EXPECT_LT(sigma_start, 0.2);  // nine fixes of 0.4 deg as if independent
      EXPECT_GT(drive.NormalisedRms(), 2.0);
    }
  }
}

TEST(FusedHeadingExperiment, FixesThroughoutCoverAndTheOutageGrowsLikeTheGyro) {
  const FusedHeadingExperiment ex{FusedHeadingScenario()};
  ASSERT_TRUE(ex.ok());
  const double fix_sigma = ex.scenario().fix_error.TotalSigmaDeg();
  const double pred = ex.GyroOnlyGrowthSigmaDeg(ex.scenario().outage_duration_s);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01(0.0, 1.0);
  const auto opt = ex.EstimatorOptions(/*causal=*/false, /*model_fix_errors=*/true);
  Pooled with_fixes, outage;
  std::vector<double> growth;
  for (int i = 0; i < 4; ++i) {
    const auto r = ex.Run(static_cast<std::uint64_t>(700 + i),
                          ex.scenario().fix_error.gm_sigma_deg * n01(rng), opt);
    ASSERT_TRUE(r.ok) << r.message;
    for (std::size_t k = 0; k < r.time_s.size(); k += 10)
      (ex.InOutage(r.time_s[k]) ? outage : with_fixes).Add(r.error_deg[k], r.sigma_deg[k]);
    growth.push_back(std::abs(r.error_outage_end_deg - r.error_outage_begin_deg));
  }
  std::sort(growth.begin(), growth.end());
  const double growth_ratio = 0.5 * (growth[1] + growth[2]) / (0.6745 * pred);
  std::printf(
      "RMSE %.4f deg (fix sigma %.3f), coverage with fixes %.3f, in outage %.3f, error/sigma "
      "RMS %.2f / %.2f, outage growth ratio %.2f\n",
      with_fixes.Rmse(), fix_sigma, with_fixes.Coverage(), outage.Coverage(),
      with_fixes.NormalisedRms(), outage.NormalisedRms(), growth_ratio);
  EXPECT_LE(with_fixes.Rmse(), 0.3 * fix_sigma);
  EXPECT_GT(with_fixes.Coverage(), 0.85);
  EXPECT_GT(outage.Coverage(), 0.85);
  EXPECT_NEAR(with_fixes.NormalisedRms(), 1.0, 0.35);
  EXPECT_NEAR(outage.NormalisedRms(), 1.0, 0.35);
  EXPECT_LT(growth_ratio, 2.0);
}

TEST(FusedHeadingExperiment, TheCausalFilterCoversInDeadReckoningWithFixesAndInTheOutage) {
  const FusedHeadingExperiment dr(StandstillAlignmentScenario());
  const FusedHeadingExperiment fx{FusedHeadingScenario()};
  ASSERT_TRUE(dr.ok() && fx.ok());
  const int runs = 8;
  const std::vector<double> e0 = dr.paper().HeadingErrors(runs, /*stratified=*/true, 7);
  const auto dr_opt = dr.FilterOptions(dr.EstimatorOptions(/*causal=*/false, true));
  Pooled drive;
  for (int i = 0; i < runs; ++i) {
    const auto r =
        dr.Run(static_cast<std::uint64_t>(300 + i), e0[static_cast<std::size_t>(i)], dr_opt);
    ASSERT_TRUE(r.ok) << r.message;
    for (std::size_t k = 0; k < r.time_s.size(); k += 10)
      if (r.time_s[k] >= 10.0) drive.Add(r.error_deg[k], r.sigma_deg[k]);
  }
  const double fix_sigma = fx.scenario().fix_error.TotalSigmaDeg();
  const double pred = fx.GyroOnlyGrowthSigmaDeg(fx.scenario().outage_duration_s);
  const auto fx_opt = fx.FilterOptions(fx.EstimatorOptions(/*causal=*/false, true));
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01(0.0, 1.0);
  Pooled with_fixes, outage;
  std::vector<double> growth;
  for (int i = 0; i < 8; ++i) {
    const auto r = fx.Run(static_cast<std::uint64_t>(700 + i),
                          fx.scenario().fix_error.gm_sigma_deg * n01(rng), fx_opt);
    ASSERT_TRUE(r.ok) << r.message;
    for (std::size_t k = 0; k < r.time_s.size(); k += 10)
      (fx.InOutage(r.time_s[k]) ? outage : with_fixes).Add(r.error_deg[k], r.sigma_deg[k]);
    growth.push_back(std::abs(r.error_outage_end_deg - r.error_outage_begin_deg));
  }
  std::sort(growth.begin(), growth.end());
  const double growth_ratio = 0.5 * (growth[3] + growth[4]) / (0.6745 * pred);
  std::printf(
      "filter: dead reckoning error/sigma RMS %.2f; with fixes RMSE %.4f deg (fix sigma %.3f), "
      "coverage %.3f, in outage %.3f, outage growth ratio %.2f\n",
      drive.NormalisedRms(), with_fixes.Rmse(), fix_sigma, with_fixes.Coverage(), outage.Coverage(),
      growth_ratio);
  EXPECT_NEAR(drive.NormalisedRms(), 0.94, 0.15);
  EXPECT_LE(with_fixes.Rmse(), 0.4 * fix_sigma);
  EXPECT_GT(with_fixes.Coverage(), 0.85);
  EXPECT_GT(outage.Coverage(), 0.85);
  EXPECT_NEAR(with_fixes.NormalisedRms(), 1.0, 0.35);
  EXPECT_LT(growth_ratio, 2.0);
}

}  // namespace
}  // namespace dualheading::nav
