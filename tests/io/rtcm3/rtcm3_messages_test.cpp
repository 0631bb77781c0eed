// Tests of the RTCM 3 payload decoders: CRC-24Q of a real frame, MSM tables,
// lock-time indicators, and MSM / ephemeris decoding of hand-built payloads.
#include "dualheading/io/rtcm3/rtcm3_messages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <vector>

#include "dualheading/io/constants.h"
#include "dualheading/io/nav_message/bit_fields.h"
#include "dualheading/io/nav_message/crc24q.h"
#include "test_paths.h"

namespace dualheading::io {
namespace {

TEST(Crc24q, MatchesCheckValueAndARealFrame) {
  const std::string check = "123456789";
  EXPECT_EQ(Crc24q(reinterpret_cast<const std::uint8_t*>(check.data()), check.size()), 0xCDE703u);
  // The first frame of the bundled stream starts at byte 171 (a 1084 MSM4).
  std::ifstream in(test::DataPath("rtcm/dropped-packets-STR24.rtcm3"), std::ios::binary);
  ASSERT_TRUE(in);
  std::vector<std::uint8_t> data((std::istreambuf_iterator<char>(in)),
                                 std::istreambuf_iterator<char>());
  ASSERT_GT(data.size(), 1000u);
  const std::uint8_t* f = data.data() + 171;
  ASSERT_EQ(f[0], 0xD3);
  const std::size_t length = (static_cast<std::size_t>(f[1] & 3) << 8) | f[2];
  const std::uint32_t sent =
      (std::uint32_t{f[3 + length]} << 16) | (std::uint32_t{f[4 + length]} << 8) | f[5 + length];
  EXPECT_EQ(Crc24q(f, 3 + length), sent);
  EXPECT_EQ(RtcmMessageNumber(f + 3, length), 1084);
  std::vector<std::uint8_t> damaged(f, f + 3 + length);
  damaged[10] ^= 0x10;
  EXPECT_NE(Crc24q(damaged.data(), damaged.size()), sent);
}

TEST(MsmSignal, FollowsTheRtcmTables) {
  auto is = [](GnssSystem s, int id, const char* code) {
    const auto sig = MsmSignal(s, id);
    return sig && sig->ToString() == code;
  };
  EXPECT_TRUE(is(GnssSystem::kGps, 2, "1C"));
  EXPECT_TRUE(is(GnssSystem::kGps, 3, "1P"));
  EXPECT_TRUE(is(GnssSystem::kGps, 4, "1W"));
  EXPECT_TRUE(is(GnssSystem::kGps, 8, "2C"));
  EXPECT_TRUE(is(GnssSystem::kGps, 9, "2P"));
  EXPECT_TRUE(is(GnssSystem::kGps, 10, "2W"));
  EXPECT_TRUE(is(GnssSystem::kGps, 15, "2S"));
  EXPECT_TRUE(is(GnssSystem::kGps, 16, "2L"));
  EXPECT_TRUE(is(GnssSystem::kGps, 17, "2X"));
  EXPECT_TRUE(is(GnssSystem::kGps, 22, "5I"));
  EXPECT_TRUE(is(GnssSystem::kGps, 23, "5Q"));
  EXPECT_TRUE(is(GnssSystem::kGps, 24, "5X"));
  EXPECT_TRUE(is(GnssSystem::kGlonass, 2, "1C"));
  EXPECT_TRUE(is(GnssSystem::kGlonass, 9, "2P"));
  EXPECT_TRUE(is(GnssSystem::kGalileo, 2, "1C"));
  EXPECT_TRUE(is(GnssSystem::kGalileo, 5, "1X"));
  EXPECT_TRUE(is(GnssSystem::kGalileo, 14, "7I"));
  EXPECT_TRUE(is(GnssSystem::kGalileo, 16, "7X"));
  EXPECT_TRUE(is(GnssSystem::kGalileo, 20, "8X"));
  EXPECT_TRUE(is(GnssSystem::kGalileo, 23, "5Q"));
  EXPECT_TRUE(is(GnssSystem::kBeidou, 2, "2I"));
  EXPECT_TRUE(is(GnssSystem::kBeidou, 8, "6I"));
  EXPECT_TRUE(is(GnssSystem::kBeidou, 14, "7I"));
  EXPECT_TRUE(is(GnssSystem::kQzss, 17, "2X"));
  EXPECT_FALSE(MsmSignal(GnssSystem::kGps, 1));
  EXPECT_FALSE(MsmSignal(GnssSystem::kGps, 5));
  EXPECT_FALSE(MsmSignal(GnssSystem::kGlonass, 4));
  EXPECT_FALSE(MsmSignal(GnssSystem::kGps, 33));
}

TEST(MsmLockTime, IndicatorsAreMonotonicAndMatchTheTables) {
  EXPECT_EQ(MsmLockTimeMin_ms(0, false), 0.0);
  EXPECT_EQ(MsmLockTimeMin_ms(1, false), 32.0);
  EXPECT_EQ(MsmLockTimeMin_ms(15, false), 524288.0);
  EXPECT_EQ(MsmLockTimeMin_ms(63, true), 63.0);
  EXPECT_EQ(MsmLockTimeMin_ms(64, true), 64.0);
  EXPECT_EQ(MsmLockTimeMin_ms(96, true), 128.0);
  EXPECT_EQ(MsmLockTimeMin_ms(160, true), 16.0 * 160 - 2048);
  EXPECT_EQ(MsmLockTimeMin_ms(703, true), 1048576.0 * 703 - 671088640);
  for (int i = 1; i <= 704; ++i)
    EXPECT_GT(MsmLockTimeMin_ms(i, true), MsmLockTimeMin_ms(i - 1, true));
  for (int i = 0; i < 15; ++i)
    EXPECT_GT(MsmLockTimeUpper_ms(i, false), MsmLockTimeMin_ms(i, false));
}

// An MSM7 for GPS with two satellites and two signals, three cells used.
std::vector<std::uint8_t> BuildGpsMsm7(bool multiple) {
  BitWriter w;
  w.U(1077, 12);
  w.U(42, 12);         // station
  w.U(430649000, 30);  // TOW ms
  w.U(multiple, 1);
  w.U(0, 3 + 7 + 2 + 2 + 1 + 3);
  w.U((std::uint64_t{1} << (64 - 5)) | (std::uint64_t{1} << (64 - 30)), 64);  // G05, G30
  w.U((1u << (32 - 2)) | (1u << (32 - 16)), 32);                              // 1C, 2L
  w.U(0b11, 2);                                                               // G05: 1C 2L
  w.U(0b10, 2);                                                               // G30: 1C only
  w.U(75, 8);                                                                 // rough integer ms
  w.U(80, 8);
  w.U(0, 4);  // extended info
  w.U(0, 4);
  w.U(512, 10);   // rough mod 1 ms: 0.5 ms
  w.U(256, 10);   // 0.25 ms
  w.S(-120, 14);  // rough rate m/s
  w.S(300, 14);
  const int fine_pr[3] = {1000, -2000, 524287};
  for (int v : fine_pr) w.S(v, 20);
  const int fine_ph[3] = {4000, -8000, -8388608};  // last: invalid
  for (int v : fine_ph) w.S(v, 24);
  const int lock[3] = {700, 100, 5};
  for (int v : lock) w.U(static_cast<std::uint64_t>(v), 10);
  w.U(0, 1);
  w.U(1, 1);
  w.U(0, 1);
  const int cnr[3] = {16 * 45, 16 * 38, 0};
  for (int v : cnr) w.U(static_cast<std::uint64_t>(v), 10);
  const int rate[3] = {1234, -1234, -16384};
  for (int v : rate) w.S(v, 15);
  return w.bytes();
}

TEST(DecodeMsm, DecodesAHandBuiltMsm7) {
  const auto payload = BuildGpsMsm7(true);
  std::string error;
  const auto m = DecodeMsm(payload.data(), payload.size(), &error);
  ASSERT_TRUE(m) << error;
  EXPECT_EQ(m->system, GnssSystem::kGps);
  EXPECT_EQ(m->msm_type, 7);
  EXPECT_EQ(m->station_id, 42);
  EXPECT_EQ(m->epoch_ms, 430649000u);
  EXPECT_TRUE(m->multiple_message);
  ASSERT_EQ(m->sats.size(), 2u);
  EXPECT_EQ(m->sats[0].sat_id, 5);
  EXPECT_EQ(m->sats[1].sat_id, 30);
  ASSERT_EQ(m->sats[0].cells.size(), 2u);
  ASSERT_EQ(m->sats[1].cells.size(), 1u);
  const auto& c0 = m->sats[0].cells[0];
  EXPECT_EQ(c0.signal_id, 2);
  EXPECT_DOUBLE_EQ(c0.pseudorange_ms, 75.5 + 1000 * std::ldexp(1.0, -29));
  EXPECT_DOUBLE_EQ(c0.phaserange_ms, 75.5 + 4000 * std::ldexp(1.0, -31));
  EXPECT_DOUBLE_EQ(c0.phaserange_rate_mps, -120 + 0.1234);
  EXPECT_EQ(c0.lock_indicator, 700);
  EXPECT_FALSE(c0.half_cycle);
  EXPECT_DOUBLE_EQ(c0.cnr_dbhz, 45.0);
  const auto& c1 = m->sats[0].cells[1];
  EXPECT_EQ(c1.signal_id, 16);
  EXPECT_TRUE(c1.half_cycle);
  EXPECT_DOUBLE_EQ(c1.pseudorange_ms, 75.5 - 2000 * std::ldexp(1.0, -29));
  const auto& c2 = m->sats[1].cells[0];
  EXPECT_DOUBLE_EQ(c2.pseudorange_ms, 80.25 + 524287 * std::ldexp(1.0, -29));
  EXPECT_TRUE(std::isnan(c2.phaserange_ms));
  EXPECT_TRUE(std::isnan(c2.cnr_dbhz));
  EXPECT_TRUE(std::isnan(c2.phaserange_rate_mps));
}

TEST(DecodeMsm, RejectsTruncatedPayloadsAndOtherMessages) {
  auto payload = BuildGpsMsm7(false);
  std::string error;
  for (std::size_t cut : {payload.size() - 1, payload.size() / 2, std::size_t{3}}) {
    EXPECT_FALSE(DecodeMsm(payload.data(), cut, &error)) << cut;
    EXPECT_FALSE(error.empty());
  }
  payload[0] = static_cast<std::uint8_t>(1019 >> 4);
  payload[1] = static_cast<std::uint8_t>((payload[1] & 0x0F) | ((1019 & 0xF) << 4));
  EXPECT_FALSE(DecodeMsm(payload.data(), payload.size(), &error));
}

TEST(DecodeKeplerEphemeris, ScalesA1019AndResolvesTheWeek) {
  BitWriter w;
  w.U(1019, 12);
  w.U(7, 6);  // PRN
  w.U(2009 % 1024, 10);
  w.U(0, 4);  // URA index 0: 2.0 m nominal
  w.U(1, 2);
  w.S(-100, 14);         // IDOT
  w.U(55, 8);            // IODE
  w.U(432000 / 16, 16);  // toc
  w.S(0, 8);
  w.S(-3, 16);           // af1
  w.S(123456, 22);       // af0
  w.U(55, 10);           // IODC
  w.S(-640, 16);         // Crs
  w.S(11000, 16);        // delta n
  w.S(-1000000000, 32);  // M0
  w.S(-300, 16);         // Cuc
  w.U(85899346, 32);     // e ~ 0.01
  w.S(400, 16);          // Cus
  w.U(2702000000u, 32);  // sqrt A
  w.U(432000 / 16, 16);  // toe
  w.S(5, 16);
  w.S(1500000000, 32);  // Omega0
  w.S(-5, 16);
  w.S(650000000, 32);  // i0
  w.S(6400, 16);       // Crc
  w.S(-20000000, 32);  // omega
  w.S(-40000, 24);     // Omega dot
  w.S(-10, 8);         // TGD
  w.U(0, 6);
  w.U(0, 1);
  w.U(0, 1);
  const auto ref = GnssTime::FromWeekTow(2009, 430000.0);
  std::string error;
  const auto e = DecodeKeplerEphemeris(w.bytes().data(), w.bytes().size(), ref, &error);
  ASSERT_TRUE(e) << error;
  EXPECT_EQ(e->sat, (SatId{GnssSystem::kGps, 7}));
  EXPECT_EQ(e->toe.Week(), 2009);
  EXPECT_DOUBLE_EQ(e->toe.Tow(), 432000.0);
  EXPECT_DOUBLE_EQ(e->af0_s, 123456 * std::ldexp(1.0, -31));
  EXPECT_DOUBLE_EQ(e->m0_rad, -1000000000 * std::ldexp(1.0, -31) * kPi);
  EXPECT_DOUBLE_EQ(e->sqrt_a_sqrtm, 2702000000.0 * std::ldexp(1.0, -19));
  EXPECT_DOUBLE_EQ(e->omega_dot_radps, -40000 * std::ldexp(1.0, -43) * kPi);
  EXPECT_DOUBLE_EQ(e->group_delay_s[0], -10 * std::ldexp(1.0, -31));
  EXPECT_EQ(e->iode, 55);
  // Bug fixed: URA index 0 read as 2.4 m (the range's upper bound), not the
  // 2.0 m RINEX and the UBX decoder give (tests/io/nav_message/accuracy_test.cpp).
  EXPECT_EQ(e->accuracy_m, 2.0);
  EXPECT_DOUBLE_EQ(e->fit_interval_h, 4.0);
  // The same message read 1024 weeks later resolves to that era.
  const auto later = DecodeKeplerEphemeris(w.bytes().data(), w.bytes().size(),
                                           ref + 1024 * kSecondsPerWeek, &error);
  ASSERT_TRUE(later);
  EXPECT_EQ(later->toe.Week(), 2009 + 1024);
  EXPECT_FALSE(DecodeKeplerEphemeris(w.bytes().data(), 40, ref, &error));
}

TEST(DecodeGlonassEphemeris, ReadsSignMagnitudeStateAndTb) {
  BitWriter w;
  w.U(1020, 12);
  w.U(3, 6);
  w.U(5 + 7, 5);  // channel +5
  w.U(0, 1 + 1 + 2 + 12);
  w.U(0, 1);  // Bn
  w.U(0, 1);
  w.U(95, 7);  // tb = 95 * 15 min = 23:45 Moscow time
  const std::int64_t vel[3] = {-1000000, 2000000, 3};
  const std::int64_t pos[3] = {10000000, -20000000, 30000000};
  const std::int64_t acc[3] = {-1, 2, 0};
  for (int i = 0; i < 3; ++i) {
    w.SM(vel[i], 24);
    w.SM(pos[i], 27);
    w.SM(acc[i], 5);
  }
  w.U(0, 1);
  w.SM(-7, 11);  // gamma
  w.U(0, 3);
  w.SM(-5000, 22);  // tau
  w.U(0, 5 + 5 + 1 + 4 + 11 + 2 + 1 + 11 + 32 + 5 + 22 + 1 + 7);
  // 2018-07-12 20:40 GPST = 23:40 Moscow (-18 s leap) : nearest tb instant is 5 min later.
  const auto ref = GnssTime::FromCalendar({2018, 7, 12, 20, 40, 0.0});
  std::string error;
  const auto g = DecodeGlonassEphemeris(w.bytes().data(), w.bytes().size(), ref, &error);
  ASSERT_TRUE(g) << error;
  EXPECT_EQ(g->sat.prn, 3);
  EXPECT_EQ(g->frequency_k, 5);
  EXPECT_DOUBLE_EQ(g->position_m[1], -20000000 * std::ldexp(1.0, -11) * 1e3);
  EXPECT_DOUBLE_EQ(g->velocity_mps[0], -1000000 * std::ldexp(1.0, -20) * 1e3);
  EXPECT_DOUBLE_EQ(g->acceleration_mps2[0], -1 * std::ldexp(1.0, -30) * 1e3);
  EXPECT_DOUBLE_EQ(g->tau_n_s, -5000 * std::ldexp(1.0, -30));
  EXPECT_DOUBLE_EQ(g->gamma_n, -7 * std::ldexp(1.0, -40));
  const auto cal = g->toe.ToCalendar(TimeScale::kGlonass);
  EXPECT_EQ(cal.day, 12);
  EXPECT_EQ(cal.hour, 23);
  EXPECT_EQ(cal.minute, 45);
  EXPECT_NEAR(cal.second, 0.0, 1e-9);
}

}  // namespace
}  // namespace dualheading::io
