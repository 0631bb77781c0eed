// The baseline length from the data end to end: `calibrate-baseline` and
// `solve --baseline-length auto` on the real Septentrio pair (0.9902 m) and
// on simulated 0.3, 1 and 5 m pairs; a wrong --baseline-length (+-2 %) on a
// simulated pair is named and fixes no heading more than 5 sigma off; what a
// run without an estimate says.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "dualheading/io/angles.h"
#include "dualheading/io/csv/heading_csv.h"
#include "popen_cli.h"
#include "test_paths.h"

namespace dualheading {
namespace {

const std::string kDir = test::DataPath("real/septentrio_static_1m/");
const std::string kPair =
    " --base " + kDir + "base.obs --rover " + kDir + "rover.obs --nav " + kDir + "base.nav";
constexpr double kRealLength_m = 0.9902;

nlohmann::json CalibrateJson(const std::string& args) {
  const auto run = test::RunCliCapturingStderr("calibrate-baseline --json" + args);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  if (run.exit_code != 0) return {};
  return nlohmann::json::parse(run.out);
}

// A static GPS L1/L2 pair of `length_m` at heading 37 deg, `epochs` at 1 Hz.
std::string SimulatePair(double length_m, int epochs) {
  const std::string dir = test::TmpPath("length_sim_" + std::to_string(length_m));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string scenario =
      test::WriteTmpFile("length_sim_" + std::to_string(length_m) + ".json",
                         R"({"platform": {"lat_deg": 48.1, "lon_deg": 11.6, "height_m": 520.0,
                        "baseline_length_m": )" +
                             std::to_string(length_m) + R"(},
          "motion": {"kind": "static", "heading_deg": 37.0, "pitch_deg": 0.0},
          "time": {"start": "2012-10-31 02:00:00", "duration_s": )" +
                             std::to_string(epochs) + R"(, "rate_hz": 1},
          "noise": {"phase_sigma_m": 0.002, "code_sigma_m": 0.3, "doppler_sigma_hz": 0.05},
          "signals": {"G": ["1C", "2W"]}, "seed": 5})");
  const auto run = test::RunCli("simulate --nav " + test::DataPath("nav/brdc3050.12n") +
                                " --scenario " + scenario + " --out-dir " + dir);
  EXPECT_EQ(run.exit_code, 0) << run.out;
  return " --base " + dir + "/base.obs --rover " + dir + "/rover.obs --nav " +
         test::DataPath("nav/brdc3050.12n");
}

TEST(BaselineLengthCli, CalibrateBaselineOnTheRealPairIsWithinTwoMillimetres) {
  // 120 epochs keep the test short (LAMBDA on ~150 rows: ~45 ms an epoch);
  // the default 300 give 0.9909 +- 0.0001 m (README).
  const auto j = CalibrateJson(kPair + " --length-epochs 120");
  ASSERT_FALSE(j.empty());
  const double length = j["length_m"], sigma = j["sigma_m"];
  std::printf("real pair: %.5f +- %.5f m, %d of %d epochs, rho %.2f\n", length, sigma,
              j["epochs_used"].get<int>(), j["epochs"].get<int>(),
              j["lag1_correlation"].get<double>());
  EXPECT_NEAR(length, kRealLength_m, 0.002);
  EXPECT_GT(sigma, 0.0);
  EXPECT_LT(sigma, 0.002);
  EXPECT_EQ(j["epochs"], 120);
  EXPECT_GE(j["epochs_used"].get<int>(), 60);
}

TEST(BaselineLengthCli, SolveAutoOnTheRealPairFixesEveryEpoch) {
  const std::string out = test::TmpPath("length_auto_real.csv");
  const auto run = test::RunCliCapturingStderr(
      "solve" + kPair + " --baseline-length auto --length-epochs 60 --output " + out);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("baseline length from the data (auto): 0.99"), std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("fixed 301 (100.0%)"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("the data fit a baseline"), std::string::npos) << run.err;
  const auto records = io::HeadingCsv::Read(out);
  ASSERT_EQ(records.size(), 301u);
  for (const auto& r : records) {
    EXPECT_NEAR(r.length_m, kRealLength_m, 0.002);
    EXPECT_LE(std::abs(io::AngleDiff_deg(r.heading_deg, 193.05)), 0.5) << r.tow_s;
  }
}

