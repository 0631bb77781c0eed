// Tests of Rtcm3Reader on the bundled Trimble NetR9 MSM4 stream: message
// counts, epoch assembly, damaged copies, a cross-check against RTKLIB's
// convbin (observations and ephemerides) and single-point positions from
// the stream's own ephemerides against its 1006 station position.
#include "dualheading/io/rtcm3/rtcm3_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <tuple>

#include "dualheading/io/constants.h"
#include "dualheading/io/nav_message/bit_fields.h"
#include "dualheading/io/nav_message/crc24q.h"
#include "dualheading/io/obs_source_factory.h"
#include "dualheading/io/rinex/rinex_nav_reader.h"
#include "dualheading/io/rinex/rinex_obs_reader.h"
#include "dualheading/solver/gnss/ephemeris_store.h"
#include "dualheading/solver/gnss/spp.h"
#include "test_paths.h"

namespace dualheading::io {
namespace {

std::string StreamPath() { return test::DataPath("rtcm/dropped-packets-STR24.rtcm3"); }

std::vector<char> ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteAll(const std::string& path, const std::vector<char>& data) {
  std::ofstream out(path, std::ios::binary);
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
}

struct ReadStats {
  std::size_t epochs = 0;
  std::size_t kepler = 0, glonass = 0, distinct_kepler = 0;
  std::map<int, std::size_t> counts;
  std::size_t crc_errors = 0, truncated = 0, warnings = 0;
};

ReadStats ReadThrough(const std::string& path) {
  WarningLog log;
  Rtcm3Reader reader(path, &log);
  ReadStats s;
  ObsEpoch epoch;
  NavData nav;
  std::optional<GnssTime> last;
  while (reader.Next(&epoch)) {
    if (last) {
      EXPECT_GT(epoch.time, *last);
    }
    last = epoch.time;
    ++s.epochs;
    reader.DrainNavData(&nav);
  }
  s.kepler = nav.kepler.size();
  std::set<std::tuple<SatId, NavMessageType, int, GnssTime>> distinct;
  for (const auto& k : nav.kepler) distinct.insert({k.sat, k.type, k.iode, k.toe});
  s.distinct_kepler = distinct.size();
  s.glonass = nav.glonass.size();
  s.counts = reader.message_counts();
  s.crc_errors = reader.framer().crc_errors();
  s.truncated = reader.framer().truncated_frames();
  s.warnings = log.count();
  return s;
}

TEST(Rtcm3Reader, CountsEveryMessageOfTheRealStream) {
  const ReadStats s = ReadThrough(StreamPath());
  const std::map<int, std::size_t> expected = {
      {1006, 131},  {1008, 131},  {1013, 132},  {1019, 363}, {1020, 242},  {1033, 131},
      {1042, 42},   {1044, 4},    {1045, 34},   {1046, 34},  {1074, 1311}, {1084, 1312},
      {1094, 1312}, {1114, 1312}, {1124, 1312}, {1230, 131}};
  EXPECT_EQ(s.counts, expected);
  EXPECT_EQ(s.crc_errors, 0u);
  EXPECT_EQ(s.truncated, 0u);
  EXPECT_EQ(s.warnings, 0u);
  // 1 Hz, 23:37:28 to 23:59:19 GPST; the log starts after the first
  // epoch's GPS message, so that epoch has the other systems only.
  EXPECT_EQ(s.epochs, 1312u);
  // 1019 is repeated every few seconds, each (satellite, IODE) is handed
  // over once.
  EXPECT_EQ(s.kepler, s.distinct_kepler);
  EXPECT_GT(s.kepler, 40u);
  EXPECT_LT(s.kepler, 100u);
  EXPECT_GE(s.glonass, 13u);
  EXPECT_LT(s.glonass, 60u);
}

TEST(Rtcm3Reader, DatesEpochsFromTheStreamAndAssemblesAllSystems) {
  WarningLog log;
  Rtcm3Reader reader(StreamPath(), &log);
  ObsEpoch first, epoch;
  ASSERT_TRUE(reader.Next(&first));
  ASSERT_TRUE(reader.reference_time());
  EXPECT_EQ(first.time.Week(), 2009);
  EXPECT_EQ(first.time.ToString(), "2018-07-12 23:37:28.000");
  EXPECT_EQ(first.Find({GnssSystem::kGps, 1}), nullptr);  // its 1074 precedes the log
  std::set<GnssSystem> systems;
  std::size_t n = 1;
  while (reader.Next(&epoch)) {
    ++n;
    for (const auto& s : epoch.sats) systems.insert(s.sat.system);
    if (n == 600) {
      EXPECT_DOUBLE_EQ(epoch.time - first.time, 599.0);
      EXPECT_GT(epoch.sats.size(), 30u);
    }
  }
  EXPECT_EQ(systems,
            (std::set<GnssSystem>{GnssSystem::kGps, GnssSystem::kGlonass, GnssSystem::kGalileo,
                                  GnssSystem::kQzss, GnssSystem::kBeidou}));
  ASSERT_TRUE(reader.station_position());
  EXPECT_NEAR(reader.station_position()->arp_ecef_m.norm(), 6.37e6, 2e4);
}

TEST(Rtcm3Reader, ApproximateTimeGivesTheSameEpochs) {
  Rtcm3Reader::Options options;
  options.approximate_time = GnssTime::FromCalendar({2018, 7, 10, 0, 0, 0.0});
  Rtcm3Reader with(StreamPath(), nullptr, options);
  Rtcm3Reader without(StreamPath(), nullptr);
  ObsEpoch a, b;
  for (int i = 0; i < 50; ++i) {
    ASSERT_TRUE(with.Next(&a));
    ASSERT_TRUE(without.Next(&b));
    EXPECT_EQ(a.time, b.time);
    EXPECT_EQ(a.sats.size(), b.sats.size());
  }
}

TEST(Rtcm3Reader, OpenObsSourceDetectsRtcm) {
  EXPECT_EQ(DetectObsFormat(StreamPath()), ObsFormat::kRtcm3);
  WarningLog log;
  auto source = OpenObsSource(StreamPath(), &log);
  ObsEpoch epoch;
  ASSERT_TRUE(source->Next(&epoch));
  EXPECT_FALSE(epoch.sats.empty());
}

// ---- hand-built MSM7 frames ------------------------------------------------

// One-satellite, one-signal (signal ID 2 = 1C) MSM7 in a transport frame.
std::vector<char> Msm7Frame(int message, std::uint32_t epoch_field, bool multiple, int sat_id,
                            int ext_info, int lock, bool half_cycle) {
  BitWriter w;
  w.U(static_cast<std::uint64_t>(message), 12);
  w.U(0, 12);
  w.U(epoch_field, 30);  // GLONASS: 3-bit day + 27-bit time of day
  w.U(multiple, 1);
  w.U(0, 18);
  w.U(std::uint64_t{1} << (64 - sat_id), 64);
  w.U(1u << 30, 32);
  w.U(1, 1);  // cell mask
  w.U(70, 8);
  w.U(static_cast<std::uint64_t>(ext_info), 4);
  w.U(100, 10);
  w.S(-500, 14);
  w.S(1000, 20);
  w.S(2000, 24);
  w.U(static_cast<std::uint64_t>(lock), 10);
  w.U(half_cycle, 1);
  w.U(16 * 44, 10);
  w.S(-2500, 15);
  std::vector<std::uint8_t> frame = {0xD3, static_cast<std::uint8_t>(w.bytes().size() >> 8),
                                     static_cast<std::uint8_t>(w.bytes().size() & 0xFF)};
  frame.insert(frame.end(), w.bytes().begin(), w.bytes().end());
  const std::uint32_t crc = Crc24q(frame.data(), frame.size());
  frame.push_back(static_cast<std::uint8_t>(crc >> 16));
  frame.push_back(static_cast<std::uint8_t>(crc >> 8));
  frame.push_back(static_cast<std::uint8_t>(crc));
  return {frame.begin(), frame.end()};
}

TEST(Rtcm3Reader, AssemblesMsm7AcrossSystemsWithSlipsAndGlonassChannels) {
  // GPS TOW 430649 s (Thursday 23:37:29 GPST) is Friday 02:37:11 in
  // UTC(SU) + 3 h (GPS - UTC = 18 s in 2018).
  const std::uint32_t gps_tow_ms = 430649000u;
  const std::uint32_t glo_field = (5u << 27) | 9431000u;
  std::vector<char> data = {'$', 'G', 'P', '\n'};  // non-RTCM bytes are skipped
  auto add = [&](const std::vector<char>& f) { data.insert(data.end(), f.begin(), f.end()); };
  add(Msm7Frame(1077, gps_tow_ms, true, 5, 0, 600, false));
  add(Msm7Frame(1087, glo_field, false, 3, 5 + 7, 600, false));
  add(Msm7Frame(1077, gps_tow_ms + 1000, true, 5, 0, 601, true));
  add(Msm7Frame(1087, glo_field + 1000, false, 3, 5 + 7, 100, false));  // lock fell
  add(Msm7Frame(1077, gps_tow_ms + 2000, false, 5, 0, 602, false));
  const std::string path = test::TmpPath("rtcm_msm7.rtcm3");
  WriteAll(path, data);
  Rtcm3Reader::Options options;
  options.approximate_time = GnssTime::FromCalendar({2018, 7, 11, 12, 0, 0.0});
  WarningLog log;
  Rtcm3Reader reader(path, &log, options);
  ObsEpoch e1, e2, e3, e4;
  ASSERT_TRUE(reader.Next(&e1));
  ASSERT_TRUE(reader.Next(&e2));
  ASSERT_TRUE(reader.Next(&e3));
  EXPECT_FALSE(reader.Next(&e4));
  EXPECT_EQ(log.count(), 0u);
  EXPECT_EQ(e1.time, GnssTime::FromWeekTow(2009, 430649.0));
  EXPECT_DOUBLE_EQ(e2.time - e1.time, 1.0);
  ASSERT_EQ(e1.sats.size(), 2u);  // GPS and GLONASS in one epoch
  const SatObs* g = e1.Find({GnssSystem::kGps, 5});
  const SatObs* r = e1.Find({GnssSystem::kGlonass, 3});
  ASSERT_TRUE(g && r);
  EXPECT_EQ(r->glonass_k, 5);
  const SignalObs& gl = r->signals.at(0);
  EXPECT_EQ(gl.signal.ToString(), "1C");
  const double range_m =
      kSpeedOfLight_mps * 1e-3 * (70 + 100 / 1024.0 + 2000 * std::ldexp(1.0, -31));
  EXPECT_NEAR(gl.phase_cycles, range_m / *Wavelength_m(GnssSystem::kGlonass, '1', 5), 1e-6);
  EXPECT_NEAR(gl.doppler_hz, (500 + 0.25) / *Wavelength_m(GnssSystem::kGlonass, '1', 5), 1e-6);
  EXPECT_DOUBLE_EQ(gl.snr_dbhz, 44.0);
  const SignalObs& gp = g->signals.at(0);
  EXPECT_NEAR(gp.pseudorange_m,
              kSpeedOfLight_mps * 1e-3 * (70 + 100 / 1024.0 + 1000 * std::ldexp(1.0, -29)), 1e-6);
  EXPECT_EQ(gp.phase_lli, 0);
  // Epoch 2: GPS half-cycle flag, GLONASS lock time went down.
  EXPECT_EQ(e2.Find({GnssSystem::kGps, 5})->signals.at(0).phase_lli, kLliHalfCycle);
  EXPECT_EQ(e2.Find({GnssSystem::kGlonass, 3})->signals.at(0).phase_lli, kLliSlip);
  // Epoch 3 (GPS only, last message) is complete at its multiple-message bit 0.
  ASSERT_EQ(e3.sats.size(), 1u);
  EXPECT_EQ(e3.sats[0].signals.at(0).phase_lli, 0);
}

TEST(Rtcm3Reader, CliInfoAndSolveAcceptRtcm) {
  if (!std::ifstream(test::CliPath())) GTEST_SKIP() << "CLI not built: " << test::CliPath();
  const std::string out = test::TmpPath("rtcm_info.txt");
  ASSERT_EQ(std::system((test::CliPath() + " info " + StreamPath() + " > " + out).c_str()), 0);
  const auto text = ReadAll(out);
  const std::string info(text.begin(), text.end());
  EXPECT_NE(info.find("RTCM"), std::string::npos) << info;
  EXPECT_NE(info.find("1312"), std::string::npos) << info;
  // The same log as base and rover: the pipeline runs on the stream's own
  // ephemerides (no --nav) over every epoch.
  const std::string csv = test::TmpPath("rtcm_solve.csv");
  const std::string cmd = test::CliPath() + " solve --quiet --base " + StreamPath() + " --rover " +
                          StreamPath() + " --baseline-length 1 --output " + csv;
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto rows = ReadAll(csv);
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 1313);  // header + 1312 epochs
}

// ---- damaged copies -------------------------------------------------------

TEST(Rtcm3Reader, SurvivesTruncationAtManyOffsets) {
  const auto data = ReadAll(StreamPath());
  const ReadStats full = ReadThrough(StreamPath());
  for (std::size_t cut :
       {std::size_t{0}, std::size_t{1}, std::size_t{172}, std::size_t{175}, std::size_t{500},
        std::size_t{40000}, data.size() / 2, data.size() - 1000, data.size() - 200}) {
    const std::string path = test::TmpPath("rtcm_cut_" + std::to_string(cut) + ".rtcm3");
    WriteAll(path, std::vector<char>(data.begin(), data.begin() + static_cast<long>(cut)));
    const ReadStats s = ReadThrough(path);
    EXPECT_LE(s.epochs, full.epochs) << cut;
    EXPECT_EQ(s.crc_errors, 0u) << cut;
    EXPECT_LE(s.truncated, 1u) << cut;
    if (cut > data.size() / 4) {
      EXPECT_GT(s.epochs, full.epochs * cut / data.size() - 5) << cut;
    }
  }
}

TEST(Rtcm3Reader, SkipsGarbageBetweenFrames) {
  const auto data = ReadAll(StreamPath());
  std::vector<char> garbled;
  std::mt19937 rng(7);
  std::size_t i = 0, insertions = 0;
  while (i < data.size()) {
    const std::size_t n = std::min<std::size_t>(data.size() - i, 5000);
    garbled.insert(garbled.end(), data.begin() + static_cast<long>(i),
                   data.begin() + static_cast<long>(i + n));
    i += n;
    // Random bytes, including fake preambles, inside and between frames
    // would both be covered: only whole-frame positions keep frames intact,
    // so insert at the next preamble.
    while (i < data.size() && static_cast<unsigned char>(data[i]) != 0xD3)
      garbled.push_back(data[i++]);
    for (int k = 0; k < 37; ++k) garbled.push_back(static_cast<char>(k == 5 ? 0xD3 : rng() & 0xFF));
    ++insertions;
  }
  const std::string path = test::TmpPath("rtcm_garbage.rtcm3");
  WriteAll(path, garbled);
  const ReadStats full = ReadThrough(StreamPath());
  const ReadStats s = ReadThrough(path);
  EXPECT_GT(insertions, 200u);
  // Some 0xD3 found inside frames may have cut a frame in two (its CRC then
  // fails); nearly all epochs survive.
  EXPECT_GT(s.epochs + 20, full.epochs);
  EXPECT_GT(s.counts.at(1074) + 60, full.counts.at(1074));
}

TEST(Rtcm3Reader, FlippedBitsGiveCrcWarningsAndReadingGoesOn) {
  auto data = ReadAll(StreamPath());
  std::mt19937 rng(11);
  const int flips = 50;
  for (int k = 0; k < flips; ++k) {
    const std::size_t pos = 200 + rng() % (data.size() - 400);
    data[pos] = static_cast<char>(data[pos] ^ (1 << (rng() % 8)));
  }
  const std::string path = test::TmpPath("rtcm_flipped.rtcm3");
  WriteAll(path, data);
  WarningLog log;
  Rtcm3Reader reader(path, &log);
  ObsEpoch epoch;
  std::size_t epochs = 0;
  while (reader.Next(&epoch)) ++epochs;
  const ReadStats full = ReadThrough(StreamPath());
  EXPECT_GE(reader.framer().crc_errors(), 40u);
  EXPECT_LE(reader.framer().crc_errors(), static_cast<std::size_t>(flips));
  EXPECT_GE(log.count(), reader.framer().crc_errors());
  ASSERT_FALSE(log.messages().empty());
  EXPECT_NE(log.messages()[0].find("byte offset"), std::string::npos);
  EXPECT_GT(epochs + 60, full.epochs);
}

TEST(Rtcm3Reader, RandomNoiseNeverCrashes) {
  std::mt19937 rng(3);
  std::vector<char> noise(200000);
  for (auto& c : noise) c = static_cast<char>(rng() & 0xFF);
  const std::string path = test::TmpPath("rtcm_noise.rtcm3");
  WriteAll(path, noise);
  WarningLog log;
  Rtcm3Reader reader(path, &log);
  ObsEpoch epoch;
  EXPECT_FALSE(reader.Next(&epoch));
  EXPECT_GT(reader.framer().skipped_bytes(), 190000u);
}

// ---- cross-check against RTKLIB convbin ------------------------------------

struct Convbin {
  std::string obs, nav;
};

// Converts the stream once with RTKLIB's convbin; nullopt if it is missing.
std::optional<Convbin> RunConvbin() {
  static std::optional<Convbin> result;
  static bool ran = false;
  if (ran) return result;
  ran = true;
  if (std::system("command -v convbin > /dev/null 2>&1") != 0) return std::nullopt;
  Convbin c{test::TmpPath("rtcm_convbin.obs"), test::TmpPath("rtcm_convbin.nav")};
  const std::string cmd = "convbin -r rtcm3 -tr 2018/07/12 00:00:00 -v 3.04 -o " + c.obs + " -n " +
                          c.nav + " " + StreamPath() + " > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) return std::nullopt;
  result = c;
  return result;
}

TEST(Rtcm3Reader, ObservationsMatchConvbin) {
  const auto cb = RunConvbin();
  if (!cb) GTEST_SKIP() << "RTKLIB convbin not installed";
  RinexObsReader rinex(cb->obs);
  Rtcm3Reader reader(StreamPath());
  std::map<GnssTime, ObsEpoch> ours;
  ObsEpoch e;
  while (reader.Next(&e)) ours[e.time] = e;
  std::size_t epochs = 0, signals = 0, codes = 0, phases = 0, missing = 0, extra = 0;
  std::size_t glonass_phase_before_1020 = 0, slips_agree = 0, slips_differ = 0;
  double max_code = 0, max_phase = 0;
  while (rinex.Next(&e)) {
    const auto it = ours.find(e.time);
    ASSERT_NE(it, ours.end()) << e.time.ToString();
    ++epochs;
    std::size_t ours_signals = 0, theirs_signals = 0;
    for (const auto& sat : it->second.sats) ours_signals += sat.signals.size();
    for (const auto& sat : e.sats) {
      const SatObs* mine = it->second.Find(sat.sat);
      for (const auto& o : sat.signals) {
        if (!o.HasPseudorange() && !o.HasPhase()) continue;
        ++theirs_signals;
        const SignalObs* m = mine ? mine->Find(o.signal) : nullptr;
        if (!m) {
          ++missing;
          continue;
        }
        ++signals;
        if (o.HasPseudorange()) {
          ASSERT_TRUE(m->HasPseudorange());
          max_code = std::max(max_code, std::abs(m->pseudorange_m - o.pseudorange_m));
          ++codes;
        }
        if (o.HasPhase() && m->HasPhase()) {
          max_phase = std::max(max_phase, std::abs(m->phase_cycles - o.phase_cycles));
          ++phases;
          // Slip flags from the lock-time indicator: convbin flags every
          // signal of its first epoch, and GLONASS phases it had before the
          // first 1020 make its and our first phase differ; elsewhere the
          // flags must agree.
          const bool ours_slip = (m->phase_lli & kLliSlip) != 0;
          const bool their_slip = (o.phase_lli & kLliSlip) != 0;
          if (epochs > 1 && sat.sat.system != GnssSystem::kGlonass) {
            if (ours_slip && their_slip) ++slips_agree;
            if (ours_slip != their_slip) ++slips_differ;
          }
        } else if (o.HasPhase() && sat.sat.system == GnssSystem::kGlonass) {
          // convbin reads the whole file first and knows each GLONASS
          // channel from the start; a streaming reader only after that
          // satellite's first 1020.
          ++glonass_phase_before_1020;
        } else if (o.HasPhase() != m->HasPhase()) {
          ++extra;
        }
      }
    }
    if (ours_signals > theirs_signals) extra += ours_signals - theirs_signals;
  }
  RecordProperty("max_code_diff_m", std::to_string(max_code));
  RecordProperty("max_phase_diff_cycles", std::to_string(max_phase));
  EXPECT_GE(epochs, 1309u);
  EXPECT_GT(signals, 100000u);
  EXPECT_EQ(missing, 0u);
  EXPECT_EQ(extra, 0u);
  EXPECT_GT(phases, signals * 9 / 10);
  EXPECT_LT(glonass_phase_before_1020, signals / 50);
  EXPECT_GT(slips_agree, 50u);
  EXPECT_EQ(slips_differ, 0u);
  EXPECT_LT(max_code, 1e-3);
  EXPECT_LT(max_phase, 1e-3);
  std::cout << "epochs " << epochs << " signals " << signals << " codes " << codes << " phases "
            << phases << " (GLONASS without channel yet " << glonass_phase_before_1020
            << ") slips agreeing " << slips_agree << " differing " << slips_differ << " max |dP| "
            << max_code << " m, max |dL| " << max_phase << " cycles\n";
}

TEST(Rtcm3Reader, EphemeridesMatchConvbin) {
  const auto cb = RunConvbin();
  if (!cb) GTEST_SKIP() << "RTKLIB convbin not installed";
  WarningLog log;
  const NavData theirs = ReadRinexNav(cb->nav, &log);
  Rtcm3Reader reader(StreamPath());
  NavData ours;
  ObsEpoch e;
  while (reader.Next(&e)) reader.DrainNavData(&ours);
  ASSERT_FALSE(theirs.kepler.empty());
  std::size_t matched = 0;
  for (const auto& t : theirs.kepler) {
    const KeplerEphemeris* m = nullptr;
    for (const auto& o : ours.kepler)
      if (o.sat == t.sat && o.toe == t.toe && o.iode == t.iode && o.type == t.type) m = &o;
    ASSERT_NE(m, nullptr) << t.sat.ToString() << " " << t.toe.ToString() << " iode " << t.iode;
    ++matched;
    auto near = [](double a, double b) { return std::abs(a - b) <= 1e-11 * std::abs(b) + 1e-20; };
    EXPECT_EQ(m->toc, t.toc) << t.sat.ToString();
    EXPECT_TRUE(near(m->af0_s, t.af0_s)) << t.sat.ToString();
    EXPECT_TRUE(near(m->af1_sps, t.af1_sps));
    EXPECT_TRUE(near(m->af2_sps2, t.af2_sps2));
    EXPECT_TRUE(near(m->sqrt_a_sqrtm, t.sqrt_a_sqrtm));
    EXPECT_TRUE(near(m->e, t.e));
    EXPECT_TRUE(near(m->i0_rad, t.i0_rad));
    EXPECT_TRUE(near(m->omega0_rad, t.omega0_rad));
    EXPECT_TRUE(near(m->omega_rad, t.omega_rad));
    EXPECT_TRUE(near(m->m0_rad, t.m0_rad)) << t.sat.ToString();
    EXPECT_TRUE(near(m->delta_n_radps, t.delta_n_radps));
    EXPECT_TRUE(near(m->omega_dot_radps, t.omega_dot_radps));
    EXPECT_TRUE(near(m->idot_radps, t.idot_radps));
    EXPECT_TRUE(near(m->cuc_rad, t.cuc_rad));
    EXPECT_TRUE(near(m->cus_rad, t.cus_rad));
    EXPECT_TRUE(near(m->crc_m, t.crc_m));
    EXPECT_TRUE(near(m->crs_m, t.crs_m));
    EXPECT_TRUE(near(m->cic_rad, t.cic_rad));
    EXPECT_TRUE(near(m->cis_rad, t.cis_rad));
    EXPECT_TRUE(near(m->group_delay_s[0], t.group_delay_s[0])) << t.sat.ToString();
    EXPECT_EQ(m->health, t.health) << t.sat.ToString();
  }
  std::size_t glo_matched = 0;
  for (const auto& t : theirs.glonass) {
    const GlonassEphemeris* m = nullptr;
    for (const auto& o : ours.glonass)
      if (o.sat == t.sat && o.toe == t.toe) m = &o;
    ASSERT_NE(m, nullptr) << t.sat.ToString() << " " << t.toe.ToString();
    ++glo_matched;
    for (int i = 0; i < 3; ++i) {
      // RINEX keeps 12 significant digits (of km, km/s, km/s^2).
      EXPECT_NEAR(m->position_m[i], t.position_m[i], 1e-11 * std::abs(t.position_m[i]) + 1e-6);
      EXPECT_NEAR(m->velocity_mps[i], t.velocity_mps[i], 1e-11 * std::abs(t.velocity_mps[i]));
      EXPECT_NEAR(m->acceleration_mps2[i], t.acceleration_mps2[i], 1e-12);
    }
    EXPECT_NEAR(m->tau_n_s, t.tau_n_s, 1e-15);
    EXPECT_NEAR(m->gamma_n, t.gamma_n, 1e-18);
    EXPECT_EQ(m->frequency_k, t.frequency_k);
  }
  std::cout << "kepler matched " << matched << " of ours " << ours.kepler.size() << ", glonass "
            << glo_matched << " of ours " << ours.glonass.size() << "\n";
  EXPECT_GT(matched, 20u);
  EXPECT_GT(glo_matched, 10u);
  // Nothing beyond what convbin found, and each record once.
  EXPECT_EQ(ours.kepler.size(), theirs.kepler.size());
  EXPECT_EQ(ours.glonass.size(), theirs.glonass.size());
}

// ---- positions from the stream alone ---------------------------------------

TEST(Rtcm3Reader, SinglePointPositionsFromItsOwnEphemeridesMatchTheStation) {
  Rtcm3Reader reader(StreamPath());
  solver::EphemerisStore store;
  solver::SppSolver spp;
  ObsEpoch epoch;
  std::size_t solved = 0, epochs = 0;
  double max_err = 0, sum_err = 0;
  std::optional<Eigen::Vector3d> last;
  while (reader.Next(&epoch)) {
    ++epochs;
    NavData nav;
    reader.DrainNavData(&nav);
    if (!nav.kepler.empty() || !nav.glonass.empty()) store.Add(nav);
    if (epochs % 10 != 0 || !reader.station_position()) continue;
    const auto sol = spp.Solve(epoch, store, last ? &*last : nullptr);
    if (!sol.valid) continue;
    last = sol.position_ecef_m;
    const double err = (sol.position_ecef_m - reader.station_position()->arp_ecef_m).norm();
    max_err = std::max(max_err, err);
    sum_err += err;
    ++solved;
  }
  ASSERT_GT(solved, 100u);
  std::cout << "SPP epochs " << solved << " mean error " << sum_err / solved << " m, max "
            << max_err << " m\n";
  EXPECT_LT(sum_err / solved, 5.0);
  EXPECT_LT(max_err, 10.0);
}

}  // namespace
}  // namespace dualheading::io

