// Tests of the SP3 reader and the Lagrange orbit interpolation.
#include "dualheading/io/sp3/sp3_reader.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "test_paths.h"

namespace dualheading::io {
namespace {

TEST(Sp3Reader, ReadsIgsFinalOrbit) {
  WarningLog warnings;
  const Sp3Data d = ReadSp3(test::DataPath("orbit_check/igs15904.sp3"), &warnings);
  EXPECT_EQ(warnings.count(), 0u);
  EXPECT_EQ(d.version, 'c');
  EXPECT_EQ(d.time_scale, TimeScale::kGps);
  EXPECT_DOUBLE_EQ(d.interval_s, 900.0);
  ASSERT_EQ(d.epochs.size(), 96u);
  EXPECT_EQ(d.epochs.front().ToString(), "2010-07-01 00:00:00.000");
  EXPECT_EQ(d.epochs.front().Week(), 1590);
  EXPECT_EQ(d.epochs.back() - d.epochs.front(), 95 * 900.0);
  const SatId g02{GnssSystem::kGps, 2};
  ASSERT_EQ(d.samples.at(g02).size(), 96u);
  const Sp3Sample& s = d.samples.at(g02).front();
  EXPECT_DOUBLE_EQ(s.position_ecef_m.x(), -14889160.729);
  EXPECT_DOUBLE_EQ(s.position_ecef_m.y(), -5131952.946);
  EXPECT_DOUBLE_EQ(s.position_ecef_m.z(), -21416801.336);
  EXPECT_TRUE(s.clock_valid);
  EXPECT_NEAR(s.clock_s, 269.108429e-6, 1e-15);
  // G01 has a position but the "no clock" marker.
  const SatId g01{GnssSystem::kGps, 1};
  EXPECT_FALSE(d.samples.at(g01).front().clock_valid);
}

TEST(Sp3Orbit, InterpolationReproducesHeldOutEpochs) {
  const Sp3Data full = ReadSp3(test::DataPath("orbit_check/igs15904.sp3"));
  // Keep every second epoch (30 min spacing) and predict the dropped ones.
  Sp3Data thin = full;
  for (auto& [sat, v] : thin.samples) {
    std::vector<Sp3Sample> kept;
    for (std::size_t k = 0; k < v.size(); k += 2) kept.push_back(v[k]);
    v = kept;
  }
  Sp3Orbit::Options opt;
  opt.max_gap_s = 3600.0;
  const Sp3Orbit orbit(thin, opt);
  double max_err = 0.0;
  int n = 0;
  for (const auto& [sat, v] : full.samples) {
    // Interior points only: within order/2 samples of the file's ends the
    // window cannot be centred and the error grows (metres at the last one).
    for (std::size_t k = 13; k + 13 < v.size(); k += 2) {
      const auto p = orbit.Position(sat, v[k].time);
      ASSERT_TRUE(p.has_value()) << sat.ToString();
      max_err = std::max(max_err, (*p - v[k].position_ecef_m).norm());
      ++n;
    }
  }
  EXPECT_GT(n, 500);
  // 30-min spacing, twice the file's: ~0.1 m with order 10; at the file's own
  // 15-min spacing the error is 2^11 times smaller.
  EXPECT_LT(max_err, 0.2) << "max error " << max_err << " m";
  std::cout << "held-out 30-min interpolation: max error " << max_err << " m over " << n
            << " points\n";
}

TEST(Sp3Orbit, ExactAtSamplesAndNulloptOutside) {
  const Sp3Orbit orbit(ReadSp3(test::DataPath("orbit_check/igs15904.sp3")));
  const SatId g05{GnssSystem::kGps, 5};
  const auto& v = orbit.data().samples.at(g05);
  const auto p = orbit.Position(g05, v[40].time);
  ASSERT_TRUE(p.has_value());
  EXPECT_LT((*p - v[40].position_ecef_m).norm(), 1e-6);
  EXPECT_FALSE(orbit.Position(g05, v.front().time - 1.0).has_value());
  EXPECT_FALSE(orbit.Position(g05, v.back().time + 1.0).has_value());
  EXPECT_FALSE(orbit.Position(SatId{GnssSystem::kGalileo, 1}, v[40].time).has_value());
  // Clock: linear between samples.
  const auto c = orbit.Clock(g05, v[40].time + 450.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(*c, 0.5 * (v[40].clock_s + v[41].clock_s), 1e-15);
}

TEST(Sp3Reader, FatalErrors) {
  EXPECT_THROW(ReadSp3(test::TmpPath("missing.sp3")), ParseError);
  EXPECT_THROW(ReadSp3(test::DataPath("orbit_check/brdc1820.10n")), ParseError);
}

// An epoch line whose year reads as 9e99 (or seconds as 1e300) used to reach
// static_cast<int> / the integer seconds of GnssTime (undefined behaviour); it
// is now an unreadable epoch whose positions are skipped with a warning.
TEST(Sp3Reader, OutOfRangeEpochFieldsSkipTheEpoch) {
  std::ifstream in(test::DataPath("orbit_check/igs15904.sp3"));
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::vector<std::size_t> epoch_lines;
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].rfind("* ", 0) == 0) epoch_lines.push_back(i);
  ASSERT_EQ(epoch_lines.size(), 96u);
  ASSERT_EQ(lines[epoch_lines[1]].substr(3, 4), "2010");
  lines[epoch_lines[1]].replace(3, 4, "9e99");
  ASSERT_GE(lines[epoch_lines[2]].size(), 31u);
  lines[epoch_lines[2]].replace(20, 11, "     1e300 ");
  lines[epoch_lines[3]].replace(8, 2, "13");  // month
  const std::string path = test::TmpPath("sp3_bad_epoch.sp3");
  {
    std::ofstream out(path);
    for (const auto& l : lines) out << l << "\n";
  }
  WarningLog warnings;
  const Sp3Data d = ReadSp3(path, &warnings);
  EXPECT_EQ(d.epochs.size(), 93u);
  EXPECT_EQ(warnings.count(), 3u);
  EXPECT_EQ(d.samples.at(SatId{GnssSystem::kGps, 2}).size(), 93u);
  EXPECT_EQ(d.epochs[1].ToString(), "2010-07-01 01:00:00.000");
}

}  // namespace
}  // namespace dualheading::io
