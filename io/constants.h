// Physical and system constants, in one place (IS-GPS-200, Galileo OS SIS ICD,
// BeiDou ICD B1I, GLONASS ICD). Units are in the names.
#pragma once

namespace dualheading::io {

inline constexpr double kSpeedOfLight_mps = 299792458.0;
inline constexpr double kPi = 3.1415926535897932;  // IS-GPS-200 value of pi.
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

// WGS84 ellipsoid.
inline constexpr double kWgs84SemiMajor_m = 6378137.0;
inline constexpr double kWgs84Flattening = 1.0 / 298.257223563;

// Earth rotation rate and gravitational constants used by each system's ICD.
inline constexpr double kOmegaEarthGps_radps = 7.2921151467e-5;
inline constexpr double kOmegaEarthBds_radps = 7.292115e-5;
inline constexpr double kOmegaEarthGlo_radps = 7.292115e-5;
inline constexpr double kGmGps_m3ps2 = 3.986005e14;
inline constexpr double kGmGal_m3ps2 = 3.986004418e14;
inline constexpr double kGmBds_m3ps2 = 3.986004418e14;
inline constexpr double kGmGlo_m3ps2 = 3.9860044e14;
inline constexpr double kGloSemiMajor_m = 6378136.0;
inline constexpr double kGloJ2 = 1.0826257e-3;
// Relativistic clock correction constant F = -2 sqrt(mu) / c^2 [s / sqrt(m)].
inline constexpr double kRelativisticF_spsqrtm = -4.442807633e-10;

// Carrier frequencies [Hz].
inline constexpr double kFreqGpsL1_hz = 1575.42e6;
inline constexpr double kFreqGpsL2_hz = 1227.60e6;
inline constexpr double kFreqGpsL5_hz = 1176.45e6;
inline constexpr double kFreqGalE6_hz = 1278.75e6;
inline constexpr double kFreqGalE5b_hz = 1207.14e6;
inline constexpr double kFreqGalE5_hz = 1191.795e6;
inline constexpr double kFreqBdsB1I_hz = 1561.098e6;
inline constexpr double kFreqBdsB3I_hz = 1268.52e6;
inline constexpr double kFreqGloG1_hz = 1602.0e6;
inline constexpr double kFreqGloG1Step_hz = 0.5625e6;
inline constexpr double kFreqGloG2_hz = 1246.0e6;
inline constexpr double kFreqGloG2Step_hz = 0.4375e6;
inline constexpr double kFreqGloG3_hz = 1202.025e6;

// Time-scale offsets.
inline constexpr int kGalileoWeekOffset = 1024;   // GST week 0 = GPS week 1024.
inline constexpr int kBeidouWeekOffset = 1356;    // BDT week 0 = GPS week 1356.
inline constexpr double kBdtMinusGpst_s = -14.0;  // BDT = GPST - 14 s.
inline constexpr double kSecondsPerWeek = 604800.0;
inline constexpr double kSecondsPerDay = 86400.0;

// Standard gravity (CGPM 1901), for simulated accelerometers.
inline constexpr double kStandardGravity_mps2 = 9.80665;

}  // namespace dualheading::io
