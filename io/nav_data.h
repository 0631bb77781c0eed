// Broadcast navigation records as the formats carry them (Keplerian for
// GPS/QZSS/Galileo/BeiDou, state vectors for GLONASS), and ionosphere
// parameters. Computing positions from them is the solver's job.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "dualheading/io/gnss_time.h"
#include "dualheading/io/sat_id.h"

namespace dualheading::io {

enum class NavMessageType { kGpsLnav, kQzssLnav, kGalileoInav, kGalileoFnav, kBeidouD1, kBeidouD2 };

// Keplerian broadcast ephemeris. Angles in radians (semicircles converted),
// times as GnssTime; the original week/seconds fields are kept for checks.
struct KeplerEphemeris {
  SatId sat;
  NavMessageType type = NavMessageType::kGpsLnav;
  GnssTime toc;  // clock reference time
  GnssTime toe;  // ephemeris reference time
  GnssTime transmission_time;
  double af0_s = 0, af1_sps = 0, af2_sps2 = 0;
  double sqrt_a_sqrtm = 0, e = 0, i0_rad = 0, omega0_rad = 0, omega_rad = 0, m0_rad = 0;
  double delta_n_radps = 0, omega_dot_radps = 0, idot_radps = 0;
  double cuc_rad = 0, cus_rad = 0, crc_m = 0, crs_m = 0, cic_rad = 0, cis_rad = 0;
  // GPS: TGD; Galileo: BGD E1/E5a, BGD E1/E5b; BeiDou: TGD1 (B1I), TGD2 (B2I).
  std::array<double, 2> group_delay_s = {0.0, 0.0};
  int iode = 0, iodc = 0;
  int health = 0;             // 0 = healthy (system specific bits, see readers)
  double accuracy_m = 0.0;    // URA / SISA
  double fit_interval_h = 4;  // validity half-width is fit_interval_h / 2
  // Galileo: the RINEX "data sources" bits (0/2 I/NAV, 1 F/NAV, 8/9 clock
  // for E1,E5a / E1,E5b). Other systems: 0. Galileo and BeiDou messages carry
  // no fit interval: readers set fit_interval_h = 0 and the store applies its
  // own validity limit.
  int data_sources = 0;
};

// GLONASS broadcast state vector in PZ-90 at toe (UTC(SU) based, stored as GPST).
struct GlonassEphemeris {
  SatId sat;
  GnssTime toe;
  std::array<double, 3> position_m{}, velocity_mps{}, acceleration_mps2{};
  double tau_n_s = 0;  // -clock bias
  double gamma_n = 0;  // relative frequency bias
  int frequency_k = 0;
  int health = 0;
};

// Klobuchar parameters (GPS LNAV) from the navigation file header.
struct KlobucharParams {
  std::array<double, 4> alpha{};  // s, s/semicircle, s/semicircle^2, s/semicircle^3
  std::array<double, 4> beta{};   // s, s/semicircle, ...
  bool valid = false;
};

struct NavData {
  std::vector<KeplerEphemeris> kepler;
  std::vector<GlonassEphemeris> glonass;
  KlobucharParams klobuchar;
  int leap_seconds = -1;  // from the header, -1 if absent
  // Numbers that could not be read in fields nobody uses (spares), tolerated
  // without a warning; records with a bad used field are dropped and warned.
  int ignored_bad_fields = 0;
};

}  // namespace dualheading::io
