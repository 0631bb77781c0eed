// The ctest-sized Monte-Carlo of the paper's experiment (the full one is
// benchmarks/gao_monte_carlo.cpp, results in benchmarks/results/
// gao_monte_carlo.md): 30 runs of the 1600 m / 275 s loop through GAO and SMC,
// fixed seeds.
//
// Why the tolerances hold: at the loop's farthest point (|u| = 505 m) eq. 3
// is 3.53 m, of which eq. 2 (gyro) is 0.18 m, so the GAO error is almost
// 2 |u| sin(dpsi_0 / 2) of the start fix error. With independent draws the
// RMS of 30 such errors scatters by 1 / sqrt(2 * 30) = 13 % (1 sigma), and a
// 20 % test would fail for ~1 seed set in 9. The start errors are therefore
// stratified (normal quantiles, shuffled): their RMS is 0.4 deg x 0.99 by
// construction (0.979: the quantiles lack the far tails) and what scatters is the gyro part, whose
// share of the mean square is (0.18 / 3.53)^2 = 0.3 % - the ratio then sits within a few percent of
// 1 and 20 % is many standard errors away.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dualheading/nav/experiment/paper_experiment.h"

namespace dualheading::nav {
namespace {

double Rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

TEST(GaoMonteCarlo, GaoMatchesEq3AndSmcIsLarger) {
  const PaperExperiment ex;
  ASSERT_TRUE(ex.ok()) << ex.trajectory().message();
  const int runs = 30;
  const std::vector<double> dpsi = ex.HeadingErrors(runs, /*stratified=*/true, 2024);
  ASSERT_EQ(dpsi.size(), static_cast<std::size_t>(runs));
  EXPECT_NEAR(Rms(dpsi), 0.4 * 0.979, 0.4 * 0.005);  // quantiles lack the far tails

  std::vector<double> gao_far, gao_end, smc_far, smc_end;
  for (int i = 0; i < runs; ++i) {
    const auto r = ex.Run(static_cast<std::uint64_t>(5000 + i), dpsi[static_cast<std::size_t>(i)]);
    ASSERT_TRUE(r.ok) << "run " << i;
    gao_far.push_back(r.gao_far_error_m);
    gao_end.push_back(r.gao_end_error_m);
    smc_far.push_back(r.smc_far_error_m);
    smc_end.push_back(r.smc_end_error_m);
  }
  const ErrorBudget far = ex.FarBudget(), end = ex.EndBudget();
  std::printf(
      "farthest point (t %.1f s): GAO RMS %.3f m vs eq. 3 %.3f m (ratio %.3f); SMC RMS "
      "%.3f m\n",
      ex.far_time_s(), Rms(gao_far), far.sigma_pos_m, Rms(gao_far) / far.sigma_pos_m, Rms(smc_far));
  std::printf("end of the loop: GAO RMS %.3f m (eq. 3 for |u| = 0: %.3f m); SMC RMS %.3f m\n",
              Rms(gao_end), end.sigma_pos_m, Rms(smc_end));
  // The budget at the farthest point is the paper's heading term.
  EXPECT_NEAR(far.sigma_pos_heading_m, 3.53, 0.01);
  EXPECT_NEAR(Rms(gao_far) / far.sigma_pos_m, 1.0, 0.2);
  EXPECT_GT(Rms(smc_far), Rms(gao_far));
  EXPECT_GT(Rms(smc_end), Rms(gao_end));
  // At the closed loop's end the start heading error cancels (|u| = 0) and
  // the gyro error acts on a lever arm shorter than eq. 2's straight line.
  EXPECT_LT(Rms(gao_end), end.sigma_pos_gyro_m);
}

}  // namespace
}  // namespace dualheading::nav
