// End-to-end: `dualheading simulate --ubx` writes a u-blox pair with its own
// ephemerides (RXM-SFRBX), `dualheading solve` on the two UBX logs alone (no
// navigation file) recovers the simulated heading with no wrong fix, and
// RTKLIB's convbin reads the same observations and ephemerides from them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

#include "dualheading/io/angles.h"
#include "dualheading/io/csv/heading_csv.h"
#include "dualheading/io/csv/truth_csv.h"
#include "dualheading/io/rinex/rinex_nav_reader.h"
#include "dualheading/io/rinex/rinex_obs_reader.h"
#include "dualheading/io/ubx/ubx_reader.h"
#include "popen_cli.h"
#include "test_paths.h"

namespace dualheading::test {
namespace {

const std::string kSeptNav = DataPath("real/septentrio_static_1m/base.nav");

std::string SimulateUbx(const std::string& scenario, const std::string& name) {
  const std::string dir = TmpPath(name);
  std::filesystem::remove_all(dir);
  const CliRun r = RunCli("simulate --ubx --nav " + kSeptNav + " --scenario " +
                          DataPath("scenarios/" + scenario) + " --out-dir " + dir);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("ubx base "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ubx rover "), std::string::npos) << r.out;
  return dir;
}

struct Score {
  int truth_epochs = 0, fixed = 0, wrong = 0;
  double rmse_deg = 0;
};

Score SolveUbxPair(const std::string& dir, double length_m) {
  const std::string out = dir + "/heading_ubx.csv";
  const CliRun r =
      RunCli("solve --base " + dir + "/base.ubx --rover " + dir + "/rover.ubx --baseline-length " +
             std::to_string(length_m) + " --quiet --output " + out);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  std::map<long, io::TruthRecord> truth;
  for (const auto& t : io::TruthCsv::Read(dir + "/truth.csv"))
    if (t.num_sats > 0) truth[std::lround(t.tow_s * 1000)] = t;
  Score s;
  s.truth_epochs = static_cast<int>(truth.size());
  double sq = 0;
  for (const auto& h : io::HeadingCsv::Read(out)) {
    const auto it = truth.find(std::lround(h.tow_s * 1000));
    if (it == truth.end() || h.status != io::HeadingStatus::kFixed) continue;
    ++s.fixed;
    const double e = io::AngleDiff_deg(h.heading_deg, it->second.heading_deg);
    if (std::abs(e) > 1.0) ++s.wrong;
    sq += e * e;
  }
  if (s.fixed > 0) s.rmse_deg = std::sqrt(sq / s.fixed);
  return s;
}

TEST(SimulateUbxCli, SwayPairSolvesFromTheLogsAlone) {
  const std::string dir = SimulateUbx("sway_2m.json", "sim_ubx_sway");
  // The logs carry their own ephemerides for every system the simulator used.
  io::UbxReader base(dir + "/base.ubx");
  io::ObsEpoch e;
  io::NavData nav;
  std::size_t epochs = 0;
  while (base.Next(&e)) {
    ++epochs;
    base.DrainNavData(&nav);
  }
  EXPECT_EQ(epochs, 60u);
  std::map<io::GnssSystem, int> per_system;
  int geo = 0;
  for (const auto& k : nav.kepler) {
    ++per_system[k.sat.system];
    if (k.type == io::NavMessageType::kBeidouD2) ++geo;
  }
  EXPECT_GE(geo, 3);  // BeiDou GEO satellites over Japan, from D2 pages
  EXPECT_GT(per_system[io::GnssSystem::kGps], 5);
  EXPECT_GT(per_system[io::GnssSystem::kGalileo], 5);
  EXPECT_GT(per_system[io::GnssSystem::kBeidou], 5);
  EXPECT_EQ(base.nav_summary().parity_failures, 0u);
  EXPECT_EQ(base.frames().summary().checksum_failures, 0u);

  const Score s = SolveUbxPair(dir, 2.0);
  EXPECT_GE(s.fixed, s.truth_epochs - 5);
  EXPECT_EQ(s.wrong, 0);
  EXPECT_LT(s.rmse_deg, 0.2);
  std::printf(
      "sway UBX pair: %d/%d truth epochs fixed, %d wrong, heading RMSE %.4f deg; "
      "ephemerides from SFRBX: G %d E %d C %d (GEO %d)\n",
      s.fixed, s.truth_epochs, s.wrong, s.rmse_deg, per_system[io::GnssSystem::kGps],
      per_system[io::GnssSystem::kGalileo], per_system[io::GnssSystem::kBeidou], geo);
}

TEST(SimulateUbxCli, VehiclePairSolvesFromTheLogsAlone) {
  const std::string dir = SimulateUbx("vehicle_paper_loop.json", "sim_ubx_vehicle");
  const Score s = SolveUbxPair(dir, 1.0);
  EXPECT_GE(s.fixed, s.truth_epochs * 9 / 10);
  EXPECT_EQ(s.wrong, 0);
  std::printf("vehicle UBX pair: %d/%d truth epochs fixed, %d wrong, heading RMSE %.4f deg\n",
              s.fixed, s.truth_epochs, s.wrong, s.rmse_deg);
}

TEST(SimulateUbxCli, ConvbinReadsTheSameObservationsAndEphemerides) {
  if (!std::filesystem::exists("/usr/bin/convbin"))
    GTEST_SKIP() << "convbin (Debian package rtklib) not installed";
  const std::string dir = SimulateUbx("sway_2m.json", "sim_ubx_convbin");
  const std::string obs = dir + "/cb.obs", nav = dir + "/cb.nav";
  ASSERT_EQ(std::system(("/usr/bin/convbin -r ubx -od -os -o " + obs + " -n " + nav + " " + dir +
                         "/base.ubx > /dev/null 2>&1")
                            .c_str()),
            0);
  io::RinexObsReader ref(obs);
  io::UbxReader ours(dir + "/base.ubx");
  io::ObsEpoch a, b;
  std::size_t epochs = 0, values = 0, missing = 0, half_cycle = 0;
  double max_dp = 0, max_dl = 0, max_dl_half = 0;
  while (ref.Next(&b)) {
    ASSERT_TRUE(ours.Next(&a));
    ASSERT_NEAR(a.time - b.time, 0.0, 1e-6);
    ++epochs;
    for (const auto& sr : b.sats) {
      const io::SatObs* so = a.Find(sr.sat);
      ASSERT_NE(so, nullptr) << sr.sat.ToString();
      for (const auto& r : sr.signals) {
        const io::SignalObs* o = so->Find(r.signal);
        if (!o) {
          ++missing;
          continue;
        }
        if (r.HasPseudorange()) {
          max_dp = std::max(max_dp, std::abs(o->pseudorange_m - r.pseudorange_m));
          ++values;
        }
        if (r.HasPhase()) {
          // RTKLIB (this convbin) shifts by half a cycle the phases whose
          // half-cycle ambiguity is unresolved (trkStat halfCyc clear) and
          // those of BeiDou GEO satellites (sigId B1I/B2I D2); compare those
          // modulo half a cycle.
          const double d = std::abs(o->phase_cycles - r.phase_cycles);
          const bool geo =
              sr.sat.system == io::GnssSystem::kBeidou && (sr.sat.prn <= 5 || sr.sat.prn >= 59);
          if ((o->phase_lli & io::kLliHalfCycle) || geo) {
            ++half_cycle;
            max_dl_half = std::max(max_dl_half, std::min(d, std::abs(d - 0.5)));
          } else {
            max_dl = std::max(max_dl, d);
          }
          ++values;
        }
      }
    }
  }
  EXPECT_EQ(epochs, 60u);
  EXPECT_GT(values, 2000u);
  EXPECT_EQ(missing, 0u);
  EXPECT_LT(max_dp, 1e-3);
  EXPECT_LT(max_dl, 1e-3);
  EXPECT_LT(max_dl_half, 1e-3);
  EXPECT_GT(half_cycle, 5u);  // E11 on the base at 10-20 s, the GEO satellites
  // RTKLIB's own LNAV / D1 / D2 decoding of our pages (this convbin decodes no
  // Galileo I/NAV, neither from ours nor from the real pygnssutils log).
  const io::NavData cb = io::ReadRinexNav(nav);
  std::map<io::GnssSystem, int> per_system;
  int cb_geo = 0;
  for (const auto& k : cb.kepler) {
    ++per_system[k.sat.system];
    if (k.sat.system == io::GnssSystem::kBeidou && (k.sat.prn <= 5 || k.sat.prn >= 59)) ++cb_geo;
  }
  EXPECT_GT(per_system[io::GnssSystem::kGps], 5);
  EXPECT_GT(per_system[io::GnssSystem::kBeidou], 5);
  EXPECT_GE(cb_geo, 3);  // RTKLIB accepts our D2 pages
  // ... and reads from them the values of the RINEX records they were encoded
  // from: an independent check of our LNAV / D1 / D2 bit layouts.
  const io::NavData src = io::ReadRinexNav(kSeptNav);
  int matched = 0;
  for (const auto& k : cb.kepler) {
    const io::KeplerEphemeris* o = nullptr;
    for (const auto& r : src.kepler)
      if (r.sat == k.sat && r.toe == k.toe && r.type != io::NavMessageType::kGalileoFnav) o = &r;
    ASSERT_NE(o, nullptr) << k.sat.ToString() << " " << k.toe.ToString();
    ++matched;
    const std::string what = k.sat.ToString();
    EXPECT_EQ(k.toc, o->toc) << what;
    EXPECT_EQ(k.iode, o->iode) << what;
    EXPECT_NEAR(k.sqrt_a_sqrtm, o->sqrt_a_sqrtm, 1e-5) << what;
    EXPECT_NEAR(k.e, o->e, 1e-9) << what;
    for (const auto& [a, b] :
         {std::pair{k.m0_rad, o->m0_rad}, std::pair{k.omega0_rad, o->omega0_rad},
          std::pair{k.omega_rad, o->omega_rad}, std::pair{k.i0_rad, o->i0_rad}})
      EXPECT_NEAR(a, b, 1e-8) << what;
    for (const auto& [a, b] :
         {std::pair{k.delta_n_radps, o->delta_n_radps}, std::pair{k.idot_radps, o->idot_radps},
          std::pair{k.omega_dot_radps, o->omega_dot_radps}})
      EXPECT_NEAR(a, b, 1e-12) << what;
    for (const auto& [a, b] : {std::pair{k.cuc_rad, o->cuc_rad}, std::pair{k.cus_rad, o->cus_rad},
                               std::pair{k.cic_rad, o->cic_rad}, std::pair{k.cis_rad, o->cis_rad}})
      EXPECT_NEAR(a, b, 1e-8) << what;
    EXPECT_NEAR(k.crc_m, o->crc_m, 0.04) << what;
    EXPECT_NEAR(k.crs_m, o->crs_m, 0.04) << what;
    EXPECT_NEAR(k.af0_s, o->af0_s, 1e-9) << what;
    EXPECT_NEAR(k.af1_sps, o->af1_sps, 1e-12) << what;
    EXPECT_NEAR(k.group_delay_s[0], o->group_delay_s[0], 1e-9) << what;
  }
  EXPECT_EQ(matched, static_cast<int>(cb.kepler.size()));
  std::printf(
      "convbin: %zu epochs, %zu values, max |dP| %.2e m, |dL| %.2e cyc (%zu half-cycle / GEO "
      "phases: %.2e off 0 or 0.5); ephemerides G %d E %d C %d (GEO %d)\n",
      epochs, values, max_dp, max_dl, half_cycle, max_dl_half, per_system[io::GnssSystem::kGps],
      per_system[io::GnssSystem::kGalileo], per_system[io::GnssSystem::kBeidou], cb_geo);
}

}  // namespace
}  // namespace dualheading::test