TEST(BaselineLengthCli, SimulatedLengthsAreFoundWithinTwoMillimetres) {
  for (const auto& [length_m, epochs] : {std::pair{0.3, 60}, {1.0, 60}, {5.0, 30}}) {
    const auto j = CalibrateJson(SimulatePair(length_m, epochs));
    ASSERT_FALSE(j.empty()) << length_m;
    const double length = j["length_m"], sigma = j["sigma_m"];
    std::printf("simulated %.1f m: %.5f +- %.5f m, %d of %d epochs\n", length_m, length, sigma,
                j["epochs_used"].get<int>(), j["epochs"].get<int>());
    EXPECT_NEAR(length, length_m, 0.002);
    EXPECT_LE(std::abs(length - length_m), 4.0 * sigma + 1e-4) << "sigma not honest";
  }
}

// The solve of a wrong length: the warning names the length the data fit, and
// no `fixed` heading is more than 5 sigma (or 0.5 deg) from the truth.
void ExpectWrongLengthWarned(const std::string& pair, const std::string& length,
                             double true_length_m, double truth_deg) {
  const std::string out = test::TmpPath("length_wrong.csv");
  const auto run = test::RunCliCapturingStderr("solve" + pair + " --baseline-length " + length +
                                               " --output " + out);
  // The length the data fit, within its sigma (and 2 mm) of the truth: read
  // as a number (0.9999 for a true 1 m would fail a text match on "1.00").
  std::smatch fit;
  ASSERT_TRUE(std::regex_search(
      run.err, fit, std::regex("warning: the data fit a baseline of ([0-9.]+) \\+- ([0-9.]+) m")))
      << length << run.err;
  EXPECT_NEAR(std::stod(fit[1].str()), true_length_m,
              std::max(0.002, 3.0 * std::stod(fit[2].str())))
      << run.err;
  EXPECT_NE(run.err.find("not --baseline-length " + length), std::string::npos) << run.err;
  int fixed = 0;
  for (const auto& r : io::HeadingCsv::Read(out)) {
    if (r.status != io::HeadingStatus::kFixed) continue;
    ++fixed;
    EXPECT_LE(std::abs(io::AngleDiff_deg(r.heading_deg, truth_deg)),
              std::max(0.5, 5.0 * r.sigma_heading_deg))
        << length << " tow " << r.tow_s;
  }
  std::printf("--baseline-length %s: %d fixed\n", length.c_str(), fixed);
}

TEST(BaselineLengthCli, AWrongLengthOnASimulatedPairIsWarnedAndNeverFixedWrong) {
  const std::string pair = SimulatePair(1.0, 60);
  ExpectWrongLengthWarned(pair, "1.02", 1.0, 37.0);
  ExpectWrongLengthWarned(pair, "0.98", 1.0, 37.0);
}

TEST(BaselineLengthCli, SolveAutoOnASimulatedPairUsesTheEstimate) {
  const std::string out = test::TmpPath("length_auto_sim.csv");
  const auto run = test::RunCliCapturingStderr("solve" + SimulatePair(0.3, 60) +
                                               " --baseline-length auto --output " + out);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("baseline length from the data (auto): 0.30"), std::string::npos)
      << run.err;
  int fixed = 0;
  for (const auto& r : io::HeadingCsv::Read(out)) {
    if (r.status != io::HeadingStatus::kFixed) continue;
    ++fixed;
    EXPECT_NEAR(r.length_m, 0.3, 0.002);
    EXPECT_LE(std::abs(io::AngleDiff_deg(r.heading_deg, 37.0)),
              std::max(0.5, 5.0 * r.sigma_heading_deg));
  }
  EXPECT_GE(fixed, 50);
}

