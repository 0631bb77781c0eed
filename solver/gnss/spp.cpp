// Single-point positioning: weighted Gauss-Newton on code pseudoranges with
// one clock per system, residual-test outlier removal, then a linear
// least-squares velocity and clock drift from Doppler.
#include "dualheading/solver/gnss/spp.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "dualheading/io/constants.h"
#include "dualheading/io/signal.h"
#include "dualheading/solver/gnss/atmosphere.h"
#include "dualheading/solver/gnss/geodesy.h"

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
  io::GnssTime state_time;   // transmit time (GPST) of `state`
  double sat_clock_s = 0.0;  // incl. relativity and the band's group delay
  double omega_radps = 0.0;
  // Geometry at the latest receiver estimate.
  Eigen::Vector3d sat_pos_m = Eigen::Vector3d::Zero();  // rotated to the reception frame
  Eigen::Vector3d los = Eigen::Vector3d::Zero();        // unit, receiver -> satellite
  double range_m = 0.0;
  AzEl azel;
  double residual_m = 0.0;
  double variance_m2 = 1.0;
  // Atmospheric delays [m] and the receiver position they were computed at.
  double corrections_m = 0.0;
  Eigen::Vector3d corrections_at_m = Eigen::Vector3d::Constant(io::kMissing);
};

// Delays and weights are recomputed only when the receiver estimate moved more
// than this since: they change by < 1 mm per metre, far below the code noise.
constexpr double kCorrectionsReuse_m = 1.0;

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

// Satellite states are moved in time with their velocity and clock drift over
// at most this much: the neglected acceleration term a dt^2 / 2 stays below
// 0.3 um (a < 0.6 m/s^2 for MEO/GEO orbits).
constexpr double kMaxPropagation_s = 1.0e-3;

SatState Propagate(const SatState& state, double dt_s) {
  SatState out = state;
  out.position_ecef_m += dt_s * state.velocity_ecef_mps;
  out.clock_bias_s += dt_s * state.clock_drift_sps;
  return out;
}

// The orbit of `sat` in `orbits` (null when none), searching on from *cursor:
// both lists are in the epoch's satellite order.
const SppSolution::SatelliteState* FindOrbit(const std::vector<SppSolution::SatelliteState>* orbits,
                                             const io::SatId& sat, std::size_t* cursor) {
  if (orbits == nullptr) return nullptr;
  for (std::size_t k = 0; k < orbits->size(); ++k) {
    const std::size_t i = (*cursor + k) % orbits->size();
    if ((*orbits)[i].sat == sat) {
      *cursor = i + 1;
      return &(*orbits)[i];
    }
  }
  return nullptr;
}

// Observations and satellite states. The satellite clock reading at
// transmission is tag - P/c; its system time is that minus dt_sv. `nearby`:
// orbits of the same epoch's satellites at nearby times (the other antenna's
// solution), reused when within kMaxPropagation_s; may be null.
template <typename Reject>
std::vector<Candidate> Candidates(const SppSolver::Options& options, const io::ObsEpoch& epoch,
                                  const SatStateFunction& sat_state,
                                  const std::vector<SppSolution::SatelliteState>* nearby,
                                  const Reject& reject) {
  std::size_t cursor = 0;
  std::vector<Candidate> all;
  all.reserve(epoch.sats.size());
  for (const auto& sat_obs : epoch.sats) {
    const auto system = sat_obs.sat.system;
    if (std::find(options.systems.begin(), options.systems.end(), system) == options.systems.end())
      continue;
    const char band = options.band.at(system);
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
    std::optional<SatState> state;
    const SppSolution::SatelliteState* near = FindOrbit(nearby, c.sat, &cursor);
    if (near != nullptr && std::abs(t_sv - near->time) < kMaxPropagation_s &&
        near->state.velocity_ecef_mps.squaredNorm() > 0.0) {
      c.state_time = t_sv - near->state.clock_bias_s;
      state = Propagate(near->state, c.state_time - near->time);
    } else {
      state = sat_state(c.sat, t_sv);
      if (state) {
        // The orbit at the system-time transmit instant: the clock bias (< 1 ms)
        // away, bridged with the velocity unless it is larger.
        c.state_time = t_sv - state->clock_bias_s;
        if (std::abs(state->clock_bias_s) < kMaxPropagation_s &&
            state->velocity_ecef_mps.squaredNorm() > 0.0)
          state = Propagate(*state, -state->clock_bias_s);
        else
          state = sat_state(c.sat, c.state_time);
      }
    }
    if (!state) {
      reject(c.sat, "no ephemeris");
      continue;
    }
    c.state = *state;
    c.sat_clock_s = SppSolver::SatelliteClockForBand_s(system, band, c.state);
    all.push_back(c);
  }
  return all;
}

