// Tests of the UBX payload decoders: signal mapping, RAWX fields and the
// loss-of-lock logic on hand-built payloads, NAV-RELPOSNED / NAV-PVT fields,
// and the SFRBX decoder's consistency and de-duplication rules on real pages.
#include "dualheading/io/ubx/ubx_messages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "dualheading/io/rinex/rinex_nav_reader.h"
#include "dualheading/io/ubx/ubx_reader.h"
#include "dualheading/solver/gnss/ephemeris_store.h"
#include "dualheading/solver/gnss/spp.h"
#include "test_paths.h"

namespace dualheading::io {
namespace {

const std::string kPyLog =
    test::DataPath("ubx/pygnssutils_f9p_rawx_sfrbx/pygpsdata_testobsnavdata.log");

void Put(std::vector<std::uint8_t>& b, std::size_t at, const void* v, std::size_t n) {
  std::memcpy(b.data() + at, v, n);  // the test host is little-endian like UBX
}

struct Meas {
  int gnss, sv, sig, freq;
  double pr, cp;
  float dop;
  std::uint16_t lock_ms;
  std::uint8_t cno, trk;
};
std::vector<std::uint8_t> Rawx(double tow, std::uint16_t week, const std::vector<Meas>& ms,
                               std::uint8_t rec_stat = 0x1) {
  std::vector<std::uint8_t> b(16 + 32 * ms.size(), 0);
  Put(b, 0, &tow, 8);
  Put(b, 8, &week, 2);
  b[10] = 18;
  b[11] = static_cast<std::uint8_t>(ms.size());
  b[12] = rec_stat;
  b[13] = 1;
  for (std::size_t i = 0; i < ms.size(); ++i) {
    const std::size_t o = 16 + 32 * i;
    Put(b, o, &ms[i].pr, 8);
    Put(b, o + 8, &ms[i].cp, 8);
    Put(b, o + 16, &ms[i].dop, 4);
    b[o + 20] = static_cast<std::uint8_t>(ms[i].gnss);
    b[o + 21] = static_cast<std::uint8_t>(ms[i].sv);
    b[o + 22] = static_cast<std::uint8_t>(ms[i].sig);
    b[o + 23] = static_cast<std::uint8_t>(ms[i].freq);
    Put(b, o + 24, &ms[i].lock_ms, 2);
    b[o + 26] = ms[i].cno;
    b[o + 30] = ms[i].trk;
  }
  return b;
}

TEST(UbxSignal, MapsF9SignalsToRinex) {
  EXPECT_EQ(UbxSignal(0, 0), (Signal{'1', 'C'}));
  EXPECT_EQ(UbxSignal(0, 3), (Signal{'2', 'L'}));
  EXPECT_EQ(UbxSignal(2, 0), (Signal{'1', 'C'}));
  EXPECT_EQ(UbxSignal(2, 5), (Signal{'7', 'I'}));
  EXPECT_EQ(UbxSignal(2, 6), (Signal{'7', 'Q'}));
  EXPECT_EQ(UbxSignal(3, 0), (Signal{'2', 'I'}));
  EXPECT_EQ(UbxSignal(3, 1), (Signal{'2', 'I'}));
  EXPECT_EQ(UbxSignal(3, 2), (Signal{'7', 'I'}));
  EXPECT_EQ(UbxSignal(6, 0), (Signal{'1', 'C'}));
  EXPECT_EQ(UbxSignal(6, 2), (Signal{'2', 'C'}));
  EXPECT_EQ(UbxSignal(5, 0), (Signal{'1', 'C'}));
  EXPECT_EQ(UbxSignal(5, 5), (Signal{'2', 'L'}));
  EXPECT_FALSE(UbxSignal(0, 1).has_value());
  EXPECT_FALSE(UbxSignal(4, 0).has_value());  // IMES
  EXPECT_EQ(UbxSatId(1, 123), (SatId{GnssSystem::kSbas, 23}));
  EXPECT_EQ(UbxSatId(5, 1), (SatId{GnssSystem::kQzss, 1}));
  EXPECT_FALSE(UbxSatId(6, 255).has_value());  // GLONASS slot unknown
}

TEST(DecodeRawx, FieldsValidityAndLength) {
  const auto b = Rawx(138488.0, 2414,
                      {{0, 5, 0, 0, 2.1e7, 1.1e8, -123.5f, 1000, 45, 0x0F},
                       {6, 3, 0, 8, 2.2e7, 1.2e8, 55.0f, 0, 30, 0x01}});
  UbxRawx r;
  std::string err;
  ASSERT_TRUE(DecodeRawx(b.data(), b.size(), &r, &err)) << err;
  EXPECT_EQ(r.week, 2414);
  EXPECT_EQ(r.leap_s, 18);
  EXPECT_TRUE(r.leap_valid);
  EXPECT_EQ(r.time, GnssTime::FromWeekTow(2414, 138488.0));
  ASSERT_EQ(r.measurements.size(), 2u);
  EXPECT_TRUE(r.measurements[0].cp_valid && r.measurements[0].half_cycle_valid);
  EXPECT_TRUE(r.measurements[0].half_cycle_subtracted);
  EXPECT_FALSE(r.measurements[1].cp_valid);
  EXPECT_DOUBLE_EQ(r.measurements[0].lock_time_s, 1.0);
  EXPECT_FALSE(DecodeRawx(b.data(), b.size() - 1, &r, &err));
  EXPECT_NE(err.find("does not match"), std::string::npos);

  RawxEpochBuilder builder;
  ObsEpoch e;
  builder.Build(r, &e);
  ASSERT_EQ(e.sats.size(), 2u);
  const SatObs* g = e.Find({GnssSystem::kGps, 5});
  const SatObs* R = e.Find({GnssSystem::kGlonass, 3});
  ASSERT_TRUE(g && R);
  EXPECT_EQ(R->glonass_k, 1);
  EXPECT_TRUE(std::isnan(R->signals[0].phase_cycles));  // cpValid clear
  EXPECT_DOUBLE_EQ(g->signals[0].doppler_hz, -123.5);
  EXPECT_DOUBLE_EQ(g->signals[0].pseudorange_m, 2.1e7);
}

// A damaged rcvTow (NaN, 1e300, negative) used to reach GnssTime::FromWeekTow,
// whose double-to-integer conversion is then undefined; it is now an error.
TEST(DecodeRawx, RejectsReceiverTimeOutOfRange) {
  for (const double tow : {std::nan(""), 1e300, -1.0, 7e5}) {
    const auto b = Rawx(tow, 2414, {{0, 5, 0, 0, 2.1e7, 1.1e8, -123.5f, 1000, 45, 0x0F}});
    UbxRawx r;
    std::string err;
    EXPECT_FALSE(DecodeRawx(b.data(), b.size(), &r, &err)) << tow;
    EXPECT_NE(err.find("time of week"), std::string::npos) << err;
  }
}

TEST(RawxEpochBuilder, LossOfLockBitsFromLockTimeAndTrkStat) {
  RawxEpochBuilder builder;
  ObsEpoch e;
  UbxRawx r;
  std::string err;
  auto step = [&](double tow, std::uint16_t lock_ms, std::uint8_t trk, std::uint8_t rec = 1) {
    const auto b = Rawx(tow, 2414, {{0, 5, 0, 0, 2.1e7, 1.1e8, 1.0f, lock_ms, 45, trk}}, rec);
    EXPECT_TRUE(DecodeRawx(b.data(), b.size(), &r, &err));
    builder.Build(r, &e);
    return e.sats.at(0).signals.at(0).phase_lli;
  };
  EXPECT_EQ(step(100, 5000, 0x07), kLliSlip);       // first sight: new ambiguity
  EXPECT_EQ(step(101, 6000, 0x07), 0);              // continuous
  EXPECT_EQ(step(102, 7000, 0x03), kLliHalfCycle);  // half cycle not resolved
  EXPECT_EQ(step(103, 400, 0x07), kLliSlip);        // lock time reset
  EXPECT_EQ(step(104, 1400, 0x07), 0);
  EXPECT_EQ(step(110, 2400, 0x07), kLliSlip);       // lock shorter than the 6 s gap
  EXPECT_EQ(step(111, 3400, 0x07, 0x3), kLliSlip);  // receiver clock reset
  EXPECT_EQ(step(112, 4400, 0x05), 0);              // no phase: no LLI
  EXPECT_EQ(step(113, 5400, 0x07), kLliSlip);       // phase back after a gap
  EXPECT_EQ(builder.summary().slips_flagged, 5u);
}

TEST(DecodeRelPosNed, Version1Fields) {
  std::vector<std::uint8_t> b(64, 0);
  b[0] = 1;
  const std::uint32_t itow = 138488000;
  const std::int32_t n_cm = -123, e_cm = 45, d_cm = 2, len_cm = 131, heading = 16012345;
  const std::uint32_t acc_heading = 25000;
  const std::uint32_t flags = 0x1 | 0x4 | (2u << 3) | 0x20 | 0x100;
  Put(b, 4, &itow, 4);
  Put(b, 8, &n_cm, 4);
  Put(b, 12, &e_cm, 4);
  Put(b, 16, &d_cm, 4);
  Put(b, 20, &len_cm, 4);
  Put(b, 24, &heading, 4);
  b[32] = static_cast<std::uint8_t>(-7);  // -0.7 mm
  b[35] = 4;
  Put(b, 52, &acc_heading, 4);
  Put(b, 60, &flags, 4);
  UbxRelPosNed r;
  ASSERT_TRUE(DecodeRelPosNed(b.data(), b.size(), &r));
  EXPECT_NEAR(r.rel_pos_ned_m[0], -1.2307, 1e-12);
  EXPECT_NEAR(r.rel_pos_ned_m[1], 0.45, 1e-12);
  EXPECT_NEAR(r.rel_pos_length_m, 1.3104, 1e-12);
  EXPECT_NEAR(r.rel_pos_heading_deg, 160.12345, 1e-9);
  EXPECT_NEAR(r.acc_heading_deg, 0.25, 1e-12);
  EXPECT_TRUE(r.gnss_fix_ok && r.rel_pos_valid && r.is_moving && r.rel_pos_heading_valid);
  EXPECT_FALSE(r.diff_soln);
  EXPECT_EQ(r.carr_soln, 2);
  EXPECT_FALSE(DecodeRelPosNed(b.data(), 63, &r));
}

TEST(DecodeNavPvt, PositionAndTime) {
  std::vector<std::uint8_t> b(92, 0);
  const std::uint32_t itow = 138506000;  // 2026-04-13 14:28:26 GPST
  const std::uint16_t year = 2026;
  Put(b, 0, &itow, 4);
  Put(b, 4, &year, 2);
  b[6] = 4, b[7] = 13, b[8] = 14, b[9] = 28, b[10] = 8, b[11] = 0x3;
  b[20] = 3;
  b[21] = 0x1 | (1u << 6);
  const std::int32_t lon = -22400000, lat = 534000000, h = 120500;
  Put(b, 24, &lon, 4);
  Put(b, 28, &lat, 4);
  Put(b, 32, &h, 4);
  UbxNavPvt p;
  ASSERT_TRUE(DecodeNavPvt(b.data(), b.size(), &p));
  EXPECT_EQ(p.fix_type, 3);
  EXPECT_TRUE(p.gnss_fix_ok);
  EXPECT_EQ(p.carr_soln, 1);
  EXPECT_NEAR(p.lat_deg, 53.4, 1e-12);
  EXPECT_NEAR(p.lon_deg, -2.24, 1e-12);
  EXPECT_NEAR(p.height_m, 120.5, 1e-12);
  EXPECT_EQ(p.time, GnssTime::FromWeekTow(2414, 138506.0));
  EXPECT_FALSE(DecodeNavPvt(b.data(), 91, &p));
}

std::vector<UbxFrame> SfrbxFrames() {
  UbxFrameReader r(kPyLog, nullptr);
  std::vector<UbxFrame> out;
  UbxFrame f;
  while (r.Next(&f))
    if (f.msg_class == 0x02 && f.msg_id == 0x13) out.push_back(f);
  return out;
}

TEST(UbxNavDecoder, RepeatedBroadcastIsEmittedOnce) {
  const auto frames = SfrbxFrames();
  UbxNavDecoder d;
  d.SetReferenceTime(GnssTime::FromWeekTow(2414, 138488.0));
  for (int pass = 0; pass < 3; ++pass)
    for (const auto& f : frames) d.Add(f.payload.data(), f.payload.size());
  NavData nav;
  d.Drain(&nav);
  EXPECT_EQ(nav.kepler.size(), 12u);  // 3 GPS, 5 Galileo, 4 BeiDou
  EXPECT_EQ(nav.glonass.size(), 8u);
  // G01, G02 and G22 each sent subframe 4 page 18 once (x 3 passes), with the
  // same Klobuchar parameters: handed over once.
  EXPECT_EQ(d.summary().ionosphere_pages, 9u);
  ASSERT_TRUE(nav.klobuchar.valid);
  EXPECT_GT(nav.klobuchar.alpha[0], 0.0);
  EXPECT_GT(nav.klobuchar.beta[0], 0.0);
  EXPECT_EQ(d.summary().ephemerides, 12u);
  EXPECT_EQ(d.summary().galileo_crc_failures, 0u);
  NavData again;
  d.Drain(&again);
  EXPECT_TRUE(again.kepler.empty());
  for (const auto& k : nav.kepler) {
    EXPECT_GT(k.sqrt_a_sqrtm, 5000.0) << k.sat.ToString();  // MEO/IGSO orbits
    EXPECT_LT(k.e, 0.03) << k.sat.ToString();
    EXPECT_LT(std::abs(k.toe - GnssTime::FromWeekTow(2414, 138488.0)), 4 * 3600.0);
  }
}

TEST(UbxNavDecoder, DamagedGalileoPagesFailCrcAndGpsWaitsForConsistentIode) {
  auto frames = SfrbxFrames();
  UbxNavDecoder d;
  d.SetReferenceTime(GnssTime::FromWeekTow(2414, 138488.0));
  std::size_t damaged = 0;
  for (auto& f : frames) {
    if (f.payload[0] == 2) {  // Galileo: flip a data bit of the even page part
      f.payload[8 + 5] ^= 0x04;
      ++damaged;
    } else if (f.payload[0] == 0) {
      // GPS subframe 3: change its IODE (word 10, data bits 1-8) so no set is consistent.
      std::uint32_t w2;
      std::memcpy(&w2, f.payload.data() + 8 + 4, 4);
      // The parity is recomputed: the set must fail on IODE, not on parity.
      if (((w2 >> 8) & 7) == 3) {
        f.payload[8 + 36 + 3] ^= 0x01;
        std::uint32_t w10;
        std::memcpy(&w10, f.payload.data() + 8 + 36, 4);
        const std::uint32_t data = (w10 >> 6) & 0xFFFFFF;
        w10 = (w10 & 0xC0000000u) | (data << 6) | GpsLnavParity(data, w10 >> 30);
        std::memcpy(f.payload.data() + 8 + 36, &w10, 4);
      }
    }
    d.Add(f.payload.data(), f.payload.size());
  }
  NavData nav;
  d.Drain(&nav);
  EXPECT_EQ(d.summary().galileo_crc_failures, damaged);
  for (const auto& k : nav.kepler) {
    EXPECT_NE(k.sat.system, GnssSystem::kGalileo);
    EXPECT_NE(k.sat.system, GnssSystem::kGps);
  }
  EXPECT_EQ(nav.kepler.size(), 4u);  // BeiDou untouched
  EXPECT_EQ(d.summary().parity_failures, 0u);
}

// The parity codes the writer uses hold on every real page of the log, and a
// flipped bit is caught.
TEST(NavParity, HoldsOnRealGpsBeidouAndGlonassWords) {
  std::size_t gps = 0, bds = 0, glo = 0;
  for (const auto& f : SfrbxFrames()) {
    const std::uint8_t* p = f.payload.data();
    std::uint32_t w[16];
    for (int i = 0; i < p[4]; ++i) std::memcpy(&w[i], p + 8 + 4 * i, 4);
    if (p[0] == 0 && p[2] == 0) {  // GPS L1 C/A LNAV
      for (int i = 0; i < 10; ++i) {
        const std::uint32_t data = (w[i] >> 6) & 0xFFFFFF;
        EXPECT_EQ(GpsLnavParity(data, w[i] >> 30), w[i] & 0x3F) << i;
        EXPECT_NE(GpsLnavParity(data ^ 0x800, w[i] >> 30), w[i] & 0x3F) << i;
        ++gps;
      }
    } else if (p[0] == 3) {
      EXPECT_EQ(BeidouBchParity((w[0] >> 4) & 0x7FF), w[0] & 0xF);
      for (int i = 1; i < 10; ++i) {
        EXPECT_EQ(BeidouBchParity((w[i] >> 19) & 0x7FF), (w[i] >> 4) & 0xF);
        EXPECT_EQ(BeidouBchParity((w[i] >> 8) & 0x7FF), w[i] & 0xF);
        ++bds;
      }
    } else if (p[0] == 6) {
      std::uint8_t s[16];
      for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 4; ++k) s[4 * i + k] = static_cast<std::uint8_t>(w[i] >> (24 - 8 * k));
      const std::uint32_t check = (static_cast<std::uint32_t>(s[9] & 0x07) << 5) | (s[10] >> 3);
      EXPECT_EQ(GlonassHamming(s), check);
      s[3] ^= 0x10;
      EXPECT_NE(GlonassHamming(s), check);
      ++glo;
    }
  }
  EXPECT_EQ(gps, 400u);  // 40 LNAV subframes
  EXPECT_EQ(bds, 468u);  // 52 subframes x 9 words
  EXPECT_EQ(glo, 491u);
}

// RTKLIB convbin on the same file: an independent decoder of the GLONASS strings.
TEST(UbxNavDecoder, GlonassStringsMatchConvbin) {
  if (!std::filesystem::exists("/usr/bin/convbin")) GTEST_SKIP() << "convbin not available";
  const std::string obs = test::TmpPath("cb_glo.obs"), nav_path = test::TmpPath("cb_glo.nav");
  ASSERT_EQ(std::system(("/usr/bin/convbin -r ubx -o " + obs + " -n " + nav_path + " " + kPyLog +
                         " > /dev/null 2>&1")
                            .c_str()),
            0);
  const NavData ref = ReadRinexNav(nav_path);
  UbxNavDecoder d;
  d.SetReferenceTime(GnssTime::FromWeekTow(2414, 138488.0));
  for (const auto& f : SfrbxFrames()) d.Add(f.payload.data(), f.payload.size());
  NavData ours;
  d.Drain(&ours);
  EXPECT_EQ(d.summary().glonass_ephemerides, ours.glonass.size());
  ASSERT_EQ(ref.glonass.size(), 8u);
  int compared = 0;
  for (const auto& r : ref.glonass) {
    const GlonassEphemeris* o = nullptr;
    for (const auto& g : ours.glonass)
      if (g.sat == r.sat && g.toe == r.toe) o = &g;
    ASSERT_NE(o, nullptr) << r.sat.ToString() << " " << r.toe.ToString();
    ++compared;
    EXPECT_EQ(o->frequency_k, r.frequency_k) << r.sat.ToString();
    EXPECT_EQ(o->health, r.health) << r.sat.ToString();
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(o->position_m[k], r.position_m[k], 1e-6 * std::abs(r.position_m[k]));
      EXPECT_NEAR(o->velocity_mps[k], r.velocity_mps[k], 1e-9 * std::abs(r.velocity_mps[k]) + 1e-9);
      EXPECT_NEAR(o->acceleration_mps2[k], r.acceleration_mps2[k], 1e-12);
    }
    EXPECT_NEAR(o->tau_n_s, r.tau_n_s, 1e-15) << r.sat.ToString();
    EXPECT_NEAR(o->gamma_n, r.gamma_n, 1e-20) << r.sat.ToString();
  }
  EXPECT_EQ(compared, 8);
  EXPECT_EQ(ours.glonass.size(), 8u);
}

