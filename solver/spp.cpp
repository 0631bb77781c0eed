// Single-point positioning: weighted Gauss-Newton on code pseudoranges with
// one clock per system, residual-test outlier removal, then a linear
// least-squares velocity and clock drift from Doppler.
#include "solver/spp.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "io/constants.h"
#include "io/signal.h"
#include "solver/atmosphere.h"
#include "solver/geodesy.h"

namespace dualheading::solver {
namespace {

constexpr double kC = io::kSpeedOfLight_mps;
// Position updates below this end the coarse pass (no mask, no corrections).
constexpr double kCoarseDone_m = 1.0e3;
// Position updates below this end a Gauss-Newton pass.
constexpr double kConverged_m = 1.0e-4;
// Heights [m] outside which a solution is rejected as implausible.
constexpr double kMinHeight_m = -5.0e3;
constexpr double kMaxHeight_m = 1.0e6;

double OmegaEarth_radps(io::GnssSystem system) {
  switch (system) {
    case io::GnssSystem::kBeidou:
      return io::kOmegaEarthBds_radps;
    case io::GnssSystem::kGlonass:
      return io::kOmegaEarthGlo_radps;
    default:
      return io::kOmegaEarthGps_radps;
  }
}

// One satellite's observation and orbit, fixed for the epoch.
struct Candidate {
  io::SatId sat;
  char band = '1';
  double pseudorange_m = 0.0;
  double doppler_hz = io::kMissing;
  double frequency_hz = 0.0;
  SatState state;
  double sat_clock_s = 0.0;  // incl. relativity and the band's group delay
  double omega_radps = 0.0;
  // Geometry at the latest receiver estimate.
  Eigen::Vector3d sat_pos_m = Eigen::Vector3d::Zero();  // rotated to the reception frame
  Eigen::Vector3d los = Eigen::Vector3d::Zero();        // unit, receiver -> satellite
  double range_m = 0.0;
  AzEl azel;
  double residual_m = 0.0;
  double variance_m2 = 1.0;
};

std::string Fmt(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

void AppendMessage(std::string* message, const std::string& text) {
  if (text.empty()) return;
  if (!message->empty()) *message += "; ";
  *message += text;
}

}  // namespace

double SppSolution::ReceiverClockBias_s() const {
  const auto gps = clock_bias_s.find(io::GnssSystem::kGps);
  if (gps != clock_bias_s.end()) return gps->second;
  return clock_bias_s.empty() ? 0.0 : clock_bias_s.begin()->second;
}

bool SppSolver::Options::IsValid(std::string* error) const {
  auto fail = [error](const std::string& text) {
    if (error) *error = text;
    return false;
  };
  if (!(elevation_mask_deg >= -90.0 && elevation_mask_deg < 90.0))
    return fail("elevation_mask_deg must lie in [-90, 90)");
  if (systems.empty()) return fail("systems is empty");
  for (const auto system : systems) {
    const auto it = band.find(system);
    if (it == band.end()) return fail("no band given for " + io::SystemName(system));
    if (system != io::GnssSystem::kGlonass && !io::CarrierFrequency_hz(system, it->second))
      return fail(std::string("band ") + it->second + " is not defined for " +
                  io::SystemName(system));
  }
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(outlier_threshold_m > 0.0)) return fail("outlier_threshold_m must be > 0");
  if (!(code_sigma_a_m >= 0.0 && code_sigma_b_m >= 0.0 && code_sigma_a_m + code_sigma_b_m > 0.0))
    return fail("code sigmas must be >= 0 and not both 0");
  if (!(doppler_sigma_mps > 0.0)) return fail("doppler_sigma_mps must be > 0");
  if (!(doppler_outlier_threshold_mps > 0.0))
    return fail("doppler_outlier_threshold_mps must be > 0");
  if (!(max_gdop > 0.0)) return fail("max_gdop must be > 0");
  return true;
}

SppSolver::SppSolver() : options_() {}
SppSolver::SppSolver(const Options& options) : options_(options) {}

double SppSolver::SatelliteClockForBand_s(io::GnssSystem system, char band, const SatState& state) {
  const double f1 = io::kFreqGpsL1_hz;
  auto gamma = [f1](double f) { return (f1 / f) * (f1 / f); };
  double group_delay_s = 0.0;
  switch (system) {
    case io::GnssSystem::kGps:
    case io::GnssSystem::kQzss:
      // IS-GPS-200 20.3.3.3.3.2: (dt_sv)_L1 = dt_sv - T_GD, (dt_sv)_L2 = dt_sv - gamma T_GD.
      if (band == '1') group_delay_s = state.group_delay_s[0];
      if (band == '2') group_delay_s = gamma(io::kFreqGpsL2_hz) * state.group_delay_s[0];
      break;
    case io::GnssSystem::kGalileo: {
      // OS SIS ICD 5.1.5: dt(E1) = dt - BGD(E1,E5x). The I/NAV clock pairs
      // with BGD(E1,E5b) (index 1), the F/NAV clock with BGD(E1,E5a); SatState
      // does not say which record it came from, so E1 takes E5b unless it is 0.
      const double bgd_e5a = state.group_delay_s[0], bgd_e5b = state.group_delay_s[1];
      if (band == '1') group_delay_s = bgd_e5b != 0.0 ? bgd_e5b : bgd_e5a;
      if (band == '5') group_delay_s = gamma(io::kFreqGpsL5_hz) * bgd_e5a;
      if (band == '7') group_delay_s = gamma(io::kFreqGalE5b_hz) * bgd_e5b;
      break;
    }
    case io::GnssSystem::kBeidou:
      // BDS ICD B1I 5.2.4.10: the broadcast clock refers to B3I;
      // dt(B1I) = dt - T_GD1, dt(B2I) = dt - T_GD2.
      if (band == '2' || band == '1') group_delay_s = state.group_delay_s[0];
      if (band == '7') group_delay_s = state.group_delay_s[1];
      break;
    default:
      break;
  }
  return state.clock_bias_s - group_delay_s;
}

SppSolution SppSolver::Solve(const io::ObsEpoch& epoch, const EphemerisStore& ephemeris,
                             const Eigen::Vector3d* initial_ecef_m) const {
  const SatStateFunction sat_state = [&ephemeris](const io::SatId& sat, const io::GnssTime& t) {
    return ephemeris.Compute(sat, t);
  };
  return Solve(epoch, sat_state, ephemeris.klobuchar(), initial_ecef_m);
}

SppSolution SppSolver::Solve(const io::ObsEpoch& epoch, const SatStateFunction& sat_state,
                             const io::KlobucharParams& klobuchar,
                             const Eigen::Vector3d* initial_ecef_m) const {
  SppSolution sol;
  sol.time = epoch.time;
  std::string options_error;
  if (!options_.IsValid(&options_error)) {
    sol.message = "invalid options: " + options_error;
    return sol;
  }
  std::string notes;  // what was rejected and why
  auto reject = [&](const io::SatId& sat, const std::string& why) {
    sol.rejected.push_back(sat);
    AppendMessage(&notes, sat.ToString() + " " + why);
  };

  // Observations and satellite states. The satellite clock reading at
  // transmission is tag - P/c; its system time is that minus dt_sv.
  std::vector<Candidate> all;
  for (const auto& sat_obs : epoch.sats) {
    const auto system = sat_obs.sat.system;
    if (std::find(options_.systems.begin(), options_.systems.end(), system) ==
        options_.systems.end())
      continue;
    const char band = options_.band.at(system);
    const io::SignalObs* obs = nullptr;
    for (const auto& s : sat_obs.signals) {
      if (s.signal.band == band && s.HasPseudorange() && s.pseudorange_m > 0.0) {
        obs = &s;
        break;
      }
    }
    if (obs == nullptr) continue;  // satellite not tracked on this band
    Candidate c;
    c.sat = sat_obs.sat;
    c.band = band;
    c.pseudorange_m = obs->pseudorange_m;
    c.doppler_hz = obs->doppler_hz;
    const auto f = io::CarrierFrequency_hz(system, band, sat_obs.glonass_k);
    if (!f) {
      reject(c.sat, "has no carrier frequency");
      continue;
    }
    c.frequency_hz = *f;
    c.omega_radps = OmegaEarth_radps(system);
    const io::GnssTime t_sv = epoch.time - c.pseudorange_m / kC;
    auto state = sat_state(c.sat, t_sv);
    if (state) state = sat_state(c.sat, t_sv - state->clock_bias_s);
    if (!state) {
      reject(c.sat, "no ephemeris");
      continue;
    }
    c.state = *state;
    c.sat_clock_s = SatelliteClockForBand_s(system, band, c.state);
    all.push_back(c);
  }

  // Unknowns: x y z and one clock [m] per system.
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  if (initial_ecef_m != nullptr && initial_ecef_m->allFinite()) pos = *initial_ecef_m;
  std::map<io::GnssSystem, double> clock_m;
  std::vector<bool> active(all.size(), true);  // false once an outlier
  std::vector<int> rows;                       // indices into `all` in the last fit
  std::map<io::GnssSystem, int> column;        // clock column per system in the last fit
  const double mask_rad = options_.elevation_mask_deg * io::kDegToRad;
  const double sa2 = options_.code_sigma_a_m * options_.code_sigma_a_m;
  const double sb2 = options_.code_sigma_b_m * options_.code_sigma_b_m;
  bool fine = false;  // mask, corrections and weights on

  // Geometry, corrections and residual of every active candidate at `pos`.
  auto evaluate = [&]() {
    Geodetic geo;
    const bool on_earth = pos.norm() > 1.0e3;
    Eigen::Matrix3d r_enu_ecef = Eigen::Matrix3d::Identity();
    if (on_earth) {
      geo = GeodeticFromEcef(pos);
      r_enu_ecef = RotationEnuFromEcef(geo.lat_deg * io::kDegToRad, geo.lon_deg * io::kDegToRad);
    }
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (!active[i]) continue;
      Candidate& c = all[i];
      double tau_s = (c.state.position_ecef_m - pos).norm() / kC;
      for (int k = 0; k < 2; ++k) {
        c.sat_pos_m = RotateForSignalTravel(c.state.position_ecef_m, tau_s, c.omega_radps);
        tau_s = (c.sat_pos_m - pos).norm() / kC;
      }
      c.range_m = (c.sat_pos_m - pos).norm();
      c.los = (c.sat_pos_m - pos) / c.range_m;
      // From the Earth's centre there is no horizon: report zenith (see geodesy.h).
      c.azel = on_earth ? AzimuthElevationFromEnu(r_enu_ecef * c.los) : AzEl{0.0, io::kPi / 2.0};
      double corrections_m = 0.0;
      c.variance_m2 = 1.0;
      if (fine && on_earth) {
        const double lat = geo.lat_deg * io::kDegToRad, lon = geo.lon_deg * io::kDegToRad;
        if (options_.klobuchar) {
          const double scale =
              (io::kFreqGpsL1_hz / c.frequency_hz) * (io::kFreqGpsL1_hz / c.frequency_hz);
          corrections_m += scale * KlobucharDelayL1_m(klobuchar, epoch.time, lat, lon,
                                                      c.azel.azimuth_rad, c.azel.elevation_rad);
        }
        if (options_.troposphere)
          corrections_m += SaastamoinenDelay_m(lat, geo.h_m, c.azel.elevation_rad);
        const double s = std::max(std::sin(c.azel.elevation_rad), 0.05);
        c.variance_m2 = sa2 + sb2 / (s * s);
      }
      const auto clock = clock_m.find(c.sat.system);
      const double clock_term_m = clock == clock_m.end() ? 0.0 : clock->second;
      c.residual_m =
          c.pseudorange_m + kC * c.sat_clock_s - (c.range_m + clock_term_m + corrections_m);
    }
  };

