// DdSimulator: synthetic carrier-phase (and code) double-difference systems of
// one epoch with a known baseline and known integers, for tests and
// benchmarks of the heading search. The noise model matches the real DD
// builder's documented one:
//   undifferenced phase sigma  s(el) = sigma0 / sin(el)   (per receiver),
//   single difference variance s_SD^2(el) = 2 s(el)^2,
//   DD covariance per group    Q = diag(s_SD,k^2) + s_SD,ref^2 11^T  [cycles^2].
// GLONASS satellites on G1/G2 get their channel's wavelength (FDMA): a row is
// in cycles of its own satellite, the reference's noise enters it scaled by
// lambda_ref / lambda_k, as DoubleDifferencer forms them (s v v^T above).
// The noise is drawn per receiver and satellite and then differenced, so the
// correlation of the DD rows comes from the differencing itself (a test checks
// that it matches Q).
#pragma once

#include <Eigen/Core>
#include <random>
#include <vector>

#include "dualheading/io/constants.h"
#include "dualheading/io/sat_id.h"
#include "dualheading/solver/dd/dd_system.h"

namespace dualheading::solver {

// One simulated satellite seen from the (short-baseline) site.
struct SimSatellite {
  io::SatId sat;
  double azimuth_rad = 0.0;    // clockwise from north
  double elevation_rad = 0.0;  // above the local horizon
  int glonass_k = 0;           // GLONASS frequency channel (-7..6)
};

// One carrier the simulated receivers track on every satellite.
struct SimCarrier {
  io::Signal signal{'1', 'C'};
  double wavelength_m = 0.0;
};

class DdSimulator {
 public:
  struct Options {
    // Carriers; each (system, carrier) pair forms one DD group with its own
    // reference satellite (the highest one). Default GPS L1 C/A.
    std::vector<SimCarrier> carriers = {
        SimCarrier{io::Signal{'1', 'C'}, io::kSpeedOfLight_mps / io::kFreqGpsL1_hz}};
    // Zenith sigma0 of undifferenced carrier phase [m].
    double phase_sigma_m = 0.003;
    // Zenith sigma0 of undifferenced pseudorange [m]; <= 0 leaves dd_code_m NaN.
    double code_sigma_m = 0.3;
    // DD integers are drawn uniformly from [-max_ambiguity, max_ambiguity].
    int max_ambiguity_cycles = 50;
    // false: noise-free observations (the covariance is still the model's).
    bool add_noise = true;
  };

  struct Result {
    DdSystem system;
    Eigen::VectorXd true_integers;  // N per row [cycles]
    Eigen::Vector3d b_enu_m = Eigen::Vector3d::Zero();
  };

  // n GPS satellites (PRN 1..n) at random azimuth and at elevations drawn
  // uniformly in sin(el) above the mask, the way a sky of satellites looks.
  static std::vector<SimSatellite> RandomSky(int num_satellites, double elevation_mask_deg,
                                             std::mt19937& rng);
  // Baseline of `length_m` pointing to heading (clockwise from north) and pitch.
  static Eigen::Vector3d Baseline(double length_m, double heading_deg, double pitch_deg);
  // The DD system of `sky` for baseline b (rover - base, ENU). Needs at least
  // two satellites per system; systems with fewer contribute no rows.
  static Result Simulate(const std::vector<SimSatellite>& sky, const Eigen::Vector3d& b_enu_m,
                         const Options& options, std::mt19937& rng);

  static double GpsL1Wavelength_m();
  static double GpsL2Wavelength_m();
};

}  // namespace dualheading::solver
