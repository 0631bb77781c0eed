// Scenario: the description of one simulated dual-antenna GNSS run (platform,
// motion, receivers, errors, events), as read from JSON by io/scenario_json.h
// and turned into observations by solver::GnssSimulator. A plain value type in
// io so that the JSON reader needs nothing from the solver layer;
// solver/scenario.h re-exports it with the pose functions.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "io/gnss_time.h"
#include "io/sat_id.h"
#include "io/signal.h"

namespace dualheading::io {

// Which antenna/receiver an event applies to.
enum class ScenarioReceiver { kBase, kRover, kBoth };

struct ScenarioMotion {
  enum class Kind { kStatic, kTurntable, kSway, kVehicle };
  Kind kind = Kind::kStatic;
  // Heading (clockwise from north) and pitch of the antenna baseline at t = 0
  // (static: always), before the mounting offset is applied.
  double heading_deg = 0.0;
  double pitch_deg = 0.0;
  // Turntable: constant yaw rate, positive clockwise seen from above.
  double rate_dps = 0.0;
  // Sway: heading(t) = heading + A_h sin(2 pi t / T), pitch likewise.
  double heading_amplitude_deg = 0.0;
  double pitch_amplitude_deg = 0.0;
  double period_s = 10.0;
};

// One receiver's free-running clock: dt_r(T) = offset + drift (T - start).
struct ScenarioClock {
  double offset_s = 0.0;
  double drift_sps = 0.0;
};

// A cycle slip: from `time_s` (seconds after the start) on, the ambiguity of
// `sat` on `signal` (every signal when unset) changes by `cycles`; with
// `flagged` the receiver sets LLI bit 0 on the first epoch it reports after it.
struct ScenarioSlip {
  ScenarioReceiver receiver = ScenarioReceiver::kRover;
  SatId sat;
  std::optional<Signal> signal;
  double time_s = 0.0;
  int cycles = 1;
  bool flagged = true;
};

// Half-cycle ambiguity window [start_s, end_s): LLI bit 1 set and the phase
// off by half a cycle, on every signal of `sat`.
struct ScenarioHalfCycle {
  ScenarioReceiver receiver = ScenarioReceiver::kRover;
  SatId sat;
  double start_s = 0.0;
  double end_s = 0.0;
};

// A receiver reports no epochs in [start_s, end_s).
struct ScenarioOutage {
  ScenarioReceiver receiver = ScenarioReceiver::kBoth;
  double start_s = 0.0;
  double end_s = 0.0;
};

// Sky sector hidden from both antennas (e.g. a building): satellites with
// azimuth in [azimuth_min_deg, azimuth_max_deg] (wrapping through north when
// min > max) and elevation below elevation_max_deg are not tracked.
struct ScenarioBlockage {
  double azimuth_min_deg = 0.0;
  double azimuth_max_deg = 0.0;
  double elevation_max_deg = 90.0;
};

struct ScenarioNoise {
  // Zenith sigmas of the undifferenced observations; sigma(el) = sigma / sin(el).
  double phase_sigma_m = 0.003;
  double code_sigma_m = 0.3;
  double doppler_sigma_hz = 0.05;
  // Multipath: first-order Gauss-Markov error per antenna, satellite and
  // signal with stationary sigma (at zenith, scaled by 1 / sin(el)) and
  // correlation time; 0 sigma switches it off.
  double multipath_code_sigma_m = 0.0;
  double multipath_phase_sigma_m = 0.0;
  double multipath_correlation_s = 30.0;
};

struct Scenario {
  // Base antenna position (WGS84) at the start; the rover antenna sits at
  // base + R(heading, pitch) [0, L, 0] in ENU.
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double height_m = 0.0;
  double baseline_length_m = 1.0;
  // Mounting offset of the antenna axis from the vehicle axis: the antenna
  // heading is vehicle heading + mounting_yaw_deg (pitch likewise).
  double mounting_yaw_deg = 0.0;
  double mounting_pitch_deg = 0.0;
  ScenarioMotion motion;

  GnssTime start;  // nominal time tag of the first epoch (GPST)
  double duration_s = 60.0;
  double rate_hz = 1.0;

  ScenarioClock base_clock{3e-4, 1e-8};
  ScenarioClock rover_clock{-4e-4, -1e-8};
  ScenarioNoise noise;
  bool ionosphere = true;   // Klobuchar from the nav file, scaled by (f_L1/f)^2
  bool troposphere = true;  // Saastamoinen, standard atmosphere
  double elevation_mask_deg = 10.0;

  std::vector<ScenarioSlip> slips;
  std::vector<ScenarioHalfCycle> half_cycles;
  std::vector<ScenarioOutage> outages;
  std::vector<ScenarioBlockage> blockages;

  // Systems and signals simulated; empty = every system among G/E/C/J that
  // the nav file has ephemerides for, with the default signals per system.
  std::map<GnssSystem, std::vector<Signal>> signals;
  std::uint64_t seed = 1;
};

}  // namespace dualheading::io
