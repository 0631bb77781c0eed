// The paper's position error budget of gyro-aided odometry (Blocher et al.,
// eqs. 1-3) with dualheading::nav. Usage: error_budget [HEADING_SIGMA_DEG]
#include <cstdio>
#include <cstdlib>

#include "dualheading/nav/fusion/error_budget.h"

int main(int argc, char** argv) {
  dualheading::nav::ErrorBudgetInput input;  // the paper's run: 275 s at 5.8 m/s
  if (argc > 1) input.heading_sigma_deg = std::atof(argv[1]);
  const auto budget = dualheading::nav::ErrorBudget::Compute(input);
  std::printf(
      "heading sigma %.2f deg over %.0f s: position sigma %.2f m "
      "(heading %.2f m, gyro %.2f m)\n",
      input.heading_sigma_deg, input.duration_s, budget.sigma_pos_m, budget.sigma_pos_heading_m,
      budget.sigma_pos_gyro_m);
  return 0;
}
