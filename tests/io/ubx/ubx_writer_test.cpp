// Tests of the UBX writer: frame checksum, every broadcast record of a real
// multi-GNSS navigation file encoded as SFRBX and decoded back to the same
// values (to the message resolution), RAWX round trip of real observations
// with the loss-of-lock bits, and a written log read by UbxReader.
#include "dualheading/io/ubx/ubx_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <vector>

#include "dualheading/io/constants.h"
#include "dualheading/io/rinex/rinex_nav_reader.h"
#include "dualheading/io/rinex/rinex_obs_reader.h"
#include "dualheading/io/ubx/ubx_messages.h"
#include "dualheading/io/ubx/ubx_reader.h"
#include "test_paths.h"

namespace dualheading::io {
namespace {

const std::string kNav = test::DataPath("real/septentrio_static_1m/base.nav");
const std::string kObs = test::DataPath("real/septentrio_static_1m/base.obs");

TEST(EncodeUbxFrame, SyncLengthAndFletcherChecksum) {
  // MON-VER poll: the checksum every u-blox manual quotes.
  EXPECT_EQ(EncodeUbxFrame(0x0A, 0x04, {}),
            (std::vector<std::uint8_t>{0xB5, 0x62, 0x0A, 0x04, 0x00, 0x00, 0x0E, 0x34}));
  const auto f = EncodeUbxFrame(0x02, 0x13, std::vector<std::uint8_t>(300, 0xA5));
  ASSERT_EQ(f.size(), 308u);
  EXPECT_EQ(f[4] | (f[5] << 8), 300);
}

// Resolution of each field per message, to compare a decoded value with the
// RINEX one it was encoded from.
struct Lsb {
  double af0, af1, af2, harmonic_rad, harmonic_m;
};
Lsb LsbOf(GnssSystem s) {
  switch (s) {
    case GnssSystem::kGalileo:
      return {std::ldexp(1, -34), std::ldexp(1, -46), std::ldexp(1, -59), std::ldexp(1, -29),
              std::ldexp(1, -5)};
    case GnssSystem::kBeidou:
      return {std::ldexp(1, -33), std::ldexp(1, -50), std::ldexp(1, -66), std::ldexp(1, -31),
              std::ldexp(1, -6)};
    default:
      return {std::ldexp(1, -31), std::ldexp(1, -43), std::ldexp(1, -55), std::ldexp(1, -29),
              std::ldexp(1, -5)};
  }
}

std::vector<KeplerEphemeris> DecodeKepler(const std::vector<std::vector<std::uint8_t>>& pages,
                                          const GnssTime& t, UbxNavDecoder* d) {
  d->SetReferenceTime(t);
  for (const auto& p : pages) d->Add(p.data(), p.size());
  NavData out;
  d->Drain(&out);
  return out.kepler;
}

TEST(EncodeSfrbx, EveryBroadcastRecordOfARealNavFileDecodesBack) {
  const NavData nav = ReadRinexNav(kNav);
  std::map<NavMessageType, int> round_trips;
  int geo = 0;
  for (const auto& r : nav.kepler) {
    if (r.sat.system == GnssSystem::kQzss || r.type == NavMessageType::kGalileoFnav) {
      EXPECT_TRUE(EncodeSfrbx(r, r.toe).empty()) << r.sat.ToString();
      continue;
    }
    const GnssTime t = r.toe + 30.0;
    const auto pages = EncodeSfrbx(r, t);
    UbxNavDecoder d;
    const auto got = DecodeKepler(pages, t, &d);
    ASSERT_EQ(got.size(), 1u) << r.sat.ToString() << " " << pages.size() << " pages";
    EXPECT_EQ(d.summary().parity_failures, 0u);
    EXPECT_EQ(d.summary().galileo_crc_failures, 0u);
    const KeplerEphemeris& o = got[0];
    const std::string what = r.sat.ToString() + " toe " + r.toe.ToString();
    ++round_trips[o.type];
    if (o.type == NavMessageType::kBeidouD2) ++geo;
    EXPECT_EQ(o.sat, r.sat);
    EXPECT_EQ(o.toe, r.toe) << what;
    EXPECT_EQ(o.toc, r.toc) << what;
    EXPECT_EQ(o.iode, r.iode) << what;
    EXPECT_EQ(o.health, r.health) << what;
    EXPECT_NEAR(o.accuracy_m, r.accuracy_m, 0.011) << what;
    const Lsb l = LsbOf(r.sat.system);
    const double sc = kPi * std::ldexp(1, -31), rate = kPi * std::ldexp(1, -43);
    EXPECT_NEAR(o.sqrt_a_sqrtm, r.sqrt_a_sqrtm, std::ldexp(1, -19)) << what;
    EXPECT_NEAR(o.e, r.e, std::ldexp(1, -33)) << what;
    EXPECT_NEAR(o.m0_rad, r.m0_rad, sc) << what;
    EXPECT_NEAR(o.omega0_rad, r.omega0_rad, sc) << what;
    EXPECT_NEAR(o.omega_rad, r.omega_rad, sc) << what;
    EXPECT_NEAR(o.i0_rad, r.i0_rad, sc) << what;
    EXPECT_NEAR(o.delta_n_radps, r.delta_n_radps, rate) << what;
    EXPECT_NEAR(o.omega_dot_radps, r.omega_dot_radps, rate) << what;
    EXPECT_NEAR(o.idot_radps, r.idot_radps, rate) << what;
    for (const auto& [a, b] : {std::pair{o.cuc_rad, r.cuc_rad}, std::pair{o.cus_rad, r.cus_rad},
                               std::pair{o.cic_rad, r.cic_rad}, std::pair{o.cis_rad, r.cis_rad}})
      EXPECT_NEAR(a, b, l.harmonic_rad) << what;
    EXPECT_NEAR(o.crc_m, r.crc_m, l.harmonic_m) << what;
    EXPECT_NEAR(o.crs_m, r.crs_m, l.harmonic_m) << what;
    EXPECT_NEAR(o.af0_s, r.af0_s, l.af0) << what;
    EXPECT_NEAR(o.af1_sps, r.af1_sps, l.af1) << what;
    EXPECT_NEAR(o.af2_sps2, r.af2_sps2, l.af2) << what;
    EXPECT_NEAR(o.group_delay_s[0], r.group_delay_s[0], 1e-10) << what;
    if (r.sat.system != GnssSystem::kGps) {
      EXPECT_NEAR(o.group_delay_s[1], r.group_delay_s[1], 1e-10) << what;
    }
  }
  EXPECT_GT(round_trips[NavMessageType::kGpsLnav], 10);
  EXPECT_GT(round_trips[NavMessageType::kGalileoInav], 10);
  EXPECT_GT(round_trips[NavMessageType::kBeidouD1], 10);
  EXPECT_GE(geo, 5);  // C01-C05, C59, C60, C62 go out as D2 pages
  std::printf("round trips: GPS %d, Galileo I/NAV %d, BeiDou D1 %d, D2 %d\n",
              round_trips[NavMessageType::kGpsLnav], round_trips[NavMessageType::kGalileoInav],
              round_trips[NavMessageType::kBeidouD1], geo);
}

TEST(EncodeSfrbx, GlonassStringsDecodeBack) {
  const NavData nav = ReadRinexNav(kNav);
  ASSERT_GT(nav.glonass.size(), 5u);
  for (const auto& r : nav.glonass) {
    const GnssTime t = r.toe + 10.0;
    UbxNavDecoder d;
    d.SetReferenceTime(t);
    for (const auto& p : EncodeSfrbx(r, t)) d.Add(p.data(), p.size());
    NavData out;
    d.Drain(&out);
    ASSERT_EQ(out.glonass.size(), 1u) << r.sat.ToString();
    const GlonassEphemeris& o = out.glonass[0];
    EXPECT_EQ(d.summary().parity_failures, 0u);
    EXPECT_EQ(o.toe, r.toe) << r.sat.ToString();
    EXPECT_EQ(o.frequency_k, r.frequency_k);
    EXPECT_EQ(o.health, r.health);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(o.position_m[k], r.position_m[k], 0.5 * std::ldexp(1e3, -11));
      EXPECT_NEAR(o.velocity_mps[k], r.velocity_mps[k], 0.5 * std::ldexp(1e3, -20));
      EXPECT_NEAR(o.acceleration_mps2[k], r.acceleration_mps2[k], 0.5 * std::ldexp(1e3, -30));
    }
    EXPECT_NEAR(o.tau_n_s, r.tau_n_s, std::ldexp(1, -30));
    EXPECT_NEAR(o.gamma_n, r.gamma_n, std::ldexp(1, -40));
  }
}

TEST(EncodeSfrbx, KlobucharPageDecodesBack) {
  const NavData nav = ReadRinexNav(kNav);
  ASSERT_TRUE(nav.klobuchar.valid);
  const GnssTime t = GnssTime::FromWeekTow(2320, 116400.0);
  const auto page = EncodeGpsIonosphereSfrbx(nav.klobuchar, 5, t);
  UbxNavDecoder d;
  d.SetReferenceTime(t);
  d.Add(page.data(), page.size());
  NavData out;
  d.Drain(&out);
  EXPECT_EQ(d.summary().ionosphere_pages, 1u);
  EXPECT_EQ(d.summary().parity_failures, 0u);
  ASSERT_TRUE(out.klobuchar.valid);
  static constexpr int kAlpha[4] = {-30, -27, -24, -24}, kBeta[4] = {11, 14, 16, 16};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(out.klobuchar.alpha[i], nav.klobuchar.alpha[i], std::ldexp(0.5, kAlpha[i]));
    EXPECT_NEAR(out.klobuchar.beta[i], nav.klobuchar.beta[i], std::ldexp(0.5, kBeta[i]));
  }
  NavData again;
  d.Add(page.data(), page.size());
  d.Drain(&again);
  EXPECT_FALSE(again.klobuchar.valid);  // unchanged parameters are handed over once
}