// Geometry of `c` seen from `pos` (geodetic `geo`, rotation `r_enu_ecef`):
// range in the frame of reception, line of sight, azimuth/elevation and, when
// `fine`, the code variance; returns the atmospheric delays [m] (0 unless fine).
double EvaluateCandidate(const SppSolver::Options& options, const io::KlobucharParams& klobuchar,
                         const io::GnssTime& time, const Eigen::Vector3d& pos, const Geodetic& geo,
                         const Eigen::Matrix3d& r_enu_ecef, bool on_earth, bool fine,
                         Candidate* candidate) {
  Candidate& c = *candidate;
  double tau_s = (c.state.position_ecef_m - pos).norm() / kC;
  for (int k = 0; k < 2; ++k) {
    c.sat_pos_m = RotateForSignalTravel(c.state.position_ecef_m, tau_s, c.omega_radps);
    tau_s = (c.sat_pos_m - pos).norm() / kC;
  }
  c.range_m = (c.sat_pos_m - pos).norm();
  c.los = (c.sat_pos_m - pos) / c.range_m;
  // From the Earth's centre there is no horizon: report zenith (see geodesy.h).
  c.azel = on_earth ? AzimuthElevationFromEnu(r_enu_ecef * c.los) : AzEl{0.0, io::kPi / 2.0};
  if (fine && on_earth && (c.corrections_at_m - pos).norm() < kCorrectionsReuse_m)
    return c.corrections_m;  // with its variance_m2
  double corrections_m = 0.0;
  c.variance_m2 = 1.0;
  if (fine && on_earth) {
    c.corrections_at_m = pos;
    const double lat = geo.lat_deg * io::kDegToRad, lon = geo.lon_deg * io::kDegToRad;
    if (options.klobuchar) {
      const double scale =
          (io::kFreqGpsL1_hz / c.frequency_hz) * (io::kFreqGpsL1_hz / c.frequency_hz);
      corrections_m += scale * KlobucharDelayL1_m(klobuchar, time, lat, lon, c.azel.azimuth_rad,
                                                  c.azel.elevation_rad);
    }
    if (options.troposphere)
      corrections_m += SaastamoinenDelay_m(lat, geo.h_m, c.azel.elevation_rad);
    const double s = std::max(std::sin(c.azel.elevation_rad), 0.05);
    c.variance_m2 = options.code_sigma_a_m * options.code_sigma_a_m +
                    options.code_sigma_b_m * options.code_sigma_b_m / (s * s);
  }
  c.corrections_m = corrections_m;
  return corrections_m;
}

// Geometry, corrections and residual of every active candidate at `pos`.
void EvaluateActive(const SppSolver::Options& options, const io::KlobucharParams& klobuchar,
                    const io::GnssTime& time, const Eigen::Vector3d& pos, bool fine,
                    const std::vector<bool>& active,
                    const std::map<io::GnssSystem, double>& clock_m, std::vector<Candidate>* all) {
  Geodetic geo;
  const bool on_earth = pos.norm() > 1.0e3;
  Eigen::Matrix3d r_enu_ecef = Eigen::Matrix3d::Identity();
  if (on_earth) {
    geo = GeodeticFromEcef(pos);
    r_enu_ecef = RotationEnuFromEcef(geo.lat_deg * io::kDegToRad, geo.lon_deg * io::kDegToRad);
  }
  for (std::size_t i = 0; i < all->size(); ++i) {
    if (!active[i]) continue;
    Candidate& c = (*all)[i];
    const double corrections_m =
        EvaluateCandidate(options, klobuchar, time, pos, geo, r_enu_ecef, on_earth, fine, &c);
    const auto clock = clock_m.find(c.sat.system);
    const double clock_term_m = clock == clock_m.end() ? 0.0 : clock->second;
    c.residual_m =
        c.pseudorange_m + kC * c.sat_clock_s - (c.range_m + clock_term_m + corrections_m);
  }
}

