// The paper's worked example (DESIGN.md): 0.88 m, 3.53 m, 3.64 m, B 0.69 dph.
#include "dualheading/nav/fusion/error_budget.h"

#include <gtest/gtest.h>

namespace dualheading::nav {
namespace {

TEST(ErrorBudget, ReproducesPaperValues) {
  const ErrorBudget b = ErrorBudget::Compute(ErrorBudgetInput{});
  EXPECT_NEAR(b.bias_instability_dph, 0.69, 0.005);
  EXPECT_NEAR(b.sigma_pos_gyro_m, 0.88, 0.005);
  EXPECT_NEAR(b.sigma_pos_heading_m, 3.53, 0.005);
  EXPECT_NEAR(b.sigma_pos_m, 3.64, 0.005);
}

TEST(ErrorBudget, ScalesWithInputs) {
  ErrorBudgetInput in;
  in.heading_sigma_deg = 0.0;
  EXPECT_DOUBLE_EQ(ErrorBudget::Compute(in).sigma_pos_heading_m, 0.0);
  in.gyro.arw_mdps_rthz = 0.0;
  in.gyro.bis_dph = 0.0;
  EXPECT_DOUBLE_EQ(ErrorBudget::Compute(in).sigma_pos_m, 0.0);
  ErrorBudgetInput fast;
  fast.speed_mps *= 2.0;
  EXPECT_NEAR(ErrorBudget::Compute(fast).sigma_pos_gyro_m,
              2.0 * ErrorBudget::Compute(ErrorBudgetInput{}).sigma_pos_gyro_m, 1e-12);
}

}  // namespace
}  // namespace dualheading::nav