namespace dualheading::io {
namespace {

// The CRC of any byte range from running values: the algebra the framer
// uses to check a candidate frame in O(1).
TEST(Rtcm3Framer, RangeCrcFromRunningValuesMatchesDirectCrc) {
  std::mt19937 rng(5);
  std::vector<std::uint8_t> bytes(5000);
  for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
  std::vector<std::uint32_t> prefix(bytes.size() + 1, 0);
  for (std::size_t k = 0; k < bytes.size(); ++k) prefix[k + 1] = Crc24qExtend(prefix[k], bytes[k]);
  EXPECT_EQ(prefix.back(), Crc24q(bytes.data(), bytes.size()));
  for (int t = 0; t < 2000; ++t) {
    const std::size_t b = rng() % 3900, n = rng() % (kCrc24qMaxShiftBytes + 1);
    EXPECT_EQ(prefix[b + n] ^ Crc24qShift(prefix[b], n), Crc24q(bytes.data() + b, n))
        << b << " " << n;
  }
}

// 0.9 MB of fake frame headers (0xD3, a plausible length, a bad CRC) took
// 6 s: each candidate re-ran the CRC over its whole length. Now every byte
// goes through the CRC about once.
TEST(Rtcm3Framer, FakeFrameHeadersCostLinearTime) {
  std::vector<char> data;
  while (data.size() < (4u << 20)) {
    const char fake[] = {'\xD3', '\x03', '\xF0', 'a', 'b', 'c', 'd'};  // length 1008
    data.insert(data.end(), std::begin(fake), std::end(fake));
  }
  const auto real = ReadAll(StreamPath());
  data.insert(data.end(), real.begin(), real.end());
  std::istringstream in(std::string(data.begin(), data.end()));
  Rtcm3Framer framer(&in, "fake", nullptr);
  Rtcm3Framer::Frame frame;
  std::size_t frames = 0;
  while (framer.Next(&frame)) ++frames;
  std::istringstream clean_in(std::string(real.begin(), real.end()));
  Rtcm3Framer clean(&clean_in, "clean", nullptr);
  std::size_t clean_frames = 0;
  while (clean.Next(&frame)) ++clean_frames;
  EXPECT_EQ(frames, clean_frames);
  EXPECT_GT(framer.crc_errors(), 500000u);
  EXPECT_LE(framer.crc_bytes(), 3 * data.size());
}

// A 2 GB zero-filled tail ends the stream with one warning at its offset.
TEST(Rtcm3Framer, NulTailEndsTheStreamWithOneWarning) {
  const std::string path = test::TmpPath("sparse.rtcm3");
  std::filesystem::copy_file(StreamPath(), path, std::filesystem::copy_options::overwrite_existing);
  const auto size = std::filesystem::file_size(StreamPath());
  std::filesystem::resize_file(path, 2ull << 30);
  const ReadStats full = ReadThrough(StreamPath());
  WarningLog log;
  Rtcm3Reader reader(path, &log);
  std::size_t epochs = 0;
  for (ObsEpoch e; reader.Next(&e);) ++epochs;
  EXPECT_EQ(epochs, full.epochs);
  EXPECT_TRUE(reader.framer().ended_at_nul_padding());
  EXPECT_EQ(log.count(), full.warnings + 1);
  bool named = false;
  for (const auto& m : log.messages())
    named |= m.rfind(path + ": byte offset " + std::to_string(size) + ": 4096 NUL", 0) == 0;
  EXPECT_TRUE(named) << log.messages().back();
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace dualheading::io