// Rows of the next fit: active candidates, above the mask in the fine pass;
// a clock column per system in order of appearance.
void SelectRows(const std::vector<Candidate>& all, const std::vector<bool>& active, bool fine,
                const Eigen::Vector3d& pos, double mask_rad, std::vector<int>* rows,
                std::map<io::GnssSystem, int>* column) {
  rows->clear();
  column->clear();
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (!active[i]) continue;
    if (fine && pos.norm() > 1.0e3 && all[i].azel.elevation_rad < mask_rad) continue;
    rows->push_back(static_cast<int>(i));
    if (!column->count(all[i].sat.system)) {
      const int next = 3 + static_cast<int>(column->size());
      (*column)[all[i].sat.system] = next;
    }
  }
}

// The position fit's solution: position, clocks, used satellites, residual
// RMS, DOP (GDOP, PDOP, HDOP); false (with the message) for a GDOP above max_gdop or a height
// off the Earth's surface (the far-away mirror solution).
bool FinishPosition(const SppSolver::Options& options, const std::vector<Candidate>& all,
                    const std::vector<int>& rows, const std::map<io::GnssSystem, int>& column,
                    std::map<io::GnssSystem, double>& clock_m, const Eigen::MatrixXd& design,
                    const Eigen::Vector3d& pos, const std::string& notes, SppSolution* sol) {
  sol->position_ecef_m = pos;
  for (const auto& [system, col] : column) sol->clock_bias_s[system] = clock_m[system] / kC;
  sol->num_sats = static_cast<int>(rows.size());
  double ss = 0.0;
  for (const int i : rows) {
    sol->used.push_back(all[i].sat);
    ss += all[i].residual_m * all[i].residual_m;
  }
  sol->residual_rms_m = std::sqrt(ss / std::max<int>(1, sol->num_sats));
  const Eigen::MatrixXd q = (design.transpose() * design).inverse();
  sol->gdop = std::sqrt(q.trace());
  sol->pdop = std::sqrt(q(0, 0) + q(1, 1) + q(2, 2));
  if (!(sol->gdop <= options.max_gdop)) {
    sol->message = "GDOP " + Fmt("%.1f", sol->gdop) + " exceeds max_gdop";
    AppendMessage(&sol->message, notes);
    return false;
  }
  // Pseudorange equations also have a far-away mirror solution; a vehicle
  // receiver is near the surface.
  const Geodetic geodetic = GeodeticFromEcef(pos);
  const double height_m = geodetic.h_m;
  {
    const Eigen::Matrix3d r =
        RotationEnuFromEcef(geodetic.lat_deg * io::kDegToRad, geodetic.lon_deg * io::kDegToRad);
    const Eigen::Matrix3d q_enu = r * q.topLeftCorner<3, 3>() * r.transpose();
    sol->hdop = std::sqrt(q_enu(0, 0) + q_enu(1, 1));
  }
  if (!(height_m > kMinHeight_m && height_m < kMaxHeight_m)) {
    sol->message = "implausible height " + Fmt("%.0f", height_m) + " m";
    AppendMessage(&sol->message, notes);
    return false;
  }
  sol->valid = true;
  sol->message = notes;
  return true;
}

