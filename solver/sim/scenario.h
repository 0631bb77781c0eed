// Scenario: the simulated run's description (io::Scenario, a value type read
// from JSON by io/json/scenario_json.h) and the platform pose it implies over time.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <map>
#include <vector>

#include "dualheading/io/angles.h"
#include "dualheading/io/constants.h"
#include "dualheading/io/scenario.h"

namespace dualheading::solver {

using Scenario = io::Scenario;

// Antenna-axis heading (clockwise from north) and pitch at `t_s` seconds after
// the start, mounting offset included. Vehicle motion needs its trajectory:
// see VehiclePose in solver/sim/trajectory.h (here it gives the initial pose).
struct ScenarioPose {
  double heading_deg = 0.0;  // [0, 360)
  double pitch_deg = 0.0;
};

inline ScenarioPose PoseAt(const Scenario& s, double t_s) {
  const auto& m = s.motion;
  double h = m.heading_deg, p = m.pitch_deg;
  switch (m.kind) {
    case io::ScenarioMotion::Kind::kTurntable:
      h += m.rate_dps * t_s;
      break;
    case io::ScenarioMotion::Kind::kSway: {
      const double w = 2.0 * io::kPi * t_s / m.period_s;
      h += m.heading_amplitude_deg * std::sin(w);
      p += m.pitch_amplitude_deg * std::sin(w);
      break;
    }
    default:
      break;
  }
  return {io::Wrap360_deg(h + s.mounting_yaw_deg), p + s.mounting_pitch_deg};
}

// Baseline rover - base [m] in ENU for a pose: R(heading, pitch) [0, L, 0].
inline Eigen::Vector3d BaselineEnu(double length_m, const ScenarioPose& pose) {
  const double y = pose.heading_deg * io::kDegToRad, p = pose.pitch_deg * io::kDegToRad;
  return length_m *
         Eigen::Vector3d(std::cos(p) * std::sin(y), std::cos(p) * std::cos(y), std::sin(p));
}

// Default signals per system: GPS L1 C/A, L2 P(Y), L5 Q; Galileo E1 C, E5a Q,
// E5b Q; BeiDou B1I, B2I, B3I; QZSS L1 C/A, L2C(L), L5 Q.
inline std::map<io::GnssSystem, std::vector<io::Signal>> DefaultScenarioSignals() {
  using io::GnssSystem;
  using io::Signal;
  return {{GnssSystem::kGps, {Signal{'1', 'C'}, Signal{'2', 'W'}, Signal{'5', 'Q'}}},
          {GnssSystem::kGalileo, {Signal{'1', 'C'}, Signal{'5', 'Q'}, Signal{'7', 'Q'}}},
          {GnssSystem::kBeidou, {Signal{'2', 'I'}, Signal{'7', 'I'}, Signal{'6', 'I'}}},
          {GnssSystem::kQzss, {Signal{'1', 'C'}, Signal{'2', 'L'}, Signal{'5', 'Q'}}}};
}

}  // namespace dualheading::solver
