// End-to-end tests of `dualheading simulate`: output files and truth header,
// determinism, usage errors, and RTKLIB's rnx2rtkp in moving-base mode
// recovering the simulated baseline from the written RINEX files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "popen_cli.h"
#include "test_paths.h"

namespace dualheading::test {
namespace {

std::string Slurp(const std::string& path, bool skip_date_line = false) {
  std::ifstream in(path, std::ios::binary);
  std::string line, out;
  while (std::getline(in, line))
    if (!skip_date_line || line.find("PGM / RUN BY / DATE") == std::string::npos)
      out += line + "\n";
  return out;
}

std::string Simulate(const std::string& nav, const std::string& scenario, const std::string& dir,
                     int* exit_code) {
  std::filesystem::remove_all(dir);
  const CliRun r =
      RunCli("simulate --nav " + nav + " --scenario " + scenario + " --out-dir " + dir);
  *exit_code = r.exit_code;
  return r.out;
}

TEST(SimulateCli, WritesObsAndTruth) {
  const std::string dir = TmpPath("sim_static");
  int code = -1;
  const std::string out =
      Simulate(DataPath("nav/brdc3050.12n"), DataPath("scenarios/static_1m.json"), dir, &code);
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("epochs base 60 rover 60"), std::string::npos) << out;
  const std::string truth = Slurp(dir + "/truth.csv");
  EXPECT_EQ(truth.substr(0, truth.find('\n')),
            "gps_week,tow_s,heading_deg,pitch_deg,baseline_e_m,baseline_n_m,baseline_u_m,"
            "num_sats,crb_heading_deg,crb_pitch_deg");
  EXPECT_NE(truth.find("\n1712,266400.000,37.000000,0.000000,0.601815,0.798636,0.000000,"),
            std::string::npos);
  const std::string base = Slurp(dir + "/base.obs");
  EXPECT_NE(base.find("3.04           OBSERVATION DATA    G"), std::string::npos);
  EXPECT_NE(base.find("G    8 C1C L1C D1C S1C C2W L2W D2W S2W"), std::string::npos);
  EXPECT_NE(base.find("APPROX POSITION XYZ"), std::string::npos);

  // Same seed -> identical files (the writer stamps its run date in the
  // PGM / RUN BY / DATE line, which is left out of the comparison).
  const std::string dir2 = TmpPath("sim_static_again");
  Simulate(DataPath("nav/brdc3050.12n"), DataPath("scenarios/static_1m.json"), dir2, &code);
  ASSERT_EQ(code, 0);
  for (const char* f : {"/base.obs", "/rover.obs"})
    EXPECT_EQ(Slurp(dir + f, true), Slurp(dir2 + f, true)) << f;
  EXPECT_EQ(truth, Slurp(dir2 + "/truth.csv"));
  EXPECT_NE(Slurp(dir + "/base.obs", true), Slurp(dir + "/rover.obs", true));
}

TEST(SimulateCli, MultiGnssScenario) {
  const std::string dir = TmpPath("sim_sway");
  int code = -1;
  const std::string out = Simulate(DataPath("real/septentrio_static_1m/base.nav"),
                                   DataPath("scenarios/sway_2m.json"), dir, &code);
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out.find("epochs base 60 rover 57"), std::string::npos) << out;  // 3 s rover outage
  for (const char* sys : {"C:", "E:", "G:", "J:"}) EXPECT_NE(out.find(sys), std::string::npos);
  EXPECT_NE(Slurp(dir + "/base.obs").find("OBSERVATION DATA    M"), std::string::npos);
}

TEST(SimulateCli, UsageErrors) {
  int code = -1;
  Simulate(DataPath("nav/brdc3050.12n"), TmpPath("missing.json"), TmpPath("sim_bad"), &code);
  EXPECT_EQ(code, 2);
  const std::string bad = TmpPath("bad_scenario.json");
  std::ofstream(bad) << R"({"platform": {"lat_deg": 1, "lon_deg": 2, "height_m": 3}})";
  Simulate(DataPath("nav/brdc3050.12n"), bad, TmpPath("sim_bad"), &code);
  EXPECT_EQ(code, 2);
  Simulate(TmpPath("missing.nav"), DataPath("scenarios/static_1m.json"), TmpPath("sim_bad"), &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(RunCli("simulate --nav x").exit_code, 0);
}

// RTKLIB (the peer) processes the simulated pair as a moving base and must
// find the true baseline length.
TEST(SimulateCli, RtklibMovingBaseRecoversBaseline) {
  if (std::system("command -v rnx2rtkp > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "rnx2rtkp (Debian package rtklib) not installed";
  const std::string dir = TmpPath("sim_rtklib");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string scenario = dir + "/scenario.json";
  std::ofstream(scenario) << R"({
    "platform": {"lat_deg": 48.1, "lon_deg": 11.6, "height_m": 520.0, "baseline_length_m": 1.2},
    "motion": {"kind": "static", "heading_deg": 250.0, "pitch_deg": 2.0},
    "time": {"start": "2012-10-31 02:00:00", "duration_s": 60, "rate_hz": 1},
    "noise": {"phase_sigma_m": 0.002, "code_sigma_m": 0.3},
    "signals": {"G": ["1C"]},
    "seed": 5
  })";
  int code = -1;
  Simulate(DataPath("nav/brdc3050.12n"), scenario, dir + "/out", &code);
  ASSERT_EQ(code, 0);
  std::ofstream(dir + "/mb.conf") << "pos1-posmode =movingbase\n"
                                     "pos1-frequency =l1\n"
                                     "pos1-soltype =forward\n"
                                     "pos1-elmask =10\n"
                                     "pos1-ionoopt =brdc\n"
                                     "pos1-tropopt =saas\n"
                                     "pos1-navsys =1\n"
                                     "pos2-armode =continuous\n"
                                     "pos2-arthres =3\n"
                                     "out-solformat =enu\n"
                                     "out-outhead =on\n";
  const std::string cmd = "rnx2rtkp -k " + dir + "/mb.conf -o " + dir + "/out.pos " + dir +
                          "/out/rover.obs " + dir + "/out/base.obs " +
                          DataPath("nav/brdc3050.12n") + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream pos(dir + "/out.pos");
  std::string line;
  std::vector<double> lengths;
  int epochs = 0;
  while (std::getline(pos, line)) {
    if (line.empty() || line[0] == '%') continue;
    std::istringstream ss(line);
    std::string date, time;
    double e, n, u;
    int q;
    ss >> date >> time >> e >> n >> u >> q;
    ++epochs;
    if (q == 1 && epochs > 10) lengths.push_back(std::sqrt(e * e + n * n + u * u));
  }
  ASSERT_GE(epochs, 55);
  ASSERT_GE(lengths.size(), 30u) << "too few fixed epochs";
  double mean = 0.0;
  for (double l : lengths) mean += l / lengths.size();
  std::printf("rnx2rtkp: %zu fixed epochs, mean baseline length %.4f m (true 1.2000 m)\n",
              lengths.size(), mean);
  EXPECT_NEAR(mean, 1.2, 0.01);
  std::sort(lengths.begin(), lengths.end());
  EXPECT_NEAR(lengths[lengths.size() / 2], 1.2, 0.01);
}

}  // namespace
}  // namespace dualheading::test