// Velocity and clock drift from the Doppler of the position fit's satellites
// `rows`: D = -range_rate / lambda, with range_rate = e . (v_sat - v_rx) +
// c (drift_rx - drift_sat). A Doppler outlier is removed while 5 remain.
// Returns why there is no velocity, or notes on removed outliers.
std::string SolveVelocity(const SppSolver::Options& options, const std::vector<Candidate>& all,
                          const std::vector<int>& rows, SppSolution* sol) {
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
      w(r) = s / options.doppler_sigma_mps;
    }
    const Eigen::VectorXd x = (w.asDiagonal() * h).colPivHouseholderQr().solve(w.asDiagonal() * v);
    const Eigen::VectorXd post = v - h * x;
    int worst = 0;
    for (int r = 1; r < n; ++r)
      if (std::abs(post(r)) > std::abs(post(worst))) worst = r;
    if (std::abs(post(worst)) > options.doppler_outlier_threshold_mps) {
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
    sol->velocity_ecef_mps = x.head<3>();
    sol->clock_drift_sps = x(3) / kC;
    sol->velocity_residual_rms_mps = std::sqrt(post.squaredNorm() / n);
    sol->velocity_valid = true;
    break;
  }
  return velocity_note;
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

  std::vector<Candidate> all = Candidates(options_, epoch, sat_state, nullptr, reject);
  sol.sat_states.reserve(all.size());
  for (const Candidate& c : all) sol.sat_states.push_back({c.sat, c.state_time, c.state});

  // Unknowns: x y z and one clock [m] per system.
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  if (initial_ecef_m != nullptr && initial_ecef_m->allFinite()) pos = *initial_ecef_m;
  std::map<io::GnssSystem, double> clock_m;
  std::vector<bool> active(all.size(), true);  // false once an outlier
  std::vector<int> rows;                       // indices into `all` in the last fit
  std::map<io::GnssSystem, int> column;        // clock column per system in the last fit
  const double mask_rad = options_.elevation_mask_deg * io::kDegToRad;
  // Mask, corrections and weights on. A start on the Earth (the previous
  // epoch's solution) skips the coarse pass from the Earth's centre.
  bool fine = pos.norm() > 1.0e6;

  auto evaluate = [&]() {
    EvaluateActive(options_, klobuchar, epoch.time, pos, fine, active, clock_m, &all);
  };
  auto select_rows = [&]() { SelectRows(all, active, fine, pos, mask_rad, &rows, &column); };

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

  if (!FinishPosition(options_, all, rows, column, clock_m, design, pos, notes, &sol)) return sol;

  AppendMessage(&sol.message, SolveVelocity(options_, all, rows, &sol));
  return sol;
}

SppSolution SppSolver::SolveClock(
    const io::ObsEpoch& epoch, const EphemerisStore& ephemeris,
    const Eigen::Vector3d& position_ecef_m,
    const std::vector<SppSolution::SatelliteState>* nearby_orbits) const {
  const SatStateFunction sat_state = [&ephemeris](const io::SatId& sat, const io::GnssTime& t) {
    return ephemeris.Compute(sat, t);
  };
  return SolveClock(epoch, sat_state, ephemeris.klobuchar(), position_ecef_m, nearby_orbits);
}

