// Broadcast ranging-accuracy indices and metres, both ways: GPS URA (and the
// BeiDou URAI, which uses the same table) after IS-GPS-200 20.3.3.3.1.3, and
// Galileo SISA after the OS SIS ICD 5.1.12. The metres are what RINEX
// navigation files carry in "SV accuracy", so an ephemeris read from RINEX,
// UBX or RTCM 3 has the same value and re-encodes to the same index.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

namespace dualheading::io {

// URA index N -> nominal URA X [m]: 2^(1 + N/2) for N <= 6, 2^(N - 2) for
// 6 <= N < 15, rounded to 0.1 m as RINEX writes them (2.8, 5.7, 11.3). N = 15
// means no accuracy prediction; it gives 8192 (the next power, "use at own
// risk"). Indices outside 0..15 are clamped.
inline double GpsUraMetres(int index) {
  static constexpr std::array<double, 16> kNominal = {2.0,    2.8,    4.0,    5.7,   8.0,   11.3,
                                                      16.0,   32.0,   64.0,   128.0, 256.0, 512.0,
                                                      1024.0, 2048.0, 4096.0, 8192.0};
  return kNominal[static_cast<std::size_t>(std::clamp(index, 0, 15))];
}

// Smallest URA index whose nominal value is at least `metres` (15 above
// 4096 m, for NaN and for negative values).
inline int GpsUraIndex(double metres) {
  if (!(metres >= 0.0)) return 15;
  for (int i = 0; i < 15; ++i)
    if (metres <= GpsUraMetres(i) + 1e-9) return i;
  return 15;
}

// SISA index -> metres: 0-49: 1 cm steps from 0, 50-74: 2 cm from 0.5 m,
// 75-99: 4 cm from 1 m, 100-125: 16 cm from 2 m (to 6 m). 126-254 are spare
// and 255 is "no accuracy prediction available": both -1, as RINEX writes NAPA.
inline double GalileoSisaMetres(int index) {
  if (index < 0) return -1.0;
  if (index < 50) return 0.01 * index;
  if (index < 75) return 0.5 + 0.02 * (index - 50);
  if (index < 100) return 1.0 + 0.04 * (index - 75);
  if (index < 126) return 2.0 + 0.16 * (index - 100);
  return -1.0;
}

// Nearest SISA index of `metres` (255 for negative values, NaN and above 6 m).
inline int GalileoSisaIndex(double metres) {
  const double m = metres;
  if (!(m >= 0.0)) return 255;
  if (m < 0.5) return static_cast<int>(std::lround(m / 0.01));
  if (m < 1.0) return 50 + static_cast<int>(std::lround((m - 0.5) / 0.02));
  if (m < 2.0) return 75 + static_cast<int>(std::lround((m - 1.0) / 0.04));
  if (m <= 6.0 + 1e-9) return 100 + static_cast<int>(std::lround((m - 2.0) / 0.16));
  return 255;
}

}  // namespace dualheading::io