TEST(EncodeSfrbx, DamagedPagesAreRejected) {
  const NavData nav = ReadRinexNav(kNav);
  for (const auto& r : nav.kepler) {
    if (r.type != NavMessageType::kGpsLnav && r.type != NavMessageType::kBeidouD1) continue;
    auto pages = EncodeSfrbx(r, r.toe);
    pages[1][8 + 4 * 4 + 2] ^= 0x10;  // one data bit of word 5 of subframe 2
    UbxNavDecoder d;
    EXPECT_TRUE(DecodeKepler(pages, r.toe, &d).empty()) << r.sat.ToString();
    EXPECT_EQ(d.summary().parity_failures, 1u) << r.sat.ToString();
  }
}

TEST(RawxEncoder, RealObservationsRoundTripWithLossOfLockBits) {
  RinexObsReader in(kObs);
  RawxEncoder enc;
  RawxEpochBuilder builder;
  ObsEpoch e, back;
  std::map<std::pair<SatId, Signal>, bool> had_phase;
  std::size_t compared = 0, slips = 0, halves = 0, epochs = 0;
  while (in.Next(&e) && epochs < 120) {
    ++epochs;
    const auto payload = enc.Encode(e);
    UbxRawx rawx;
    std::string err;
    ASSERT_TRUE(DecodeRawx(payload.data(), payload.size(), &rawx, &err)) << err;
    EXPECT_EQ(rawx.time, e.time);
    EXPECT_EQ(rawx.leap_s, 18);
    builder.Build(rawx, &back);
    std::map<std::pair<SatId, Signal>, bool> now;
    for (const auto& s : e.sats)
      for (const auto& o : s.signals) {
        if (!ToUbxSignal(s.sat, o.signal)) continue;
        const SatObs* bs = back.Find(s.sat);
        ASSERT_NE(bs, nullptr) << s.sat.ToString();
        const SignalObs* b = bs->Find(o.signal);
        ASSERT_NE(b, nullptr) << s.sat.ToString() << o.signal.ToString();
        ++compared;
        if (o.HasPseudorange()) {
          EXPECT_EQ(b->pseudorange_m, o.pseudorange_m);
        } else {
          EXPECT_FALSE(b->HasPseudorange());
        }
        if (o.HasDoppler()) {
          EXPECT_NEAR(b->doppler_hz, o.doppler_hz, 1e-6 * std::abs(o.doppler_hz) + 1e-3);
        }
        if (o.snr_dbhz == o.snr_dbhz) {
          EXPECT_NEAR(b->snr_dbhz, o.snr_dbhz, 0.5);
        }
        const auto key = std::make_pair(s.sat, o.signal);
        if (o.HasPhase()) {
          EXPECT_EQ(b->phase_cycles, o.phase_cycles);
          const bool expect_slip = (o.phase_lli & kLliSlip) || !had_phase[key];
          EXPECT_EQ((b->phase_lli & kLliSlip) != 0, expect_slip)
              << s.sat.ToString() << " " << e.time.ToString();
          EXPECT_EQ(b->phase_lli & kLliHalfCycle, o.phase_lli & kLliHalfCycle);
          slips += (o.phase_lli & kLliSlip) ? 1 : 0;
          halves += (o.phase_lli & kLliHalfCycle) ? 1 : 0;
          now[key] = true;
        } else {
          EXPECT_FALSE(b->HasPhase());
        }
      }
    had_phase = std::move(now);
  }
  EXPECT_EQ(epochs, 120u);
  EXPECT_GT(compared, 5000u);
  EXPECT_GT(enc.summary().unmapped_signals, 0u);  // GPS L2W, BeiDou B3I
  std::printf(
      "RAWX round trip: %zu epochs, %zu signals, %zu slips and %zu half-cycle flags in "
      "the file, %zu signals without a sigId\n",
      epochs, compared, slips, halves, enc.summary().unmapped_signals);
}

