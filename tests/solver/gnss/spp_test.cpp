// Tests of single-point positioning: synthetic pseudoranges and Doppler made
// through the same models from a known position and clock, then the bundled
// real logs against their reference positions.
#include "dualheading/solver/gnss/spp.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include "dualheading/io/constants.h"
#include "dualheading/io/rinex/rinex_nav_reader.h"
#include "dualheading/io/rinex/rinex_obs_reader.h"
#include "dualheading/solver/gnss/atmosphere.h"
#include "dualheading/solver/gnss/ephemeris_store.h"
#include "dualheading/solver/gnss/geodesy.h"
#include "test_paths.h"

namespace dualheading::solver {
namespace {

using io::GnssSystem;
using io::kDegToRad;
using io::kSpeedOfLight_mps;

// ---------------------------------------------------------------- synthetic

// A satellite moving on a straight line with a linear clock (enough for the
// solver, which only sees states at transmit instants).
struct SynthSat {
  io::SatId sat;
  Eigen::Vector3d pos0_m, vel_mps;
  double clock0_s, drift_sps, tgd_s;
};

struct Scenario {
  io::GnssTime t0 = io::GnssTime::FromCalendar({2024, 6, 24, 5, 0, 0.0});
  Eigen::Vector3d rx0_m = EcefFromGeodetic({35.134707705, 136.977577939, 104.853});
  Eigen::Vector3d rx_vel_mps = Eigen::Vector3d::Zero();
  std::map<GnssSystem, double> clock_s = {{GnssSystem::kGps, 1.234e-4},
                                          {GnssSystem::kGalileo, 1.234e-4 + 35e-9},
                                          {GnssSystem::kBeidou, 1.234e-4 - 80e-9}};
  double clock_drift_sps = 2.5e-8;
  std::vector<SynthSat> sats;
  io::KlobucharParams klobuchar;

