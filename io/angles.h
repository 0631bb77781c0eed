// Angles in degrees: Wrap360_deg (headings, azimuths), Wrap180_deg and
// AngleDiff_deg (signed differences), one convention for the whole project.
#pragma once

#include <cmath>

namespace dualheading::io {

// `deg` brought into [0, 360). fmod keeps the sign and -1e-14 + 360 rounds to
// exactly 360: both are folded so the result is never 360.0. Zero comes back
// as +0.0 (a -0.0 would print as "-0.000"); NaN and ±inf give NaN.
inline double Wrap360_deg(double deg) {
  double h = std::fmod(deg, 360.0);
  if (h < 0.0) h += 360.0;
  if (h >= 360.0) h -= 360.0;
  if (h == 0.0) h = 0.0;
  return h;
}

// `deg` brought into [-180, 180): +180 (and every odd multiple) maps to -180.
// Exact: after fmod, d ± 360 for |d| in [180, 360) has no rounding error.
// Zero comes back as +0.0; NaN and ±inf give NaN.
inline double Wrap180_deg(double deg) {
  double d = std::fmod(deg, 360.0);
  if (d >= 180.0) {
    d -= 360.0;
  } else if (d < -180.0) {
    d += 360.0;
  }
  if (d == 0.0) d = 0.0;
  return d;
}

// Signed difference a - b in [-180, 180): positive when a lies clockwise of b
// by less than half a turn; two opposite angles give -180.
inline double AngleDiff_deg(double a_deg, double b_deg) { return Wrap180_deg(a_deg - b_deg); }

}  // namespace dualheading::io
