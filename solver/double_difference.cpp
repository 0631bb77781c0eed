// Double-difference formation: per-receiver sampling instants, signal choice
// per band, per-group reference satellites and the correlated covariance.
#include "solver/double_difference.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "io/constants.h"
#include "solver/geodesy.h"

namespace dualheading::solver {
namespace {

double EarthRate_radps(io::GnssSystem system) {
  return system == io::GnssSystem::kBeidou ? io::kOmegaEarthBds_radps : io::kOmegaEarthGps_radps;
}

// An SPP orbit is reused when its time is this close to the transmit time
// of t_b: the velocity propagation over it errs by a * dt^2 / 2 < 1 um.
constexpr double kMaxReuseOffset_s = 1.0e-3;

// Satellite state near the transmit time of a signal received at true GPST
// `t_rx` at `receiver`: one evaluation at a rough travel time, one at the
// right one. Nearby instants are then propagated with its velocity (the
// receivers sample milliseconds apart: the acceleration term is sub-micrometre).
std::optional<SatState> StateNearTransmit(const io::SatId& sat, const io::GnssTime& t_rx,
                                          const Eigen::Vector3d& receiver_ecef_m,
                                          const EphemerisStore& ephemeris, io::GnssTime* t_state) {
  const auto rough = ephemeris.Compute(sat, t_rx - 0.075);
  if (!rough) return std::nullopt;
  *t_state = t_rx - (rough->position_ecef_m - receiver_ecef_m).norm() / io::kSpeedOfLight_mps;
  return ephemeris.Compute(sat, *t_state);
}

// Geometric range [m] from `receiver` for a signal received at `t_rx`, in the
// ECEF frame of reception, from a state evaluated at `t_state`.
double ComputedRange_m(const SatState& state, const io::GnssTime& t_state, io::GnssSystem system,
                       const io::GnssTime& t_rx, const Eigen::Vector3d& receiver_ecef_m,
                       Eigen::Vector3d* sat_ecef_m = nullptr) {
  double travel_s = t_rx - t_state;
  Eigen::Vector3d pos;
  for (int i = 0; i < 3; ++i) {
    const double dt = (t_rx - travel_s) - t_state;
    pos = RotateForSignalTravel(state.position_ecef_m + dt * state.velocity_ecef_mps, travel_s,
                                EarthRate_radps(system));
    travel_s = (pos - receiver_ecef_m).norm() / io::kSpeedOfLight_mps;
  }
  if (sat_ecef_m) *sat_ecef_m = pos;
  return (pos - receiver_ecef_m).norm();
}

constexpr const char* kGlonassLeftOutMessage =
    "GLONASS left out of the integer search (FDMA double differences not modelled)";

// One satellite's usable single difference on one signal.
struct SingleDifference {
  io::SatId sat;
  double elevation_rad;
  Eigen::Vector3d los_enu;  // unit vector base -> satellite
  double sd_phase_cycles;
  double sd_code_m;                // NaN if either code is missing
  double doppler_mismatch_cycles;  // geometric minus Doppler alignment, rover
  double sd_doppler_hz;            // rover - base Doppler, NaN if either is missing
  bool slip;                       // LLI slip bit on either receiver
};

bool Usable(const io::SignalObs* o, const DoubleDifferencer::Options& opt,
            DoubleDifferencer::Summary* s) {
  if (o == nullptr || !o->HasPhase()) return false;
  if (o->phase_lli & io::kLliHalfCycle) {
    ++s->half_cycle_flagged;
    return false;
  }
  if (o->phase_lli & io::kLliSlip) {
    ++s->slip_flagged;
    if (opt.exclude_slip_flagged) return false;
  }
  if (opt.min_snr_dbhz > 0 && !(o->snr_dbhz >= opt.min_snr_dbhz)) return false;
  return true;
}

}  // namespace

DdSystem DoubleDifferencer::Form(const io::ObsEpoch& base, const io::ObsEpoch& rover,
                                 const SppSolution& base_spp, const SppSolution& rover_spp,
                                 const EphemerisStore& ephemeris, Summary* summary_out,
                                 const Eigen::Vector3d* base_position_ecef_m) const {
  Summary summary;
  DdSystem dd;
  dd.time = base.time;
  const Eigen::Vector3d x_b =
      base_position_ecef_m ? *base_position_ecef_m : base_spp.position_ecef_m;
  const Geodetic geo = GeodeticFromEcef(x_b);
  const Eigen::Matrix3d r_enu_ecef =
      RotationEnuFromEcef(geo.lat_deg * io::kDegToRad, geo.lon_deg * io::kDegToRad);
  const io::GnssTime t_b = base.time - base_spp.ReceiverClockBias_s();
  const io::GnssTime t_r = rover.time - rover_spp.ReceiverClockBias_s();
  summary.sampling_offset_s = t_r - t_b;

  // Signals per (system, band): sat -> (base obs, rover obs) for each attribute.
  struct Key {
    io::GnssSystem system;
    char band;
    auto operator<=>(const Key&) const = default;
  };
  std::map<Key, std::map<char, std::vector<SingleDifference>>> candidates;

  auto spp_state = base_spp.sat_states.begin();
  for (const io::SatObs& sb : base.sats) {
    const io::SatObs* sr = rover.Find(sb.sat);
    if (sr == nullptr) continue;
    if (std::find(options_.systems.begin(), options_.systems.end(), sb.sat.system) ==
        options_.systems.end())
      continue;
    ++summary.common_satellites;
    if (sb.sat.system == io::GnssSystem::kGlonass) {
      ++summary.glonass_left_out;
      continue;
    }
    // The base SPP's orbit of this satellite, if it has one: its transmit
    // time is within the code noise (tens of ns) of t_b - rho / c, which
    // ComputedRange_m bridges with the velocity.
    while (spp_state != base_spp.sat_states.end() && spp_state->sat != sb.sat) ++spp_state;
    io::GnssTime t_state;
    std::optional<SatState> state;
    // A grossly wrong code (more than kMaxReuseOffset_s off) gets a fresh orbit.
    if (spp_state != base_spp.sat_states.end() &&
        std::abs((t_b - spp_state->time) - (spp_state->state.position_ecef_m - x_b).norm() /
                                               io::kSpeedOfLight_mps) < kMaxReuseOffset_s) {
      t_state = spp_state->time;
      state = spp_state->state;
    } else {
      if (spp_state == base_spp.sat_states.end()) spp_state = base_spp.sat_states.begin();
      state = StateNearTransmit(sb.sat, t_b, x_b, ephemeris, &t_state);
    }
    if (!state) {
      ++summary.no_ephemeris;
      continue;
    }
    Eigen::Vector3d sat_pos;
    const double rho_b = ComputedRange_m(*state, t_state, sb.sat.system, t_b, x_b, &sat_pos);
    const double rho_r = ComputedRange_m(*state, t_state, sb.sat.system, t_r, x_b);
    const Eigen::Vector3d los_enu = r_enu_ecef * (sat_pos - x_b).normalized();
    const double elevation_rad = std::asin(std::clamp(los_enu.z(), -1.0, 1.0));
    if (elevation_rad < options_.elevation_mask_deg * io::kDegToRad) {
      ++summary.below_mask;
      continue;
    }
    const auto allowed = options_.bands.find(sb.sat.system);
    for (const io::SignalObs& ob : sb.signals) {
      if (allowed != options_.bands.end() &&
          allowed->second.find(ob.signal.band) == std::string::npos)
        continue;
      const io::SignalObs* orv = sr->Find(ob.signal);
      if (!Usable(&ob, options_, &summary) || !Usable(orv, options_, &summary)) continue;
      const auto lambda = io::Wavelength_m(sb.sat.system, ob.signal.band, sb.glonass_k);
      if (!lambda) continue;
      SingleDifference sd;
      sd.sat = sb.sat;
      sd.elevation_rad = elevation_rad;
      sd.los_enu = los_enu;
      sd.sd_phase_cycles =
          (orv->phase_cycles - rho_r / *lambda) - (ob.phase_cycles - rho_b / *lambda);
      sd.sd_code_m = (ob.HasPseudorange() && orv->HasPseudorange())
                         ? (orv->pseudorange_m - rho_r) - (ob.pseudorange_m - rho_b)
                         : io::kMissing;
      // phi(t_b) = phi(t_r) + D (t_r - t_b) predicts the same correction.
      sd.doppler_mismatch_cycles =
          orv->HasDoppler()
              ? (rho_r - rho_b) / *lambda + orv->doppler_hz * summary.sampling_offset_s
              : io::kMissing;
      sd.sd_doppler_hz =
          ob.HasDoppler() && orv->HasDoppler() ? orv->doppler_hz - ob.doppler_hz : io::kMissing;
      sd.slip = ((ob.phase_lli | orv->phase_lli) & io::kLliSlip) != 0;
      candidates[{sb.sat.system, ob.signal.band}][ob.signal.attribute].push_back(sd);
    }
  }

  int group = 0;
  std::vector<double> var_phase, var_code;  // per row, SD variance of the satellite
  std::vector<double> ref_var_phase, ref_var_code;
  for (auto& [key, by_attr] : candidates) {
    // One signal per band: the attribute both receivers share on most
    // satellites (e.g. L2W vs L2L carry the same carrier; using both would
    // count one measurement twice).
    auto best = by_attr.begin();
    for (auto it = by_attr.begin(); it != by_attr.end(); ++it)
      if (it->second.size() > best->second.size()) best = it;
    std::vector<SingleDifference>& sds = best->second;
    if (sds.size() < 2) continue;
    const auto lambda = *io::Wavelength_m(key.system, key.band);
    const auto ref_it = std::max_element(sds.begin(), sds.end(), [](const auto& a, const auto& b) {
      return a.elevation_rad < b.elevation_rad;
    });
    const SingleDifference ref = *ref_it;
    auto sd_var = [&](double sigma_m, double el, double unit) {
      const double s = sigma_m / std::sin(el) / unit;
      return 2.0 * s * s;
    };
    for (const SingleDifference& sd : sds) {
      if (sd.sat == ref.sat) continue;
      DdRow row;
      row.sat = sd.sat;
      row.ref = ref.sat;
      row.signal = io::Signal{key.band, best->first};
      row.wavelength_m = lambda;
      row.dd_cycles = sd.sd_phase_cycles - ref.sd_phase_cycles;
      row.dd_code_m = sd.sd_code_m - ref.sd_code_m;
      row.h_enu_cpm = -(sd.los_enu - ref.los_enu) / lambda;
      row.elevation_rad = sd.elevation_rad;
      row.ref_elevation_rad = ref.elevation_rad;
      row.group = group;
      row.slip = sd.slip;
      row.ref_slip = ref.slip;
      row.dd_doppler_hz = sd.sd_doppler_hz - ref.sd_doppler_hz;
      dd.rows.push_back(row);
      var_phase.push_back(sd_var(options_.phase_sigma_m, sd.elevation_rad, lambda));
      ref_var_phase.push_back(sd_var(options_.phase_sigma_m, ref.elevation_rad, lambda));
      var_code.push_back(sd_var(options_.code_sigma_m, sd.elevation_rad, 1.0));
      ref_var_code.push_back(sd_var(options_.code_sigma_m, ref.elevation_rad, 1.0));
      const double mismatch = sd.doppler_mismatch_cycles - ref.doppler_mismatch_cycles;
      if (mismatch == mismatch)
        summary.doppler_check_max_cycles =
            std::max(summary.doppler_check_max_cycles, std::abs(mismatch));
    }
    ++group;
  }
  summary.groups = group;

  const int n = dd.NumRows();
  dd.covariance_cycles2 = Eigen::MatrixXd::Zero(n, n);
  dd.code_covariance_m2 = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (dd.rows[i].group != dd.rows[j].group) continue;
      dd.covariance_cycles2(i, j) = ref_var_phase[i];
      dd.code_covariance_m2(i, j) = ref_var_code[i];
    }
    dd.covariance_cycles2(i, i) += var_phase[i];
    dd.code_covariance_m2(i, i) += var_code[i];
  }
  if (n == 0) summary.message = "no common satellite pair with usable phase";
  if (summary.glonass_left_out > 0)
    summary.message += std::string(summary.message.empty() ? "" : "; ") + kGlonassLeftOutMessage;
  if (summary_out) *summary_out = summary;
  return dd;
}

}  // namespace dualheading::solver