  std::optional<SatState> State(const io::SatId& id, const io::GnssTime& t) const {
    for (const auto& s : sats) {
      if (!(s.sat == id)) continue;
      const double dt = t - t0;
      SatState st;
      st.position_ecef_m = s.pos0_m + s.vel_mps * dt;
      st.velocity_ecef_mps = s.vel_mps;
      st.clock_bias_s = s.clock0_s + s.drift_sps * dt;
      st.clock_drift_sps = s.drift_sps;
      st.group_delay_s = {s.tgd_s, s.tgd_s};
      return st;
    }
    return std::nullopt;
  }
  SatStateFunction Function() const {
    return [this](const io::SatId& id, const io::GnssTime& t) { return State(id, t); };
  }
};

double Omega(GnssSystem s) {
  return s == GnssSystem::kBeidou ? io::kOmegaEarthBds_radps : io::kOmegaEarthGps_radps;
}
char Band(GnssSystem s) { return s == GnssSystem::kBeidou ? '2' : '1'; }

Scenario MakeScenario() {
  Scenario sc;
  sc.klobuchar.alpha = {1.8626E-08, 2.2352E-08, -1.1921E-07, -5.9605E-08};
  sc.klobuchar.beta = {1.2902E+05, 1.6384E+05, -1.9661E+05, -2.6214E+05};
  sc.klobuchar.valid = true;
  const Geodetic g = GeodeticFromEcef(sc.rx0_m);
  const Eigen::Matrix3d r_ecef_enu =
      RotationEnuFromEcef(g.lat_deg * kDegToRad, g.lon_deg * kDegToRad).transpose();
  // (system, prn, azimuth, elevation) spread over the sky; two below 10 deg.
  const struct {
    GnssSystem system;
    int prn;
    double az_deg, el_deg;
  } sky[] = {{GnssSystem::kGps, 1, 10, 75},       {GnssSystem::kGps, 5, 80, 40},
             {GnssSystem::kGps, 9, 150, 25},      {GnssSystem::kGps, 14, 230, 55},
             {GnssSystem::kGps, 20, 300, 18},     {GnssSystem::kGps, 27, 190, 7},
             {GnssSystem::kGalileo, 3, 40, 30},   {GnssSystem::kGalileo, 11, 120, 65},
             {GnssSystem::kGalileo, 24, 260, 35}, {GnssSystem::kGalileo, 31, 340, 50},
             {GnssSystem::kBeidou, 7, 200, 45},   {GnssSystem::kBeidou, 19, 100, 20},
             {GnssSystem::kBeidou, 30, 20, 5},    {GnssSystem::kBeidou, 36, 280, 70}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const auto& s : sky) {
    const double az = s.az_deg * kDegToRad, el = s.el_deg * kDegToRad;
    const Eigen::Vector3d dir_enu(std::sin(az) * std::cos(el), std::cos(az) * std::cos(el),
                                  std::sin(el));
    const Eigen::Vector3d dir = r_ecef_enu * dir_enu;
    // Range to an orbit of radius 26 560 km along dir.
    const double radius = 2.656e7;
    const double b = sc.rx0_m.dot(dir);
    const double range = -b + std::sqrt(b * b - sc.rx0_m.squaredNorm() + radius * radius);
    SynthSat sat;
    sat.sat = {s.system, s.prn};
    sat.pos0_m = sc.rx0_m + range * dir;
    const Eigen::Vector3d tangent = sat.pos0_m.cross(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    sat.vel_mps = 3870.0 * tangent.normalized();
    sat.clock0_s = 3e-4 * u(rng);
    sat.drift_sps = 1e-11 * u(rng);
    sat.tgd_s = 5e-9 * u(rng);
    sc.sats.push_back(sat);
  }
  return sc;
}

// Observations at receiver tag `tag`: light-time solved in the rotating
// frame, plus clocks, group delay, ionosphere and troposphere. Doppler is the
// numerical time derivative of the same model without the atmosphere (whose
// few-mm/s rates the solver does not model).
io::ObsEpoch Simulate(const Scenario& sc, const io::GnssTime& tag, double code_noise_m,
                      double doppler_noise_mps, std::mt19937* rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  io::ObsEpoch epoch;
  epoch.time = tag;
  // Pseudorange as a function of the receiver tag (no noise).
  auto model = [&](const SynthSat& s, const io::GnssTime& t_tag, double* elevation,
                   bool atmosphere) {
    const double dt_r = sc.clock_s.at(s.sat.system) + sc.clock_drift_sps * (t_tag - tag);
    const io::GnssTime t_r = t_tag - dt_r;
    const Eigen::Vector3d rx = sc.rx0_m + sc.rx_vel_mps * (t_r - sc.t0);
    double tau = 0.07;
    Eigen::Vector3d sat_rot;
    for (int k = 0; k < 8; ++k) {
      const auto st = sc.State(s.sat, t_r - tau);
      sat_rot = RotateForSignalTravel(st->position_ecef_m, tau, Omega(s.sat.system));
      tau = (sat_rot - rx).norm() / kSpeedOfLight_mps;
    }
    const auto st = sc.State(s.sat, t_r - tau);
    const AzEl azel = AzimuthElevation(rx, sat_rot);
    const Geodetic g = GeodeticFromEcef(rx);
    const double f = *io::CarrierFrequency_hz(s.sat.system, Band(s.sat.system));
    const double iono =
        std::pow(io::kFreqGpsL1_hz / f, 2) *
        KlobucharDelayL1_m(sc.klobuchar, t_tag, g.lat_deg * kDegToRad, g.lon_deg * kDegToRad,
                           azel.azimuth_rad, azel.elevation_rad);
    const double tropo = SaastamoinenDelay_m(g.lat_deg * kDegToRad, g.h_m, azel.elevation_rad);
    if (elevation) *elevation = azel.elevation_rad;
    const double sat_clock =
        SppSolver::SatelliteClockForBand_s(s.sat.system, Band(s.sat.system), *st);
    return kSpeedOfLight_mps * (tau + dt_r - sat_clock) + (atmosphere ? iono + tropo : 0.0);
  };
  for (const auto& s : sc.sats) {
    double el = 0.0;
    const double p = model(s, tag, &el, true);
    const double h = 1e-3;
    const double range_rate =
        (model(s, tag + h, nullptr, false) - model(s, tag - h, nullptr, false)) / (2 * h);
    const double lambda = *io::Wavelength_m(s.sat.system, Band(s.sat.system));
    io::SatObs obs;
    obs.sat = s.sat;
    io::SignalObs sig;
    sig.signal = {Band(s.sat.system), 'C'};
    sig.pseudorange_m = p + code_noise_m * n01(*rng);
    sig.doppler_hz = -(range_rate + doppler_noise_mps * n01(*rng)) / lambda;
    obs.signals.push_back(sig);
    // A second band the solver must ignore.
    io::SignalObs other = sig;
    other.signal = {'5', 'Q'};
    other.pseudorange_m = p + 1000.0;
    obs.signals.push_back(other);
    epoch.sats.push_back(obs);
  }
  return epoch;
}

SppSolver::Options SynthOptions() {
  SppSolver::Options o;
  o.systems = {GnssSystem::kGps, GnssSystem::kGalileo, GnssSystem::kBeidou};
  return o;
}

TEST(SppSyntheticTest, NoiseFreeRecoversPositionClocksAndVelocity) {
  Scenario sc = MakeScenario();
  sc.rx_vel_mps = Eigen::Vector3d(12.0, -7.0, 0.5);
  std::mt19937 rng(1);
  const io::GnssTime tag = sc.t0 + 10.0;
  const io::ObsEpoch epoch = Simulate(sc, tag, 0.0, 0.0, &rng);
  const SppSolver solver(SynthOptions());
  const SppSolution sol = solver.Solve(epoch, sc.Function(), sc.klobuchar);
  ASSERT_TRUE(sol.valid) << sol.message;
  // The receiver sampled at tag - dt_r.
  const Eigen::Vector3d truth =
      sc.rx0_m + sc.rx_vel_mps * (tag - sc.clock_s.at(GnssSystem::kGps) - sc.t0);
  EXPECT_LT((sol.position_ecef_m - truth).norm(), 1e-3);
  for (const auto& [system, bias] : sc.clock_s) {
    ASSERT_TRUE(sol.clock_bias_s.count(system)) << io::SystemName(system);
    EXPECT_NEAR(sol.clock_bias_s.at(system), bias, 0.03 / kSpeedOfLight_mps);
  }
  EXPECT_DOUBLE_EQ(sol.ReceiverClockBias_s(), sol.clock_bias_s.at(GnssSystem::kGps));
  EXPECT_LT(sol.residual_rms_m, 0.01);
  // Two satellites are below the 10 deg mask.
  EXPECT_EQ(sol.num_sats, 12);
  EXPECT_EQ(sol.rejected.size(), 2u);
  EXPECT_NE(sol.message.find("below mask"), std::string::npos) << sol.message;
  EXPECT_GT(sol.gdop, sol.pdop);
  EXPECT_LT(sol.pdop, 3.0);
  ASSERT_TRUE(sol.velocity_valid) << sol.message;
  EXPECT_LT((sol.velocity_ecef_mps - sc.rx_vel_mps).norm(), 2e-4);
  EXPECT_NEAR(sol.clock_drift_sps, sc.clock_drift_sps, 1e-3 / kSpeedOfLight_mps);
}

TEST(SppSyntheticTest, ModelsMatterWithoutThemTheFitIsWorse) {
  const Scenario sc = MakeScenario();
  std::mt19937 rng(1);
  const io::ObsEpoch epoch = Simulate(sc, sc.t0, 0.0, 0.0, &rng);
  SppSolver::Options o = SynthOptions();
  o.klobuchar = false;
  o.troposphere = false;
  const SppSolution sol = SppSolver(o).Solve(epoch, sc.Function(), sc.klobuchar);
  ASSERT_TRUE(sol.valid) << sol.message;
  EXPECT_GT((sol.position_ecef_m - sc.rx0_m).norm(), 1.0);
}

TEST(SppSyntheticTest, NoisyEpochsAverageToTheTruth) {
  const Scenario sc = MakeScenario();
  std::mt19937 rng(42);
  const SppSolver solver(SynthOptions());
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double sum_sq = 0.0;
  const int n = 200;
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    const io::ObsEpoch epoch = Simulate(sc, sc.t0 + k, 0.3, 0.02, &rng);
    const SppSolution sol =
        solver.Solve(epoch, sc.Function(), sc.klobuchar, k > 0 ? &previous : nullptr);
    ASSERT_TRUE(sol.valid) << sol.message;
    previous = sol.position_ecef_m;
    const Eigen::Vector3d err = sol.position_ecef_m - sc.rx0_m;
    EXPECT_LT(err.norm(), 3.0);
    ASSERT_TRUE(sol.velocity_valid);
    EXPECT_LT(sol.velocity_ecef_mps.norm(), 0.15);
    sum += err;
    sum_sq += err.squaredNorm();
  }
  const double rms = std::sqrt(sum_sq / n);
  std::printf("synthetic 0.3 m code noise: 3D RMS %.3f m, mean error %.3f m\n", rms,
              (sum / n).norm());
  EXPECT_LT(rms, 1.5);
  EXPECT_LT((sum / n).norm(), 0.15);  // unbiased: the models match
}

TEST(SppSyntheticTest, OutlierIsRemoved) {
  const Scenario sc = MakeScenario();
  std::mt19937 rng(3);
  io::ObsEpoch epoch = Simulate(sc, sc.t0, 0.0, 0.0, &rng);
  for (auto& s : epoch.sats)
    if (s.sat == io::SatId{GnssSystem::kGps, 14}) s.signals[0].pseudorange_m += 150.0;
  const SppSolution sol = SppSolver(SynthOptions()).Solve(epoch, sc.Function(), sc.klobuchar);
  ASSERT_TRUE(sol.valid) << sol.message;
  EXPECT_LT((sol.position_ecef_m - sc.rx0_m).norm(), 0.01);
  EXPECT_NE(std::find(sol.rejected.begin(), sol.rejected.end(), io::SatId{GnssSystem::kGps, 14}),
            sol.rejected.end());
  EXPECT_NE(sol.message.find("G14 outlier"), std::string::npos) << sol.message;
  EXPECT_EQ(sol.num_sats, 11);
}

TEST(SppSyntheticTest, TooFewSatellitesIsInvalidWithMessage) {
  const Scenario sc = MakeScenario();
  std::mt19937 rng(3);
  io::ObsEpoch epoch = Simulate(sc, sc.t0, 0.0, 0.0, &rng);
  // Keep four GPS and one Galileo satellite: 4 + 1 unknowns need 5, but one
  // GPS satellite is below the mask.
  std::vector<io::SatObs> kept;
  for (const auto& s : epoch.sats)
    if ((s.sat.system == GnssSystem::kGps &&
         (s.sat.prn == 1 || s.sat.prn == 5 || s.sat.prn == 9 || s.sat.prn == 27)) ||
        s.sat == io::SatId{GnssSystem::kGalileo, 3})
      kept.push_back(s);
  epoch.sats = kept;
  const SppSolution sol = SppSolver(SynthOptions()).Solve(epoch, sc.Function(), sc.klobuchar);
  EXPECT_FALSE(sol.valid);
  EXPECT_NE(sol.message.find("too few satellites"), std::string::npos) << sol.message;
}

TEST(SppSyntheticTest, MissingEphemerisIsReportedAndOptionsAreChecked) {
  Scenario sc = MakeScenario();
  std::mt19937 rng(3);
  const io::ObsEpoch epoch = Simulate(sc, sc.t0, 0.0, 0.0, &rng);
  sc.sats.erase(sc.sats.begin());  // G01 has no orbit now
  const SppSolution sol = SppSolver(SynthOptions()).Solve(epoch, sc.Function(), sc.klobuchar);
  ASSERT_TRUE(sol.valid) << sol.message;
  EXPECT_NE(sol.message.find("G01 no ephemeris"), std::string::npos) << sol.message;

  SppSolver::Options bad = SynthOptions();
  std::string error;
  EXPECT_TRUE(bad.IsValid(&error));
  bad.band[GnssSystem::kGalileo] = '3';
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("Galileo"), std::string::npos);
  const SppSolution invalid = SppSolver(bad).Solve(epoch, sc.Function(), sc.klobuchar);
  EXPECT_FALSE(invalid.valid);
  EXPECT_NE(invalid.message.find("invalid options"), std::string::npos);
}

TEST(SppSyntheticTest, GroupDelaySignsFollowTheIcds) {
  SatState st;
  st.clock_bias_s = 1e-4;
  st.group_delay_s = {4e-9, 6e-9};
  EXPECT_DOUBLE_EQ(SppSolver::SatelliteClockForBand_s(GnssSystem::kGps, '1', st), 1e-4 - 4e-9);
  EXPECT_NEAR(SppSolver::SatelliteClockForBand_s(GnssSystem::kGps, '2', st),
              1e-4 - std::pow(77.0 / 60.0, 2) * 4e-9, 1e-18);
  EXPECT_DOUBLE_EQ(SppSolver::SatelliteClockForBand_s(GnssSystem::kBeidou, '2', st), 1e-4 - 4e-9);
  EXPECT_DOUBLE_EQ(SppSolver::SatelliteClockForBand_s(GnssSystem::kBeidou, '7', st), 1e-4 - 6e-9);
  EXPECT_DOUBLE_EQ(SppSolver::SatelliteClockForBand_s(GnssSystem::kGalileo, '1', st), 1e-4 - 6e-9);
  EXPECT_DOUBLE_EQ(SppSolver::SatelliteClockForBand_s(GnssSystem::kGlonass, '1', st), 1e-4);
}

// ---------------------------------------------------------------- real data

struct RealStats {
  int epochs = 0, valid = 0;
  double sum_h2 = 0, sum_v2 = 0, max_h = 0, max_v = 0, max_speed = 0;
  std::vector<double> clock_s;  // per epoch, NaN when invalid
  // Clock bias step between consecutive epochs minus the Doppler drift
  // integrated over the interval [s].
  double sum_drift_mismatch2 = 0.0, max_drift_mismatch = 0.0;
  int drift_checks = 0;
};

RealStats RunFile(const std::string& obs_path, const EphemerisStore& eph,
                  const Eigen::Vector3d& ref_ecef_m, const SppSolver& solver, bool check_velocity) {
  RealStats st;
  io::WarningLog warnings;
  io::RinexObsReader reader(obs_path, &warnings);
  const Geodetic ref = GeodeticFromEcef(ref_ecef_m);
  const Eigen::Matrix3d r_enu_ecef =
      RotationEnuFromEcef(ref.lat_deg * kDegToRad, ref.lon_deg * kDegToRad);
  io::ObsEpoch epoch;
  Eigen::Vector3d previous;
  bool have_previous = false;
  SppSolution last;
  while (reader.Next(&epoch)) {
    ++st.epochs;
    const SppSolution sol = solver.Solve(epoch, eph, have_previous ? &previous : nullptr);
    EXPECT_TRUE(sol.valid) << epoch.time.ToString() << ": " << sol.message;
    if (!sol.valid) {
      st.clock_s.push_back(io::kMissing);
      continue;
    }
    ++st.valid;
    previous = sol.position_ecef_m;
    have_previous = true;
    const Eigen::Vector3d enu = r_enu_ecef * (sol.position_ecef_m - ref_ecef_m);
    const double h = enu.head<2>().norm(), v = std::abs(enu.z());
    st.sum_h2 += h * h;
    st.sum_v2 += v * v;
    st.max_h = std::max(st.max_h, h);
    st.max_v = std::max(st.max_v, v);
    st.clock_s.push_back(sol.ReceiverClockBias_s());
    if (check_velocity) {
      EXPECT_TRUE(sol.velocity_valid) << sol.message;
      if (sol.velocity_valid) st.max_speed = std::max(st.max_speed, sol.velocity_ecef_mps.norm());
      if (sol.velocity_valid && last.valid && last.velocity_valid) {
        const double dt = sol.time - last.time;
        const double mismatch = (sol.ReceiverClockBias_s() - last.ReceiverClockBias_s()) -
                                0.5 * (sol.clock_drift_sps + last.clock_drift_sps) * dt;
        st.sum_drift_mismatch2 += mismatch * mismatch;
        st.max_drift_mismatch = std::max(st.max_drift_mismatch, std::abs(mismatch));
        ++st.drift_checks;
      }
    }
    last = sol;
  }
  return st;
}

void Print(const char* name, const RealStats& st) {
  std::printf(
      "%s: %d/%d valid, horizontal RMS %.2f m (max %.2f), vertical RMS %.2f m (max %.2f), max "
      "speed %.3f m/s\n",
      name, st.valid, st.epochs, std::sqrt(st.sum_h2 / std::max(1, st.valid)), st.max_h,
      std::sqrt(st.sum_v2 / std::max(1, st.valid)), st.max_v, st.max_speed);
}

TEST(SppRealTest, SeptentrioBaseAndRoverWithinMetres) {
  EphemerisStore eph;
  eph.Add(io::ReadRinexNav(test::DataPath("real/septentrio_static_1m/base.nav")));
  ASSERT_TRUE(eph.klobuchar().valid);
  const SppSolver solver{SppSolver::Options{}};
  const Eigen::Vector3d base_ref = EcefFromGeodetic({35.134707705, 136.977577939, 104.853});
  const Eigen::Vector3d rover_ref = EcefFromGeodetic({35.13469901, 136.97757549, 104.8626});
  const RealStats base =
      RunFile(test::DataPath("real/septentrio_static_1m/base.obs"), eph, base_ref, solver, true);
  const RealStats rover =
      RunFile(test::DataPath("real/septentrio_static_1m/rover.obs"), eph, rover_ref, solver, true);
  Print("base", base);
  Print("rover", rover);
  EXPECT_EQ(base.epochs, 301);
  EXPECT_EQ(rover.epochs, 301);
  EXPECT_EQ(base.valid, 301);
  EXPECT_EQ(rover.valid, 301);
  for (const RealStats* st : {&base, &rover}) {
    EXPECT_LT(st->max_h, 5.0);
    EXPECT_LT(st->max_v, 10.0);
    EXPECT_LT(st->max_speed, 0.2);
  }
  // Both receivers' clocks: report their difference per epoch.
  ASSERT_EQ(base.clock_s.size(), rover.clock_s.size());
  double sum = 0, sum_sq = 0, max_abs = 0;
  int n = 0;
  for (std::size_t k = 0; k < base.clock_s.size(); ++k) {
    const double d = rover.clock_s[k] - base.clock_s[k];
    if (d != d) continue;
    sum += d;
    sum_sq += d * d;
    max_abs = std::max(max_abs, std::abs(d));
    ++n;
  }
  ASSERT_GT(n, 0);
  const double mean = sum / n;
  std::printf(
      "clock bias base %.9f s, rover %.9f s at first epoch; rover - base: mean %.2f ns, "
      "std %.2f ns, max |.| %.2f ns\n",
      base.clock_s.front(), rover.clock_s.front(), mean * 1e9,
      std::sqrt(std::max(0.0, sum_sq / n - mean * mean)) * 1e9, max_abs * 1e9);
  // The two receivers' clocks are not synchronised (they differ by about
  // half a millisecond and drift apart), so only their consistency is checked:
  // each clock's epoch-to-epoch step equals its Doppler-derived drift.
  for (const RealStats* st : {&base, &rover}) {
    ASSERT_GT(st->drift_checks, 290);
    const double rms = std::sqrt(st->sum_drift_mismatch2 / st->drift_checks);
    std::printf("clock step minus integrated Doppler drift: RMS %.2f ns, max %.2f ns\n", rms * 1e9,
                st->max_drift_mismatch * 1e9);
    EXPECT_LT(rms, 5e-9);
    EXPECT_LT(std::abs(st->clock_s.front()), 1e-3);
  }
}

TEST(SppRealTest, GeonetRinex2WithinTenMetresOfHeaderPosition) {
  EphemerisStore eph;
  eph.Add(io::ReadRinexNav(test::DataPath("rinex2/07590920.05n")));
  io::RinexObsReader header_reader(test::DataPath("rinex2/07590920.05o"));
  const Eigen::Vector3d ref = header_reader.header().approx_position_ecef_m;
  ASSERT_GT(ref.norm(), 6e6);
  SppSolver::Options o;
  o.systems = {GnssSystem::kGps};
  const RealStats st =
      RunFile(test::DataPath("rinex2/07590920.05o"), eph, ref, SppSolver(o), false);
  Print("GEONET 0759", st);
  EXPECT_GT(st.epochs, 100);
  EXPECT_EQ(st.valid, st.epochs);
  const double rms3 = std::sqrt((st.sum_h2 + st.sum_v2) / std::max(1, st.valid));
  EXPECT_LT(rms3, 10.0);
  EXPECT_LT(st.max_h, 10.0);
  EXPECT_LT(st.max_v, 15.0);
}

}  // namespace
}  // namespace dualheading::solver
