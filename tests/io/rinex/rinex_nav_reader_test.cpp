// Tests of the RINEX 2/3 navigation reader on real files and damaged copies.
#include "dualheading/io/rinex/rinex_nav_reader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "test_paths.h"

namespace dualheading::io {
namespace {

using test::DataPath;
using test::TmpPath;

std::vector<std::string> ReadLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string l;
  while (std::getline(in, l)) lines.push_back(l);
  return lines;
}

void WriteLines(const std::string& path, const std::vector<std::string>& lines) {
  std::ofstream out(path);
  for (const auto& l : lines) out << l << "\n";
}

std::map<GnssSystem, int> CountKepler(const NavData& nav) {
  std::map<GnssSystem, int> n;
  for (const auto& e : nav.kepler) ++n[e.sat.system];
  return n;
}

const KeplerEphemeris* Find(const NavData& nav, const std::string& sat) {
  for (const auto& e : nav.kepler) {
    if (e.sat.ToString() == sat) return &e;
  }
  return nullptr;
}

TEST(RinexNavReader, Rinex304MixedCountsPerSystem) {
  WarningLog warnings;
  const NavData nav = ReadRinexNav(DataPath("real/septentrio_static_1m/base.nav"), &warnings);
  EXPECT_EQ(warnings.count(), 0u);
  const auto n = CountKepler(nav);
  // Record header lines in the file: G 13, E 67, C 32, J 3, R 19 (S skipped).
  EXPECT_EQ(n.at(GnssSystem::kGps), 13);
  EXPECT_EQ(n.at(GnssSystem::kGalileo), 67);
  EXPECT_EQ(n.at(GnssSystem::kBeidou), 32);
  EXPECT_EQ(n.at(GnssSystem::kQzss), 3);
  EXPECT_EQ(n.count(GnssSystem::kSbas), 0u);
  EXPECT_EQ(nav.glonass.size(), 19u);
  EXPECT_EQ(nav.leap_seconds, 18);
  EXPECT_EQ(nav.ignored_bad_fields, 0);
  int inav = 0, fnav = 0;
  for (const auto& e : nav.kepler) {
    if (e.type == NavMessageType::kGalileoInav) ++inav;
    if (e.type == NavMessageType::kGalileoFnav) ++fnav;
  }
  EXPECT_EQ(inav, 39);  // data sources 517
  EXPECT_EQ(fnav, 28);  // data sources 258
}

TEST(RinexNavReader, Rinex304FirstGpsRecordAndIono) {
  const NavData nav = ReadRinexNav(DataPath("real/septentrio_static_1m/base.nav"));
  ASSERT_TRUE(nav.klobuchar.valid);
  EXPECT_DOUBLE_EQ(nav.klobuchar.alpha[0], 1.8626E-08);
  EXPECT_DOUBLE_EQ(nav.klobuchar.alpha[1], 2.2352E-08);
  EXPECT_DOUBLE_EQ(nav.klobuchar.alpha[2], -1.1921E-07);
  EXPECT_DOUBLE_EQ(nav.klobuchar.alpha[3], -5.9605E-08);
  EXPECT_DOUBLE_EQ(nav.klobuchar.beta[0], 1.2902E+05);
  EXPECT_DOUBLE_EQ(nav.klobuchar.beta[1], 1.6384E+05);
  EXPECT_DOUBLE_EQ(nav.klobuchar.beta[2], -1.9661E+05);
  EXPECT_DOUBLE_EQ(nav.klobuchar.beta[3], -2.6214E+05);

  const KeplerEphemeris* g05 = Find(nav, "G05");
  ASSERT_NE(g05, nullptr);
  EXPECT_EQ(g05->type, NavMessageType::kGpsLnav);
  EXPECT_EQ(g05->toc.ToString(), "2024-06-24 10:00:00.000");
  EXPECT_DOUBLE_EQ(g05->af0_s, -1.774230040610E-04);
  EXPECT_DOUBLE_EQ(g05->af1_sps, -1.364242052659E-12);
  EXPECT_DOUBLE_EQ(g05->sqrt_a_sqrtm, 5.153635631561E+03);
  EXPECT_DOUBLE_EQ(g05->e, 5.927642923780E-03);
  EXPECT_DOUBLE_EQ(g05->m0_rad, 1.714815412488E+00);
  EXPECT_DOUBLE_EQ(g05->omega_dot_radps, -8.275344701323E-09);
  EXPECT_EQ(g05->toe.Week(), 2320);
  EXPECT_DOUBLE_EQ(g05->toe.Tow(), 1.224000000000E+05);
  EXPECT_EQ(g05->iode, 72);
  EXPECT_EQ(g05->iodc, 72);
  EXPECT_EQ(g05->health, 0);
  EXPECT_DOUBLE_EQ(g05->accuracy_m, 2.0);
  EXPECT_DOUBLE_EQ(g05->group_delay_s[0], -1.071020960808E-08);
  EXPECT_DOUBLE_EQ(g05->fit_interval_h, 4.0);
  EXPECT_DOUBLE_EQ(g05->transmission_time.Tow(), 1.152180000000E+05);
}

TEST(RinexNavReader, Rinex304GalileoBeidouGlonassTimes) {
  const NavData nav = ReadRinexNav(DataPath("real/septentrio_static_1m/base.nav"));
  const KeplerEphemeris* e04 = Find(nav, "E04");
  ASSERT_NE(e04, nullptr);
  EXPECT_EQ(e04->type, NavMessageType::kGalileoInav);
  EXPECT_EQ(e04->data_sources, 517);
  // The RINEX 3 Galileo week is the GPS week: toe 08:00 GST = 08:00 GPST.
  EXPECT_EQ(e04->toe.ToString(), "2024-06-24 08:00:00.000");
  EXPECT_EQ(e04->toc, e04->toe);

  const KeplerEphemeris* c01 = Find(nav, "C01");
  ASSERT_NE(c01, nullptr);
  EXPECT_EQ(c01->type, NavMessageType::kBeidouD2);
  // toc 08:00:00 BDT; toe 115200 s of BDT week 964; both = 08:00:14 GPST.
  EXPECT_EQ(c01->toc.ToString(), "2024-06-24 08:00:14.000");
  EXPECT_EQ(c01->toe, c01->toc);
  EXPECT_EQ(c01->toe.Week(TimeScale::kBeidou), 964);
  EXPECT_DOUBLE_EQ(c01->group_delay_s[0], -4.9e-9);
  EXPECT_DOUBLE_EQ(c01->group_delay_s[1], -1.0e-8);
  const KeplerEphemeris* c06 = Find(nav, "C06");
  ASSERT_NE(c06, nullptr);
  EXPECT_EQ(c06->type, NavMessageType::kBeidouD1);

  ASSERT_FALSE(nav.glonass.empty());
  const GlonassEphemeris& r01 = nav.glonass.front();
  EXPECT_EQ(r01.sat.ToString(), "R01");
  // 08:15:00 UTC + 18 s.
  EXPECT_EQ(r01.toe.ToString(), "2024-06-24 08:15:18.000");
  EXPECT_DOUBLE_EQ(r01.position_m[0], -1.373688769531E+04 * 1e3);
  EXPECT_DOUBLE_EQ(r01.velocity_mps[1], -2.458472251892E+00 * 1e3);
  EXPECT_DOUBLE_EQ(r01.tau_n_s, -8.934084326029E-05);
  EXPECT_DOUBLE_EQ(r01.gamma_n, 9.094947017729E-13);
  EXPECT_EQ(r01.frequency_k, 1);
  EXPECT_EQ(r01.health, 0);
}

TEST(RinexNavReader, Rinex2MalformedSparesAreTolerated) {
  WarningLog warnings;
  const NavData nav = ReadRinexNav(DataPath("nav/brdc3050.12n"), &warnings);
  // 3392 lines - 8 header lines = 423 records of 8 lines; 38 of them carry
  // two spares like "0.499063314480-269" (no exponent letter).
  EXPECT_EQ(nav.kepler.size(), 423u);
  EXPECT_EQ(warnings.count(), 0u);
  EXPECT_EQ(nav.ignored_bad_fields, 76);
  EXPECT_EQ(nav.leap_seconds, 16);
  ASSERT_TRUE(nav.klobuchar.valid);
  EXPECT_DOUBLE_EQ(nav.klobuchar.alpha[0], 0.1676e-7);
  EXPECT_DOUBLE_EQ(nav.klobuchar.beta[3], 0.3277e6);
  const KeplerEphemeris& first = nav.kepler.front();
  EXPECT_EQ(first.sat.ToString(), "G01");
  EXPECT_EQ(first.toc.ToString(), "2012-10-31 00:00:00.000");
  EXPECT_DOUBLE_EQ(first.af0_s, 0.280183739960e-3);
  EXPECT_EQ(first.toe.Week(), 1712);
  EXPECT_DOUBLE_EQ(first.toe.Tow(), 0.2592e6);
}

TEST(RinexNavReader, Rinex2OtherFiles) {
  WarningLog warnings;
  const NavData a = ReadRinexNav(DataPath("orbit_check/brdc1820.10n"), &warnings);
  EXPECT_EQ(a.kepler.size(), (3376u - 8u) / 8u);
  EXPECT_EQ(a.leap_seconds, 15);
  const NavData b = ReadRinexNav(DataPath("rinex2/07590920.05n"), &warnings);
  EXPECT_EQ(b.kepler.size(), (1308u - 12u) / 8u);
  EXPECT_EQ(b.leap_seconds, 13);
  EXPECT_EQ(warnings.count(), 0u);
  // The last record has no fit interval: 4 h; its transmission time is
  // negative seconds of the toe week, i.e. in the previous week.
  const KeplerEphemeris& last = b.kepler.back();
  EXPECT_DOUBLE_EQ(last.fit_interval_h, 4.0);
  EXPECT_NEAR(last.transmission_time - GnssTime::FromWeekTow(1317, 0.0), -2502.0, 1e-9);
}

class DamagedNav : public ::testing::Test {
 protected:
  std::vector<std::string> base_ = ReadLines(DataPath("real/septentrio_static_1m/base.nav"));
};

TEST_F(DamagedNav, TruncatedLastRecordIsDroppedWithWarning) {
  auto lines = base_;
  lines.resize(lines.size() - 2);  // J07 loses its last two lines
  const std::string path = TmpPath("nav_truncated.nav");
  WriteLines(path, lines);
  WarningLog warnings;
  const NavData nav = ReadRinexNav(path, &warnings);
  EXPECT_EQ(warnings.count(), 1u);
  EXPECT_EQ(CountKepler(nav).at(GnssSystem::kQzss), 2);
  EXPECT_EQ(CountKepler(nav).at(GnssSystem::kGps), 13);
  ASSERT_FALSE(warnings.messages().empty());
  EXPECT_NE(warnings.messages()[0].find("truncated"), std::string::npos);
}

TEST_F(DamagedNav, BadNumberInUsedFieldRejectsOnlyThatRecord) {
  auto lines = base_;
  // Line 13 (1-based) is the third line of G05: sqrt(A) in the last column.
  ASSERT_EQ(lines[12].substr(61, 19), " 5.153635631561E+03");
  lines[12].replace(61, 19, " 5.153635631561X+03");
  const std::string path = TmpPath("nav_bad_sqrta.nav");
  WriteLines(path, lines);
  WarningLog warnings;
  const NavData nav = ReadRinexNav(path, &warnings);
  EXPECT_EQ(warnings.count(), 1u);
  ASSERT_EQ(warnings.messages().size(), 1u);
  EXPECT_NE(warnings.messages()[0].find("nav_bad_sqrta.nav:13:"), std::string::npos)
      << warnings.messages()[0];
  EXPECT_EQ(CountKepler(nav).at(GnssSystem::kGps), 12);
  EXPECT_EQ(Find(nav, "G05"), nullptr);
  EXPECT_NE(Find(nav, "G06"), nullptr);
}

TEST_F(DamagedNav, BadSpareInRinex3IsTolerated) {
  auto lines = base_;
  // Line 18: G05 line 8, spare column after the fit interval (blank in file).
  lines[17] += " 0.499063314480-269";
  const std::string path = TmpPath("nav_bad_spare.nav");
  WriteLines(path, lines);
  WarningLog warnings;
  const NavData nav = ReadRinexNav(path, &warnings);
  EXPECT_EQ(warnings.count(), 0u);
  EXPECT_EQ(nav.ignored_bad_fields, 1);
  EXPECT_NE(Find(nav, "G05"), nullptr);
}

TEST_F(DamagedNav, FatalErrors) {
  EXPECT_THROW(ReadRinexNav(TmpPath("does_not_exist.nav")), ParseError);
  // An observation file is not a navigation file.
  try {
    ReadRinexNav(DataPath("real/septentrio_static_1m/base.obs"));
    FAIL() << "expected ParseError";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 1);
  }
  // Unsupported version.
  auto v4 = base_;
  v4[0].replace(5, 4, "4.01");
  WriteLines(TmpPath("nav_v4.nav"), v4);
  EXPECT_THROW(ReadRinexNav(TmpPath("nav_v4.nav")), ParseError);
  // No END OF HEADER.
  auto no_end = base_;
  no_end.resize(9);
  WriteLines(TmpPath("nav_no_end.nav"), no_end);
  EXPECT_THROW(ReadRinexNav(TmpPath("nav_no_end.nav")), ParseError);
  // Not RINEX at all.
  WriteLines(TmpPath("nav_garbage.nav"), {"hello", "world"});
  EXPECT_THROW(ReadRinexNav(TmpPath("nav_garbage.nav")), ParseError);
}

