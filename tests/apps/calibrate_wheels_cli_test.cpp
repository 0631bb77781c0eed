// `dualheading calibrate-wheels` end to end on files written by `dualheading
// simulate` (the paper loop with wheels of 1.93 m circumference; positions
// from trajectory.csv, the vehicle reference point at 1 Hz), plus bad input:
// missing files, NaN rows, a file without positions, no motion.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "apps/popen_cli.h"

namespace dualheading {
namespace {

constexpr double kCircumference_m = 1.93;

// Value after `key` in the text or JSON output; NaN if absent.
double ValueOf(const std::string& out, const std::string& key) {
  const auto pos = out.find(key);
  if (pos == std::string::npos) return NAN;
  std::size_t i = pos + key.size();
  while (i < out.size() && (out[i] == '"' || out[i] == ':' || out[i] == ' ')) ++i;
  return std::atof(out.c_str() + i);
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class CalibrateWheelsCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(test::TmpPath("calwheels"));
    std::string scenario = ReadAll(test::DataPath("scenarios/vehicle_paper_loop.json"));
    const std::string from = "\"circumference_m\": 2.0";
    const auto pos = scenario.find(from);
    ASSERT_NE(pos, std::string::npos);
    scenario.replace(pos, from.size(), "\"circumference_m\": 1.93");
    std::ofstream(*dir_ + ".json") << scenario;
    const auto r =
        test::RunCli("simulate --nav " + test::DataPath("real/septentrio_static_1m/base.nav") +
                     " --scenario " + *dir_ + ".json --out-dir " + *dir_);
    ASSERT_EQ(r.exit_code, 0) << r.out;
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string Path(const std::string& name) { return *dir_ + "/" + name; }
  static std::string Run(const std::string& wheels, const std::string& positions,
                         const std::string& extra, int* code) {
    const auto r =
        test::RunCli("calibrate-wheels --wheels " + wheels + " --positions " + positions + extra);
    *code = r.exit_code;
    return r.out;
  }
  static std::string* dir_;
};
std::string* CalibrateWheelsCli::dir_ = nullptr;

TEST_F(CalibrateWheelsCli, RecoversTheSimulatedCircumference) {
  int code = -1;
  const std::string out = Run(Path("wheels.csv"), Path("trajectory.csv"), "", &code);
  ASSERT_EQ(code, 0) << out;
  std::printf("%s", out.c_str());
  const double c = ValueOf(out, "circumference_m");
  EXPECT_LT(std::abs(c - kCircumference_m) / kCircumference_m, 1e-3);
  EXPECT_GT(ValueOf(out, "sigma_m"), 0.0);
  EXPECT_LT(ValueOf(out, "sigma_m"), 1e-3);
  EXPECT_GT(ValueOf(out, "distance_m"), 1200.0);  // of the 1600 m loop
  EXPECT_GE(ValueOf(out, "segments"), 20.0);
}

TEST_F(CalibrateWheelsCli, JsonAndTicksPerRevolution) {
  int code = -1;
  const std::string out = Run(Path("wheels.csv"), Path("trajectory.csv"), " --json", &code);
  ASSERT_EQ(code, 0);
  EXPECT_EQ(out.front(), '{');
  for (const char* key : {"\"circumference_m\"", "\"sigma_m\"", "\"distance_m\"", "\"segments\""})
    EXPECT_NE(out.find(key), std::string::npos) << key;
  const double c1000 = ValueOf(out, "\"circumference_m\"");
  EXPECT_LT(std::abs(c1000 - kCircumference_m) / kCircumference_m, 1e-3);
  // Half the ticks per revolution: each tick is twice the distance.
  const std::string out500 =
      Run(Path("wheels.csv"), Path("trajectory.csv"), " --json --ticks-per-rev 500", &code);
  ASSERT_EQ(code, 0);
  EXPECT_NEAR(ValueOf(out500, "\"circumference_m\""), 0.5 * c1000, 1e-9);
}

TEST_F(CalibrateWheelsCli, NanRowsAreSkippedAllNanIsAnError) {
  // One NaN row among good ones: a warning, same result.
  std::ifstream in(Path("trajectory.csv"));
  std::ofstream one(Path("one_nan.csv")), all(Path("all_nan.csv"));
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    const bool header = n++ == 0;
    one << (n == 100 ? "2320,117098.000,nan,1,0,5,80" : line) << "\n";
    all << (header ? line : "2320," + std::to_string(117000 + n) + ".000,nan,nan,nan,0,0") << "\n";
  }
  one.close();
  all.close();
  int code = -1;
  const std::string out = Run(Path("wheels.csv"), Path("one_nan.csv"), "", &code);
  EXPECT_EQ(code, 0);
  EXPECT_LT(std::abs(ValueOf(out, "circumference_m") - kCircumference_m) / kCircumference_m, 1e-3);
  Run(Path("wheels.csv"), Path("all_nan.csv"), "", &code);
  EXPECT_EQ(code, 2);
}

TEST_F(CalibrateWheelsCli, BadInputExitCodes) {
  int code = -1;
  Run(Path("missing.csv"), Path("trajectory.csv"), "", &code);
  EXPECT_EQ(code, 2);
  Run(Path("wheels.csv"), Path("missing.csv"), "", &code);
  EXPECT_EQ(code, 2);
  // truth.csv carries the baseline, not positions: no position columns.
  Run(Path("wheels.csv"), Path("truth.csv"), "", &code);
  EXPECT_EQ(code, 2);
  Run(Path("wheels.csv"), Path("trajectory.csv"), " --ticks-per-rev 0", &code);
  EXPECT_EQ(code, 2);
  EXPECT_EQ(test::RunCli("calibrate-wheels --wheels " + Path("wheels.csv")).exit_code, 2);
  // Positions a week later than the ticks: no overlap, a runtime failure.
  Run(Path("wheels.csv"), Path("trajectory.csv"), " --position-time gps", &code);
  EXPECT_EQ(code, 1);
}

TEST_F(CalibrateWheelsCli, NoMotionIsARuntimeFailure) {
  // The first 5 s of the drive the car stands; a parked log of 60 s with GNSS
  // jitter and constant ticks.
  std::ofstream w(Path("parked_wheels.csv")), p(Path("parked_pos.csv"));
  w << "time_s,left_ticks,right_ticks\n";
  p << "time_s,east_m,north_m,up_m\n";
  for (int k = 0; k <= 60 * 50; ++k) w << 1000.0 + k * 0.02 << ",12,15\n";
  for (int k = 0; k <= 60; ++k)
    p << 1000 + k << "," << 0.3 * ((k * 7) % 5 - 2) << "," << 0.2 * ((k * 3) % 4 - 1.5) << ",0\n";
  w.close();
  p.close();
  int code = -1;
  Run(Path("parked_wheels.csv"), Path("parked_pos.csv"), "", &code);
  EXPECT_EQ(code, 1);
}

}  // namespace
}  // namespace dualheading
