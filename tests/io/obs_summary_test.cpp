// ObsSummary on the real Septentrio log and on synthetic epochs with gaps and
// loss-of-lock flags.
#include "dualheading/io/obs_summary.h"

#include <gtest/gtest.h>

#include "dualheading/io/rinex/rinex_obs_reader.h"
#include "test_paths.h"

namespace dualheading::io {
namespace {

TEST(ObsSummary, SeptentrioBase) {
  RinexObsReader r(test::DataPath("real/septentrio_static_1m/base.obs"));
  ObsSummary s;
  s.SetSource({"base.obs", "RINEX 3.04", r.header().receiver_type, "", r.header().interval_s});
  ObsEpoch e;
  while (r.Next(&e)) s.Add(e);
  EXPECT_EQ(s.epoch_count(), 301u);
  EXPECT_DOUBLE_EQ(s.MedianInterval_s(), 1.0);
  EXPECT_DOUBLE_EQ(s.Rate_hz(), 1.0);
  EXPECT_DOUBLE_EQ(s.Span_s(), 300.0);
  EXPECT_EQ(s.GapCount(), 0u);
  EXPECT_TRUE(s.LargestGaps().empty());
  ASSERT_EQ(s.systems().size(), 5u);
  const auto& gps = s.systems().at(GnssSystem::kGps);
  EXPECT_TRUE(gps.signals.count(Signal{'1', 'C'}));
  EXPECT_TRUE(gps.signals.count(Signal{'2', 'W'}));
  EXPECT_GT(gps.satellites.size(), 5u);
  EXPECT_GT(gps.phase_obs, 1000u);
  const std::string report = s.Report();
  EXPECT_NE(report.find("epochs             301"), std::string::npos) << report;
  EXPECT_NE(report.find("(1 Hz)"), std::string::npos) << report;
  EXPECT_NE(report.find("2024-06-24 08:20:00.000"), std::string::npos) << report;
  EXPECT_NE(report.find("Galileo (E)"), std::string::npos) << report;
}

ObsEpoch MakeEpoch(double t_s, std::uint8_t lli) {
  ObsEpoch e;
  e.time = GnssTime::FromGpsSeconds(1400000000) + t_s;
  SatObs s;
  s.sat = SatId{GnssSystem::kGalileo, 11};
  SignalObs o;
  o.signal = Signal{'1', 'C'};
  o.phase_cycles = 1.0;
  o.phase_lli = lli;
  s.signals.push_back(o);
  o.signal = Signal{'5', 'Q'};
  o.phase_cycles = kMissing;  // no phase: not counted
  o.phase_lli = kLliSlip;
  s.signals.push_back(o);
  e.sats.push_back(s);
  return e;
}

TEST(ObsSummary, GapsAndLossOfLock) {
  ObsSummary::Options opt;
  opt.max_gaps_listed = 2;
  ObsSummary s(opt);
  // 1 s nominal; gaps of 3 s, 10 s and 2 s; 1.4 s is not a gap (< 1.5 x).
  const double times[] = {0, 1, 2, 5, 6, 16, 17, 19, 20.4, 21.4};
  for (double t : times) s.Add(MakeEpoch(t, t == 5 ? kLliSlip : t == 6 ? kLliHalfCycle : 0));
  EXPECT_EQ(s.epoch_count(), 10u);
  EXPECT_DOUBLE_EQ(s.MedianInterval_s(), 1.0);
  EXPECT_EQ(s.GapCount(), 3u);
  const auto gaps = s.LargestGaps();
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_DOUBLE_EQ(gaps[0].duration_s, 10.0);
  EXPECT_DOUBLE_EQ(gaps[0].start - GnssTime::FromGpsSeconds(1400000000), 6.0);
  EXPECT_DOUBLE_EQ(gaps[1].duration_s, 3.0);
  const auto& gal = s.systems().at(GnssSystem::kGalileo);
  EXPECT_EQ(gal.phase_obs, 10u);
  EXPECT_EQ(gal.slip_flags, 1u);
  EXPECT_EQ(gal.half_cycle_flags, 1u);
  EXPECT_EQ(gal.signals.size(), 2u);
  EXPECT_NE(s.Report().find("gaps               3"), std::string::npos) << s.Report();
}

TEST(ObsSummary, HeaderIntervalIsNominal) {
  ObsSummary s;
  ObsSummary::Source src;
  src.header_interval_s = 0.5;
  s.SetSource(src);
  for (double t : {0.0, 1.0, 2.0}) s.Add(MakeEpoch(t, 0));
  EXPECT_DOUBLE_EQ(s.Rate_hz(), 2.0);
  EXPECT_EQ(s.GapCount(), 2u);
}

TEST(ObsSummary, EmptyLog) {
  ObsSummary s;
  EXPECT_EQ(s.epoch_count(), 0u);
  EXPECT_DOUBLE_EQ(s.MedianInterval_s(), 0.0);
  EXPECT_DOUBLE_EQ(s.Rate_hz(), 0.0);
  EXPECT_EQ(s.GapCount(), 0u);
  EXPECT_NE(s.Report().find("epochs             0"), std::string::npos);
}

}  // namespace
}  // namespace dualheading::io