TEST(RawxEncoder, LockTimeRestartsAtSlipsAndSaturates) {
  RawxEncoder enc;
  ObsEpoch e;
  e.sats.push_back(SatObs{{GnssSystem::kGps, 7}, 0, {}});
  SignalObs o;
  o.signal = Signal{'1', 'C'};
  o.pseudorange_m = 2.2e7;
  o.phase_cycles = 1.1e8;
  e.sats[0].signals.push_back(o);
  auto lock_ms = [&](double tow, std::uint8_t lli) {
    e.time = GnssTime::FromWeekTow(2320, tow);
    e.sats[0].signals[0].phase_lli = lli;
    const auto p = enc.Encode(e);
    return p[16 + 24] | (p[16 + 25] << 8);
  };
  EXPECT_EQ(lock_ms(100, 0), 0);
  EXPECT_EQ(lock_ms(101, 0), 1000);
  EXPECT_EQ(lock_ms(102.5, 0), 2500);
  EXPECT_EQ(lock_ms(103, kLliSlip), 0);
  EXPECT_EQ(lock_ms(104, 0), 1000);
  EXPECT_EQ(lock_ms(200, 0), 64500);
}

TEST(UbxWriter, WrittenLogReadsBackWithEphemeridesBeforeTheFirstEpoch) {
  const NavData nav = ReadRinexNav(kNav);
  RinexObsReader in(kObs);
  ObsEpoch e;
  ASSERT_TRUE(in.Next(&e));
  const std::string path = test::TmpPath("writer_readback.ubx");
  std::size_t written = 0;
  {
    UbxWriter w(path);
    for (const auto& s : e.sats)
      for (const auto& k : nav.kepler)
        if (k.sat == s.sat && std::abs(k.toe - e.time) < 7200 &&
            k.type != NavMessageType::kGalileoFnav && w.WriteEphemeris(k, e.time)) {
          ++written;
          break;
        }
    w.WriteEpoch(e);
    w.Close();
  }
  ASSERT_GT(written, 20u);
  WarningLog log;
  UbxReader r(path, &log);
  ObsEpoch got;
  ASSERT_TRUE(r.Next(&got));
  NavData decoded;
  r.DrainNavData(&decoded);
  // GPS needs the RAWX week; its sets were completed before and decode now.
  EXPECT_EQ(decoded.kepler.size(), written);
  EXPECT_EQ(log.count(), 0u);
  EXPECT_EQ(r.frames().summary().checksum_failures, 0u);
  EXPECT_EQ(got.time, e.time);
  EXPECT_FALSE(r.Next(&got));
}

}  // namespace
}  // namespace dualheading::io