// --- Galileo from the pygnssutils log in single-point positioning ------------
//
// The log's GPS+BeiDou and Galileo+BeiDou solutions sit ~25 m apart. Neither
// is a reference: GPS+BeiDou has 6 satellites for 5 unknowns (position and
// two clocks), one redundancy.
// RTKLIB decodes no Galileo here, but its own GPS+BeiDou SPP of the convbin
// conversion is an independent solution: adding our Galileo ephemerides to
// our GPS+BeiDou moves us towards it, and the Galileo code residuals fit the
// joint solution like the GPS and BeiDou ones.

struct LogSpp {
  std::vector<ObsEpoch> epochs;
  solver::EphemerisStore store;
};
const LogSpp& PyLogWithAllEphemerides() {
  static const LogSpp run = [] {
    LogSpp r;
    UbxReader reader(kPyLog);
    ObsEpoch e;
    NavData nav;
    while (reader.Next(&e)) r.epochs.push_back(e);
    reader.DrainNavData(&nav);
    r.store.Add(nav);
    return r;
  }();
  return run;
}

Eigen::Vector3d MeanSpp(const std::vector<GnssSystem>& systems, double* rms_m = nullptr) {
  const LogSpp& log = PyLogWithAllEphemerides();
  solver::SppSolver::Options o;
  o.systems = systems;
  o.klobuchar = false;  // like the RTKLIB run below (convbin writes no ionosphere)
  const solver::SppSolver spp(o);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double rms = 0;
  int n = 0;
  for (const auto& e : log.epochs) {
    const auto sol = spp.Solve(e, log.store);
    if (!sol.valid) continue;
    sum += sol.position_ecef_m;
    rms += sol.residual_rms_m;
    ++n;
  }
  EXPECT_EQ(n, 75);
  if (rms_m) *rms_m = rms / n;
  return sum / n;
}