SppSolution SppSolver::SolveClock(
    const io::ObsEpoch& epoch, const SatStateFunction& sat_state,
    const io::KlobucharParams& klobuchar, const Eigen::Vector3d& position_ecef_m,
    const std::vector<SppSolution::SatelliteState>* nearby_orbits) const {
  SppSolution sol;
  sol.time = epoch.time;
  sol.position_ecef_m = position_ecef_m;
  std::string options_error;
  if (!options_.IsValid(&options_error)) {
    sol.message = "invalid options: " + options_error;
    return sol;
  }
  if (!position_ecef_m.allFinite() || position_ecef_m.norm() < 1.0e3) {
    sol.message = "clock fit needs a position on the Earth";
    return sol;
  }
  std::string notes;
  auto reject = [&](const io::SatId& sat, const std::string& why) {
    sol.rejected.push_back(sat);
    AppendMessage(&notes, sat.ToString() + " " + why);
  };
  std::vector<Candidate> all = Candidates(options_, epoch, sat_state, nearby_orbits, reject);
  sol.sat_states.reserve(all.size());
  for (const Candidate& c : all) sol.sat_states.push_back({c.sat, c.state_time, c.state});
  const Eigen::Vector3d& pos = position_ecef_m;
  const Geodetic geo = GeodeticFromEcef(pos);
  const Eigen::Matrix3d r_enu_ecef =
      RotationEnuFromEcef(geo.lat_deg * io::kDegToRad, geo.lon_deg * io::kDegToRad);
  const double mask_rad = options_.elevation_mask_deg * io::kDegToRad;
  // Clock-free residual P + c dt_sv - range - delays of each satellite above the mask.
  std::vector<int> rows;
  for (std::size_t i = 0; i < all.size(); ++i) {
    Candidate& c = all[i];
    const double corrections_m =
        EvaluateCandidate(options_, klobuchar, epoch.time, pos, geo, r_enu_ecef, true, true, &c);
    if (c.azel.elevation_rad < mask_rad) {
      reject(c.sat, "below mask (elevation " + Fmt("%.1f", c.azel.elevation_rad * io::kRadToDeg) +
                        " deg)");
      continue;
    }
    c.residual_m = c.pseudorange_m + kC * c.sat_clock_s - (c.range_m + corrections_m);
    rows.push_back(static_cast<int>(i));
  }
  // One clock per system: the weighted mean of its satellites' residuals;
  // then the same residual test as Solve, one satellite at a time.
  std::map<io::GnssSystem, double> clock_m;
  for (;;) {
    std::map<io::GnssSystem, std::pair<double, double>> sums;  // sum w r, sum w
    for (const int i : rows) {
      auto& [wr, w] = sums[all[i].sat.system];
      wr += all[i].residual_m / all[i].variance_m2;
      w += 1.0 / all[i].variance_m2;
    }
    clock_m.clear();
    for (const auto& [system, sum] : sums) clock_m[system] = sum.first / sum.second;
    const int unknowns = static_cast<int>(clock_m.size());
    // One satellite more than unknowns, so that a gross error shows in the residuals.
    if (static_cast<int>(rows.size()) < unknowns + 1 || unknowns == 0) {
      sol.message = "too few satellites for the clock fit: " + std::to_string(rows.size());
      AppendMessage(&sol.message, notes);
      return sol;
    }
    int worst = -1;
    double worst_m = 0.0;
    for (const int i : rows) {
      const double r = std::abs(all[i].residual_m - clock_m[all[i].sat.system]);
      if (worst < 0 || r > worst_m) {
        worst = i;
        worst_m = r;
      }
    }
    if (worst_m <= options_.outlier_threshold_m) break;
    int same_system = 0;
    for (const int i : rows) same_system += all[i].sat.system == all[worst].sat.system;
    const int unknowns_after = unknowns - (same_system == 1 ? 1 : 0);
    if (static_cast<int>(rows.size()) - 1 < unknowns_after + 1) {
      sol.message = "residual " + Fmt("%.1f", worst_m) + " m of " + all[worst].sat.ToString() +
                    " exceeds the outlier threshold and too few satellites remain to remove it";
      AppendMessage(&sol.message, notes);
      return sol;
    }
    rows.erase(std::find(rows.begin(), rows.end(), worst));
    reject(all[worst].sat, "outlier, residual " + Fmt("%.1f", worst_m) + " m");
  }
  for (const auto& [system, clock] : clock_m) sol.clock_bias_s[system] = clock / kC;
  sol.num_sats = static_cast<int>(rows.size());
  double ss = 0.0;
  for (const int i : rows) {
    sol.used.push_back(all[i].sat);
    const double r = all[i].residual_m - clock_m[all[i].sat.system];
    ss += r * r;
  }
  sol.residual_rms_m = std::sqrt(ss / std::max<int>(1, sol.num_sats));
  sol.iterations = 1;
  sol.valid = true;
  sol.message = notes;
  return sol;
}

}  // namespace dualheading::solver
