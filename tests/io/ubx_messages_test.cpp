// Tests of the UBX payload decoders: signal mapping, RAWX fields and the
// loss-of-lock logic on hand-built payloads, NAV-RELPOSNED / NAV-PVT fields,
// and the SFRBX decoder's consistency and de-duplication rules on real pages.
#include "io/ubx_messages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "io/ubx_reader.h"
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
      if (((w2 >> 8) & 7) == 3) f.payload[8 + 36 + 3] ^= 0x01;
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
}

}  // namespace
}  // namespace dualheading::io
