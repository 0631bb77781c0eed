// ErrorBudget::Compute, eqs. 1-3 of the paper.
#include "dualheading/nav/fusion/error_budget.h"

#include <cmath>

#include "dualheading/io/constants.h"
#include "dualheading/nav/sensors/allan_deviation.h"

namespace dualheading::nav {

ErrorBudget ErrorBudget::Compute(const ErrorBudgetInput& in) {
  using io::kDegToRad;
  ErrorBudget out;
  out.bias_instability_dph = FlickerCoefficient(in.gyro.bis_dph);
  const double n_rad_rts = in.gyro.arw_mdps_rthz * 1e-3 * kDegToRad;
  const double b_radps = out.bias_instability_dph / 3600.0 * kDegToRad;
  const double t = in.duration_s;
  const double arw_term = 2.0 * n_rad_rts * std::pow(t, 1.5) / 3.0;
  const double bias_term = b_radps * t * t / 2.0;
  out.sigma_pos_gyro_m = in.speed_mps * std::hypot(arw_term, bias_term);
  out.sigma_pos_heading_m = 2.0 * in.distance_m * std::sin(in.heading_sigma_deg * kDegToRad / 2.0);
  out.sigma_pos_m = std::hypot(out.sigma_pos_gyro_m, out.sigma_pos_heading_m);
  return out;
}

}  // namespace dualheading::nav
