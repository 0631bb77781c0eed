// ErrorBudget: the paper's position error budget of gyro-aided odometry
// (Blocher et al., eqs. 1-3): the error from the initial heading error and the
// error from gyro angle random walk and bias instability over a run.
#pragma once

#include "dualheading/nav/sensors/gyro_model.h"

namespace dualheading::nav {

struct ErrorBudgetInput {
  GyroModel gyro;                  // N and BIS are used (eq. 2)
  double duration_s = 275.0;       // run duration t [s]
  double speed_mps = 5.8;          // mean speed v [m/s]
  double distance_m = 505.41;      // distance |u| from the start [m]
  double heading_sigma_deg = 0.4;  // initial heading error sigma [deg]
};

struct ErrorBudget {
  double bias_instability_dph = 0.0;  // B = BIS / sqrt(2 ln2 / pi) [deg/h]
  double sigma_pos_heading_m = 0.0;   // eq. 1: 2|u| sin(sigma_psi / 2)
  double sigma_pos_gyro_m = 0.0;      // eq. 2: v sqrt((2N t^1.5/3)^2 + (B t^2/2)^2)
  double sigma_pos_m = 0.0;           // eq. 3: root sum of squares

  static ErrorBudget Compute(const ErrorBudgetInput& input);
};

}  // namespace dualheading::nav