  // Rows of the next fit: active candidates, above the mask in the fine pass.
  auto select_rows = [&]() {
    rows.clear();
    column.clear();
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (!active[i]) continue;
      if (fine && pos.norm() > 1.0e3 && all[i].azel.elevation_rad < mask_rad) continue;
      rows.push_back(static_cast<int>(i));
      if (!column.count(all[i].sat.system)) {
        const int next = 3 + static_cast<int>(column.size());
        column[all[i].sat.system] = next;
      }
    }
  };

  Eigen::MatrixXd design;  // unweighted, of the last fit
  // One Gauss-Newton pass; false (with a message) if it cannot be solved.
  auto gauss_newton = [&](std::string* why) {
    for (int it = 0; it < options_.max_iterations; ++it) {
      ++sol.iterations;
      evaluate();
      select_rows();
      const int n = static_cast<int>(rows.size());
      const int unknowns = 3 + static_cast<int>(column.size());
      if (n < unknowns) {
        *why = "too few satellites: " + std::to_string(n) + " for " + std::to_string(unknowns) +
               " unknowns (" + std::to_string(column.size()) + " systems)";
        return false;
      }
      design.setZero(n, unknowns);
      Eigen::VectorXd residual(n), sqrt_weight(n);
      for (int r = 0; r < n; ++r) {
        const Candidate& c = all[rows[r]];
        design.block<1, 3>(r, 0) = -c.los.transpose();
        design(r, column.at(c.sat.system)) = 1.0;
        residual(r) = c.residual_m;
        sqrt_weight(r) = 1.0 / std::sqrt(c.variance_m2);
      }
      const Eigen::MatrixXd a = sqrt_weight.asDiagonal() * design;
      const Eigen::VectorXd b = sqrt_weight.asDiagonal() * residual;
      Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
      if (qr.rank() < unknowns) {
        *why = "singular geometry";
        return false;
      }
      const Eigen::VectorXd dx = qr.solve(b);
      if (!dx.allFinite()) {
        *why = "non-finite update";
        return false;
      }
      pos += dx.head<3>();
      for (const auto& [system, col] : column) clock_m[system] += dx(col);
      const double step_m = dx.head<3>().norm();
      if (!fine) {
        if (step_m < kCoarseDone_m) fine = true;
        // The fine pass gets its own iteration budget.
        if (fine) it = -1;
        continue;
      }
      if (step_m < kConverged_m) {
        evaluate();
        return true;
      }
    }
    *why = "no convergence in " + std::to_string(options_.max_iterations) + " iterations";
    return false;
  };

  std::string why;
  for (;;) {
    if (!gauss_newton(&why)) {
      sol.message = why;
      AppendMessage(&sol.message, notes);
      sol.position_ecef_m = pos;
      return sol;
    }
    // Residual test on the satellites of the final fit.
    int worst = -1;
    for (const int i : rows)
      if (worst < 0 || std::abs(all[i].residual_m) > std::abs(all[worst].residual_m)) worst = i;
    const int unknowns = 3 + static_cast<int>(column.size());
    if (worst < 0 || std::abs(all[worst].residual_m) <= options_.outlier_threshold_m) break;
    // Removing a system's only satellite also removes its clock unknown.
    int same_system = 0;
    for (const int i : rows) same_system += all[i].sat.system == all[worst].sat.system;
    const int unknowns_after = unknowns - (same_system == 1 ? 1 : 0);
    if (static_cast<int>(rows.size()) - 1 < unknowns_after + 1) {
      sol.message = "residual " + Fmt("%.1f", all[worst].residual_m) + " m of " +
                    all[worst].sat.ToString() + " exceeds the outlier threshold and too few " +
                    "satellites remain to remove it";
      AppendMessage(&sol.message, notes);
      sol.position_ecef_m = pos;
      return sol;
    }
    active[worst] = false;
    reject(all[worst].sat, "outlier, residual " + Fmt("%.1f", all[worst].residual_m) + " m");
  }

  // Satellites below the mask in the final fit.
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (active[i] && std::find(rows.begin(), rows.end(), static_cast<int>(i)) == rows.end())
      reject(all[i].sat, "below mask (elevation " +
                             Fmt("%.1f", all[i].azel.elevation_rad * io::kRadToDeg) + " deg)");
  }

  sol.position_ecef_m = pos;
  for (const auto& [system, col] : column) sol.clock_bias_s[system] = clock_m[system] / kC;
  sol.num_sats = static_cast<int>(rows.size());
  double ss = 0.0;
  for (const int i : rows) {
    sol.used.push_back(all[i].sat);
    ss += all[i].residual_m * all[i].residual_m;
  }
  sol.residual_rms_m = std::sqrt(ss / std::max<int>(1, sol.num_sats));
  const Eigen::MatrixXd q = (design.transpose() * design).inverse();
  sol.gdop = std::sqrt(q.trace());
  sol.pdop = std::sqrt(q(0, 0) + q(1, 1) + q(2, 2));
  if (!(sol.gdop <= options_.max_gdop)) {
    sol.message = "GDOP " + Fmt("%.1f", sol.gdop) + " exceeds max_gdop";
    AppendMessage(&sol.message, notes);
    return sol;
  }
  // Pseudorange equations also have a far-away mirror solution; a vehicle
  // receiver is near the surface.
  const double height_m = GeodeticFromEcef(pos).h_m;
  if (!(height_m > kMinHeight_m && height_m < kMaxHeight_m)) {
    sol.message = "implausible height " + Fmt("%.0f", height_m) + " m";
    AppendMessage(&sol.message, notes);
    return sol;
  }
  sol.valid = true;
  sol.message = notes;

  // Velocity and clock drift: D = -range_rate / lambda, with
  // range_rate = e . (v_sat - v_rx) + c (drift_rx - drift_sat).
  std::vector<int> vrows;
  for (const int i : rows)
    if (all[i].doppler_hz == all[i].doppler_hz) vrows.push_back(i);
  std::string velocity_note;
  for (;;) {
    const int n = static_cast<int>(vrows.size());
    if (n < 4) {
      velocity_note = "velocity: " + std::to_string(n) + " Doppler measurements, need 4";
      break;
    }
    Eigen::MatrixXd h(n, 4);
    Eigen::VectorXd v(n), w(n);
    for (int r = 0; r < n; ++r) {
      const Candidate& c = all[vrows[r]];
      const double tau_s = c.range_m / kC;
      const Eigen::Vector3d sat_vel =
          RotateForSignalTravel(c.state.velocity_ecef_mps, tau_s, c.omega_radps);
      // Light time changes while the range changes: with X = R(w tau) s(t - tau) - r(t),
      // d|X|/dt = e.(R v_s - v_r) / k, k = 1 + e.(R v_s - w dR/da s) / c (2 mm/s at 800 m/s).
      const Eigen::Vector3d frame_rate(c.sat_pos_m.y(), -c.sat_pos_m.x(), 0.0);
      const double k = 1.0 + c.los.dot(sat_vel - c.omega_radps * frame_rate) / kC;
      const double wavelength_m = kC / c.frequency_hz;
      const double range_rate_mps = -wavelength_m * c.doppler_hz;
      h.block<1, 3>(r, 0) = -c.los.transpose() / k;
      h(r, 3) = 1.0;
      v(r) = range_rate_mps - c.los.dot(sat_vel) / k + kC * c.state.clock_drift_sps;
      const double s = std::max(std::sin(c.azel.elevation_rad), 0.05);
      w(r) = s / options_.doppler_sigma_mps;
    }
    const Eigen::VectorXd x = (w.asDiagonal() * h).colPivHouseholderQr().solve(w.asDiagonal() * v);
    const Eigen::VectorXd post = v - h * x;
    int worst = 0;
    for (int r = 1; r < n; ++r)
      if (std::abs(post(r)) > std::abs(post(worst))) worst = r;
    if (std::abs(post(worst)) > options_.doppler_outlier_threshold_mps) {
      if (n - 1 >= 5) {
        AppendMessage(&velocity_note, all[vrows[worst]].sat.ToString() +
                                          " Doppler outlier, residual " + Fmt("%.2f", post(worst)) +
                                          " m/s");
        vrows.erase(vrows.begin() + worst);
        continue;
      }
      velocity_note = "velocity: Doppler residual " + Fmt("%.2f", post(worst)) +
                      " m/s too large and too few satellites to remove it";
      break;
    }
    if (!x.allFinite()) {
      velocity_note = "velocity: singular geometry";
      break;
    }
    sol.velocity_ecef_mps = x.head<3>();
    sol.clock_drift_sps = x(3) / kC;
    sol.velocity_residual_rms_mps = std::sqrt(post.squaredNorm() / n);
    sol.velocity_valid = true;
    break;
  }
  AppendMessage(&sol.message, velocity_note);
  return sol;
}

}  // namespace dualheading::solver