// Found by tests/fuzz/rinex_nav_fuzzer: a GPS week of 2.032E+16 and a GLONASS
// health of 3E+12 reached static_cast<int> (undefined behaviour), as would a toe
// of 1E+99 in GnssTime. Such records are now dropped with a warning, the rest of
// the file still reads.
TEST(RinexNavReader, OutOfRangeIntegerFieldsDropTheRecord) {
  const std::string src = DataPath("real/septentrio_static_1m/base.nav");
  WarningLog clean_warnings;
  const NavData clean = ReadRinexNav(src, &clean_warnings);
  std::vector<std::string> lines = ReadLines(src);
  ASSERT_GT(lines.size(), 116u);
  ASSERT_EQ(lines[10].substr(0, 3), "G05");
  ASSERT_EQ(lines[15].substr(42, 19), " 2.320000000000E+03");  // week, field 21
  lines[15].replace(42, 19, " 2.032000000000E+16");
  ASSERT_EQ(lines[114].substr(0, 3), "R01");
  lines[115].replace(61, 19, " 3.000000000000E+12");  // health, field 6
  ASSERT_EQ(lines[18].substr(0, 3), "G06");
  lines[21].replace(4, 19, " 1.000000000000E+99");  // toe, field 11
  const std::string path = TmpPath("nav_int_overflow.nav");
  WriteLines(path, lines);
  WarningLog warnings;
  const NavData nav = ReadRinexNav(path, &warnings);
  EXPECT_EQ(nav.kepler.size() + 2, clean.kepler.size());
  EXPECT_EQ(nav.glonass.size() + 1, clean.glonass.size());
  EXPECT_EQ(warnings.count(), clean_warnings.count() + 3);
  int overflow_warnings = 0;
  for (const auto& m : warnings.messages())
    overflow_warnings += m.find("out of integer range") != std::string::npos;
  EXPECT_EQ(overflow_warnings, 2);
}

}  // namespace
}  // namespace dualheading::io