TEST(BaselineLengthCli, NoEstimateIsAClearFailureWithoutOutput) {
  // Five epochs inside the window: fewer than the estimate needs.
  const std::string out = test::TmpPath("length_auto_none.csv");
  std::filesystem::remove(out);
  const auto run = test::RunCliCapturingStderr(
      "solve" + kPair + " --baseline-length auto --end '2024-06-24 08:20:04' --output " + out);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("--baseline-length auto: no length from the data: "), std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find(" of 5 "), std::string::npos) << run.err;  // the epochs it saw
  EXPECT_NE(run.err.find("give --baseline-length in metres"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  const auto cal =
      test::RunCliCapturingStderr("calibrate-baseline" + kPair + " --end '2024-06-24 08:20:04'");
  EXPECT_EQ(cal.exit_code, 1) << cal.err;
  EXPECT_NE(cal.err.find("no length from the data"), std::string::npos) << cal.err;
  EXPECT_EQ(cal.out, "");
}

TEST(BaselineLengthCli, AutoNeedsRecordedLogsAndNumbersAreChecked) {
  const auto live =
      test::RunCliCapturingStderr("solve" + kPair + " --baseline-length auto --live --output -");
  EXPECT_EQ(live.exit_code, 2) << live.err;
  EXPECT_NE(live.err.find("cannot be used with --live"), std::string::npos) << live.err;
  for (const char* bad : {"nan", "inf", "-1", "1e308", "automatic"}) {
    const auto run = test::RunCliCapturingStderr("solve" + kPair + " --baseline-length " + bad);
    EXPECT_EQ(run.exit_code, 2) << bad;
    EXPECT_NE(run.err.find("--baseline-length"), std::string::npos) << run.err;
    EXPECT_LT(run.err.size(), 400u) << run.err;
  }
  const auto epochs =
      test::RunCliCapturingStderr("calibrate-baseline" + kPair + " --length-epochs 5");
  EXPECT_EQ(epochs.exit_code, 2);
  EXPECT_NE(epochs.err.find("[10, 1e+06]"), std::string::npos) << epochs.err;
}

// The paper's city loop (285 s, 1 m baseline along the car) with the
// antennas mounted 2 deg clockwise of the vehicle axis.
TEST(BaselineLengthCli, CalibrateMountRecoversATwoDegreeYawOnASimulatedDrive) {
  const std::string dir = test::TmpPath("mount_sim");
  std::filesystem::remove_all(dir);
  std::ifstream in(test::DataPath("scenarios/vehicle_paper_loop.json"));
  std::string scenario((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string platform_end = "\"baseline_length_m\": 1.0}";
  ASSERT_NE(scenario.find(platform_end), std::string::npos);
  scenario.replace(scenario.find(platform_end), platform_end.size(),
                   "\"baseline_length_m\": 1.0, \"mounting_yaw_deg\": 2.0}");
  for (std::size_t at; (at = scenario.find("\"write\": true")) != std::string::npos;)
    scenario.replace(at, std::string("\"write\": true").size(),
                     "\"write\": false");  // no IMU or wheel files needed
  const std::string path = test::WriteTmpFile("mount_sim.json", scenario);
  const std::string nav = test::DataPath("real/septentrio_static_1m/base.nav");
  ASSERT_EQ(
      test::RunCli("simulate --nav " + nav + " --scenario " + path + " --out-dir " + dir).exit_code,
      0);
  const auto run =
      test::RunCliCapturingStderr("calibrate-mount --json --base " + dir + "/base.obs --rover " +
                                  dir + "/rover.obs --nav " + nav + " --baseline-length 1");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  const double yaw = j["mounting_yaw_deg"], sigma = j["mounting_yaw_sigma_deg"];
  std::printf("mount: yaw %.4f +- %.4f deg, pitch %.4f deg, %d straight epochs\n", yaw, sigma,
              j["mounting_pitch_deg"].get<double>(), j["epochs_used"].get<int>());
  EXPECT_NEAR(yaw, 2.0, 0.1);
  EXPECT_LE(std::abs(yaw - 2.0), 4.0 * sigma);
  EXPECT_NEAR(j["mounting_pitch_deg"].get<double>(), 0.0, 0.2);
  EXPECT_GE(j["epochs_used"].get<int>(), 100);
  // Standing still: no offset, a reason, exit 1.
  const std::string real = test::DataPath("real/septentrio_static_1m/");
  const auto still = test::RunCliCapturingStderr(
      "calibrate-mount --base " + real + "base.obs --rover " + real + "rover.obs --nav " + real +
      "base.nav --baseline-length 0.9902 --end '2024-06-24 08:21:00'");
  EXPECT_EQ(still.exit_code, 1) << still.err;
  EXPECT_NE(still.err.find("only 0 straight fixed epochs"), std::string::npos) << still.err;
}

}  // namespace
}  // namespace dualheading
