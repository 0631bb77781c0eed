// Roll and pitch of a standing vehicle from its mean specific force: the
// accelerometer then measures only the reaction to gravity. Shared by the
// GAO alignment and the SMC comparator.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace dualheading::nav {

struct Tilt {
  double roll_rad = 0.0;   // right side down positive
  double pitch_rad = 0.0;  // nose up positive
};

// Body x forward; z up with y left (FLU), or z down with y right (FRD). Nose
// up gives f_x = +g sin(pitch) in both; right side down gives f_y = +g
// sin(roll) cos(pitch) with y left and the negative with y right, where f_z is
// -g cos too.
inline Tilt TiltFromSpecificForce(const Eigen::Vector3d& f_mps2, bool z_up = true) {
  const double up = z_up ? 1.0 : -1.0;
  return {std::atan2(up * f_mps2.y(), up * f_mps2.z()),
          std::atan2(f_mps2.x(), std::hypot(f_mps2.y(), f_mps2.z()))};
}

}  // namespace dualheading::nav
