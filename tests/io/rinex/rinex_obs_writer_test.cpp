// Round trip: real RINEX -> RinexObsWriter (3.04) -> RinexObsReader gives the
// same header fields and observation values to file precision.
#include "dualheading/io/rinex/rinex_obs_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dualheading/io/rinex/rinex_obs_reader.h"
#include "test_paths.h"

namespace dualheading::io {
namespace {

bool SameValue(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::fabs(a - b) <= 1e-3;
}

void ExpectRoundTrip(const std::string& in_path, const std::string& out_name) {
  const std::string out_path = test::TmpPath(out_name);
  std::vector<ObsEpoch> original;
  RinexObsHeader header;
  {
    RinexObsReader r(in_path);
    header = r.header();
    RinexObsWriter w(out_path, header);
    ObsEpoch e;
    while (r.Next(&e)) {
      w.Write(e);
      original.push_back(e);
    }
    w.Close();
    EXPECT_EQ(w.epochs_written(), original.size());
    EXPECT_EQ(w.values_dropped(), 0u);
  }
  WarningLog log;
  RinexObsReader r(out_path, &log);
  const auto& h = r.header();
  EXPECT_DOUBLE_EQ(h.version, 3.04);
  EXPECT_EQ(h.satellite_system, header.satellite_system);
  EXPECT_EQ(h.marker_name, header.marker_name);
  EXPECT_EQ(h.receiver_type, header.receiver_type);
  EXPECT_EQ(h.receiver_version, header.receiver_version);
  EXPECT_EQ(h.antenna_type, header.antenna_type);
  EXPECT_LT((h.approx_position_ecef_m - header.approx_position_ecef_m).norm(), 1e-4);
  EXPECT_DOUBLE_EQ(h.interval_s, header.interval_s);
  EXPECT_EQ(h.first_obs, header.first_obs);
  EXPECT_EQ(h.last_obs, header.last_obs);
  EXPECT_EQ(h.glonass_k, header.glonass_k);
  EXPECT_EQ(h.leap_seconds, header.leap_seconds);
  EXPECT_EQ(h.phase_shifts.size(), header.phase_shifts.size());
  EXPECT_EQ(h.signal_strength_unit, header.signal_strength_unit);
  for (const auto& [sys, codes] : header.obs_types) {
    std::vector<std::string> standard;
    for (const auto& c : codes)
      if (c.size() == 3 && c[0] != 'X') standard.push_back(c);
    EXPECT_EQ(h.obs_types.at(sys), standard);
  }

  std::size_t i = 0, values = 0;
  ObsEpoch e;
  while (r.Next(&e)) {
    ASSERT_LT(i, original.size());
    const ObsEpoch& o = original[i++];
    ASSERT_EQ(e.time, o.time);
    ASSERT_EQ(e.flag, o.flag);
    ASSERT_EQ(e.sats.size(), o.sats.size());
    for (std::size_t s = 0; s < o.sats.size(); ++s) {
      const SatObs& a = o.sats[s];
      const SatObs& b = e.sats[s];
      ASSERT_EQ(a.sat, b.sat);
      EXPECT_EQ(a.glonass_k, b.glonass_k);
      ASSERT_EQ(a.signals.size(), b.signals.size()) << a.sat.ToString();
      for (std::size_t k = 0; k < a.signals.size(); ++k) {
        const SignalObs& x = a.signals[k];
        const SignalObs& y = b.signals[k];
        EXPECT_EQ(x.signal, y.signal);
        EXPECT_TRUE(SameValue(x.pseudorange_m, y.pseudorange_m));
        EXPECT_TRUE(SameValue(x.phase_cycles, y.phase_cycles));
        EXPECT_TRUE(SameValue(x.doppler_hz, y.doppler_hz));
        EXPECT_TRUE(SameValue(x.snr_dbhz, y.snr_dbhz));
        EXPECT_EQ(x.phase_lli, y.phase_lli);
        EXPECT_EQ(x.signal_strength, y.signal_strength);
        values += 4;
      }
    }
  }
  EXPECT_EQ(i, original.size());
  EXPECT_GT(values, 1000u);
  EXPECT_EQ(log.count(), 0u);
}

TEST(RinexObsWriter, RoundTripSeptentrio304) {
  ExpectRoundTrip(test::DataPath("real/septentrio_static_1m/base.obs"), "roundtrip_base.obs");
}

TEST(RinexObsWriter, RoundTripRinex2ToRinex3) {
  ExpectRoundTrip(test::DataPath("rinex2/07590920.05o"), "roundtrip_rinex2.obs");
}

TEST(RinexObsWriter, SyntheticEpochWithClockAndFractionalTime) {
  RinexObsHeader h;
  h.satellite_system = 'G';
  h.obs_types[GnssSystem::kGps] = {"C1C", "L1C", "D1C", "S1C"};
  const std::string path = test::TmpPath("synthetic.obs");
  ObsEpoch e;
  e.time = GnssTime::FromCalendar({2024, 6, 24, 8, 20, 59.9999999999});
  e.receiver_clock_offset_s = 1.25e-4;
  SatObs s;
  s.sat = SatId{GnssSystem::kGps, 7};
  SignalObs o;
  o.signal = Signal{'1', 'C'};
  o.pseudorange_m = 21000000.123;
  o.phase_cycles = -12.5;
  o.phase_lli = kLliSlip | kLliHalfCycle;
  o.signal_strength = 5;
  s.signals.push_back(o);
  e.sats.push_back(s);
  SatObs galileo;  // no E obs types in the header: dropped and counted
  galileo.sat = SatId{GnssSystem::kGalileo, 3};
  e.sats.push_back(galileo);
  {
    RinexObsWriter w(path, h);
    w.Write(e);
    EXPECT_EQ(w.values_dropped(), 1u);
  }
  RinexObsReader r(path);
  ObsEpoch back;
  ASSERT_TRUE(r.Next(&back));
  EXPECT_EQ(back.time.ToString(TimeScale::kGps, 3), "2024-06-24 08:21:00.000");
  EXPECT_NEAR(back.receiver_clock_offset_s, 1.25e-4, 1e-12);
  ASSERT_EQ(back.sats.size(), 1u);
  const SignalObs* b = back.sats[0].Find(Signal{'1', 'C'});
  ASSERT_NE(b, nullptr);
  EXPECT_DOUBLE_EQ(b->pseudorange_m, 21000000.123);
  EXPECT_DOUBLE_EQ(b->phase_cycles, -12.5);
  EXPECT_TRUE(std::isnan(b->doppler_hz));
  EXPECT_EQ(b->phase_lli, 3);
  EXPECT_EQ(b->signal_strength, 5);
  EXPECT_FALSE(r.Next(&back));
}

TEST(RinexObsWriter, UnwritablePathThrows) {
  RinexObsHeader h;
  h.obs_types[GnssSystem::kGps] = {"C1C"};
  EXPECT_THROW(RinexObsWriter(test::TmpPath("no_such_dir/x.obs"), h), ParseError);
}

}  // namespace
}  // namespace dualheading::io
