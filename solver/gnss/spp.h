// SppSolver: single-point positioning from one receiver's code pseudoranges
// (position and one clock bias per system) and Doppler (velocity and clock
// drift) with broadcast ephemerides, Klobuchar ionosphere and Saastamoinen
// troposphere. The clock bias tells when the receiver actually sampled.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dualheading/io/gnss_time.h"
#include "dualheading/io/nav_data.h"
#include "dualheading/io/obs_epoch.h"
#include "dualheading/io/sat_id.h"
#include "dualheading/solver/gnss/ephemeris_store.h"

namespace dualheading::solver {

struct SppSolution {
  bool valid = false;
  io::GnssTime time;  // the epoch's receiver time tag
  Eigen::Vector3d position_ecef_m = Eigen::Vector3d::Zero();
  // Receiver clock bias [s] per system used (each system's clock absorbs its
  // inter-system bias). The true sampling instant is time - bias (of GPS, or
  // of the first system used when there is no GPS).
  std::map<io::GnssSystem, double> clock_bias_s;
  // GPS clock bias if GPS was used, else that of the first system in
  // clock_bias_s; 0 when there is none.
  double ReceiverClockBias_s() const;

  Eigen::Vector3d velocity_ecef_mps = Eigen::Vector3d::Zero();
  bool velocity_valid = false;
  double clock_drift_sps = 0.0;  // receiver clock drift [s/s], from Doppler

  int num_sats = 0;             // satellites in the final position fit
  double residual_rms_m = 0.0;  // RMS of the final code residuals
  double velocity_residual_rms_mps = 0.0;
  int iterations = 0;  // Gauss-Newton iterations, all passes
  double gdop = 0.0;
  double pdop = 0.0;
  double hdop = 0.0;  // horizontal (east, north) part of pdop
  std::vector<io::SatId> used;
  std::vector<io::SatId> rejected;  // no ephemeris, below mask, outliers
  // Orbit of every satellite with a code observation and an ephemeris, at
  // its transmit time (GPST) as computed here, in the epoch's satellite
  // order: DD formation reuses them instead of evaluating the orbits again.
  struct SatelliteState {
    io::SatId sat;
    io::GnssTime time;
    SatState state;
  };
  std::vector<SatelliteState> sat_states;
  std::string message;  // why invalid; what was rejected and why
};

// Satellite state at a transmit time (GPST); nullopt when unavailable. Lets
// the solver run on any orbit source; EphemerisStore::Compute is the default.
// States with a velocity are moved over the satellite clock bias (< 1 ms)
// with it rather than evaluated twice.
using SatStateFunction =
    std::function<std::optional<SatState>(const io::SatId&, const io::GnssTime&)>;

class SppSolver {
 public:
  struct Options {
    // Satellites below this elevation are dropped once a first position
    // exists (elevation is meaningless from the Earth's centre).
    double elevation_mask_deg = 10.0;
    // Systems used; each gets its own receiver clock unknown.
    std::vector<io::GnssSystem> systems = {io::GnssSystem::kGps, io::GnssSystem::kGalileo,
                                           io::GnssSystem::kBeidou, io::GnssSystem::kQzss};
    // RINEX band digit of the single-frequency code per system: the first
    // signal of that band with a pseudorange is used (GPS/Galileo/QZSS L1/E1,
    // BeiDou B1I, GLONASS G1).
    std::map<io::GnssSystem, char> band = {{io::GnssSystem::kGps, '1'},
                                           {io::GnssSystem::kGalileo, '1'},
                                           {io::GnssSystem::kQzss, '1'},
                                           {io::GnssSystem::kBeidou, '2'},
                                           {io::GnssSystem::kGlonass, '1'}};
    // Gauss-Newton iterations per pass (the coarse pass from the Earth's
    // centre and each pass after removing an outlier get this many each).
    int max_iterations = 10;
    // A post-fit code residual larger than this [m] marks the worst
    // satellite as an outlier; it is removed and the fit repeated.
    double outlier_threshold_m = 30.0;
    bool klobuchar = true;    // apply the broadcast Klobuchar ionosphere
    bool troposphere = true;  // apply Saastamoinen with a standard atmosphere
    // Code noise model sigma^2 = a^2 + b^2 / sin^2(elevation) [m].
    double code_sigma_a_m = 0.3;
    double code_sigma_b_m = 0.3;
    // Doppler range-rate noise at zenith [m/s], scaled like the code noise.
    double doppler_sigma_mps = 0.05;
    // A post-fit range-rate residual above this [m/s] removes the worst
    // satellite from the velocity fit.
    double doppler_outlier_threshold_mps = 1.0;
    // Solutions with a worse geometry are marked invalid.
    double max_gdop = 30.0;

    bool IsValid(std::string* error) const;
  };

  SppSolver();  // default Options
  explicit SppSolver(const Options& options);

  // Solves one epoch. `initial_ecef_m` (e.g. the previous solution) only
  // speeds up convergence; without it the iteration starts at the Earth's centre.
  SppSolution Solve(const io::ObsEpoch& epoch, const EphemerisStore& ephemeris,
                    const Eigen::Vector3d* initial_ecef_m = nullptr) const;
  // The same with any satellite-state source and ionosphere parameters.
  SppSolution Solve(const io::ObsEpoch& epoch, const SatStateFunction& sat_state,
                    const io::KlobucharParams& klobuchar,
                    const Eigen::Vector3d* initial_ecef_m = nullptr) const;

  // The receiver clock biases alone, the antenna's position being known to
  // metres (the other antenna of a short baseline, a survey): the
  // observations, corrections, weights, mask and residual test of Solve with
  // the position fixed, which makes it a weighted mean per system instead of
  // an iteration. A position error d moves each clock by at most |d| / c
  // (3.3 ns per metre). The solution's position is the one given; no
  // velocity, clock drift or DOP (velocity_valid false, gdop 0).
  // `nearby_orbits` (may be null): the orbits of the other antenna's solution
  // of the same epoch (SppSolution::sat_states), moved with their velocity
  // when within 1 ms instead of evaluating the ephemeris again.
  SppSolution SolveClock(
      const io::ObsEpoch& epoch, const EphemerisStore& ephemeris,
      const Eigen::Vector3d& position_ecef_m,
      const std::vector<SppSolution::SatelliteState>* nearby_orbits = nullptr) const;
  SppSolution SolveClock(
      const io::ObsEpoch& epoch, const SatStateFunction& sat_state,
      const io::KlobucharParams& klobuchar, const Eigen::Vector3d& position_ecef_m,
      const std::vector<SppSolution::SatelliteState>* nearby_orbits = nullptr) const;

  const Options& options() const { return options_; }

  // Satellite clock correction [s] for a user of `band` on `system`: the
  // broadcast clock (incl. relativity) minus the band's group delay per the
  // ICDs (GPS L1 C/A: dt_sv - T_GD; Galileo E1: dt_sv - BGD; BeiDou B1I:
  // dt_sv - T_GD1). Bands without a broadcast group delay get none.
  static double SatelliteClockForBand_s(io::GnssSystem system, char band, const SatState& state);

 private:
  Options options_;
};

}  // namespace dualheading::solver