namespace dualheading::io {
namespace {

// A streambuf that delivers `prefix`, then repeats `pattern` for ever, and
// counts what it delivered: an endless FIFO or socket.
class EndlessBuf : public std::streambuf {
 public:
  EndlessBuf(std::string prefix, const std::string& pattern) : prefix_(std::move(prefix)) {
    while (block_.size() < 65536) block_ += pattern;
    setg(prefix_.data(), prefix_.data(), prefix_.data() + prefix_.size());
    delivered_ = prefix_.size();
  }
  std::uint64_t delivered() const { return delivered_; }

 protected:
  int_type underflow() override {
    setg(block_.data(), block_.data(), block_.data() + block_.size());
    delivered_ += block_.size();
    return traits_type::to_int_type(block_[0]);
  }

 private:
  std::string prefix_, block_;
  std::uint64_t delivered_ = 0;
};

void ExpectNavParseError(const std::string& path, long line, const std::string& fragment) {
  try {
    ReadRinexNav(path);
    FAIL() << "no ParseError for " << path;
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(path + ":" + std::to_string(line) + ": "),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

// `--nav /dev/zero` grew to 2.6 GB and never ended: now it is refused at
// line 1, as is random data.
TEST(RinexNavReader, DevZeroAndRandomBytesRefusedAtLineOne) {
  ExpectNavParseError("/dev/zero", 1, "not a RINEX file");
  try {
    ReadRinexNav("/dev/urandom");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 1) << e.what();
  }
}

// Endless streams end in bounded time and memory: zeros, one long line, a
// header that never ends, garbage after a good header, and good records
// repeated for ever (stopped by the line limit).
TEST(RinexNavReader, EndlessStreamsEnd) {
  const auto lines = ReadLines(DataPath("real/septentrio_static_1m/base.nav"));
  std::size_t end = 0;
  while (lines[end].find("END OF HEADER") == std::string::npos) ++end;
  std::string header;
  for (std::size_t i = 0; i <= end; ++i) header += lines[i] + "\n";
  std::string records;
  for (std::size_t i = end + 1; i < end + 9; ++i) records += lines[i] + "\n";
  const std::string comment =
      "                                                            COMMENT             \n";
  struct Case {
    std::string name, prefix, pattern, fragment;
  };
  const std::vector<Case> cases = {
      {"zeros", "", std::string(1, '\0'), "not a RINEX file"},
      {"long line", lines[0].substr(0, 60), "x", "line longer than"},
      {"endless header", lines[0] + "\n", comment, "no END OF HEADER in the first"},
      {"garbage body", header, "\x01garbage\xff\n", "without a readable record"},
      {"endless records", header, records, "more than 20000 lines"},
  };
  for (const auto& c : cases) {
    EndlessBuf buf(c.prefix, c.pattern);
    std::istream chained(&buf);
    WarningLog log;
    try {
      ReadRinexNav(chained, "endless", &log, RinexNavLimits{20000});
      ADD_FAILURE() << c.name << ": no ParseError";
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos)
          << c.name << ": " << e.what();
    }
    EXPECT_LT(buf.delivered(), 64ull << 20) << c.name;
  }
}

// A nav file with a 2 GB zero-filled tail reads every record, with one
// warning naming the line where the NULs start.
TEST(RinexNavReader, SparseNulTailEndsTheFileWithOneWarning) {
  const std::string src = DataPath("real/septentrio_static_1m/base.nav");
  const std::string path = TmpPath("sparse.nav");
  std::filesystem::copy_file(src, path, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(path, 2ull << 30);
  WarningLog log;
  const NavData nav = ReadRinexNav(path, &log);
  EXPECT_EQ(nav.kepler.size(), ReadRinexNav(src).kepler.size());
  ASSERT_EQ(log.count(), 1u);
  EXPECT_EQ(
      log.messages()[0].rfind(path + ":" + std::to_string(ReadLines(src).size() + 1) + ": NUL", 0),
      0u)
      << log.messages()[0];
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace dualheading::io