// Code residual RMS of one system's satellites about their own clock with the
// antenna held at `position`.
double SystemRms(GnssSystem system, const Eigen::Vector3d& position) {
  const LogSpp& log = PyLogWithAllEphemerides();
  solver::SppSolver::Options o;
  o.systems = {system};
  o.klobuchar = false;
  const solver::SppSolver spp(o);
  double rms = 0;
  int n = 0;
  for (const auto& e : log.epochs) {
    const auto sol = spp.SolveClock(e, log.store, position);
    if (!sol.valid) continue;
    rms += sol.residual_rms_m;
    ++n;
  }
  return n ? rms / n : 1e9;
}

TEST(GalileoSpp, GalileoFitsTheJointSolutionAndMovesItTowardsRtklib) {
  double rms_gec = 0, rms_gc = 0;
  const Eigen::Vector3d gec =
      MeanSpp({GnssSystem::kGps, GnssSystem::kGalileo, GnssSystem::kBeidou}, &rms_gec);
  const Eigen::Vector3d gc = MeanSpp({GnssSystem::kGps, GnssSystem::kBeidou}, &rms_gc);
  EXPECT_LT(rms_gec, 2.5);
  const double gal = SystemRms(GnssSystem::kGalileo, gec);
  const double gps = SystemRms(GnssSystem::kGps, gec);
  const double bds = SystemRms(GnssSystem::kBeidou, gec);
  // A wrong Galileo orbit or clock field would leave its satellites metres
  // off a solution the other systems share.
  EXPECT_LT(gal, 1.5 * std::max(gps, bds));
  EXPECT_LT(gal, 3.0);

  double d_rtklib_gec = -1, d_rtklib_gc = -1;
  if (std::filesystem::exists("/usr/bin/convbin") && std::filesystem::exists("/usr/bin/rnx2rtkp")) {
    const std::string obs = test::TmpPath("gal_spp.obs"), nav = test::TmpPath("gal_spp.nav");
    const std::string conf = test::TmpPath("gal_spp.conf"), pos = test::TmpPath("gal_spp.pos");
    {
      std::ofstream c(conf);
      c << "pos1-navsys =33\npos1-ionoopt =off\n";  // GPS + BeiDou, no ionosphere (none in the log)
    }
    ASSERT_EQ(std::system(("/usr/bin/convbin -r ubx -o " + obs + " -n " + nav + " " + kPyLog +
                           " > /dev/null 2>&1 && /usr/bin/rnx2rtkp -k " + conf + " -p 0 -e -o " +
                           pos + " " + obs + " " + nav + " > /dev/null 2>&1")
                              .c_str()),
              0);
    std::ifstream in(pos);
    std::string line;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '%') continue;
      std::istringstream ls(line);
      std::string date, time;
      double x, y, z;
      if (ls >> date >> time >> x >> y >> z) {
        sum += Eigen::Vector3d(x, y, z);
        ++n;
      }
    }
    ASSERT_EQ(n, 75);
    const Eigen::Vector3d rtklib = sum / n;
    d_rtklib_gec = (gec - rtklib).norm();
    d_rtklib_gc = (gc - rtklib).norm();
    EXPECT_LT(d_rtklib_gec, 6.0);
    EXPECT_LT(d_rtklib_gec, d_rtklib_gc);
  }
  std::printf(
      "GPS+Gal+BDS rms %.2f m (per system about its clock: G %.2f E %.2f C %.2f m); GPS+BDS rms "
      "%.2f m, %.2f m from GPS+Gal+BDS; RTKLIB GPS+BDS SPP %.2f m from ours GPS+Gal+BDS, %.2f m "
      "from ours GPS+BDS\n",
      rms_gec, gps, gal, bds, rms_gc, (gec - gc).norm(), d_rtklib_gec, d_rtklib_gc);
}

}  // namespace
}  // namespace dualheading::io
