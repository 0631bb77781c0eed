// Wrap360_deg: a heading or azimuth in degrees brought into [0, 360).
#pragma once

#include <cmath>

namespace dualheading::solver {

// fmod keeps the sign, and -1e-14 + 360 rounds to exactly 360: both are
// folded so the result is always in [0, 360).
inline double Wrap360_deg(double deg) {
  double h = std::fmod(deg, 360.0);
  if (h < 0.0) h += 360.0;
  if (h >= 360.0) h -= 360.0;
  return h;
}

}  // namespace dualheading::solver
