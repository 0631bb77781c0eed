// One vocabulary across subcommands (issue 16): every output is an input
// where that makes sense and shared concepts share option names.
//  - plot heading draws solve's CSV and JSON lines; plot allan draws
//    allan --curve (CSV) and allan --json --curve, and says what is missing
//    when the JSON has no curve;
//  - fuse reads solve's JSON lines like its CSV, takes solve's
//    --mounting-yaw-deg (old name --baseline-yaw-offset-deg kept as an
//    alias) and the gyro options under both names;
//  - info --help names RTCM and info reads it;
//  - no third-party log line (glog's "Logging before InitGoogleLogging")
//    reaches stderr on any fuse or Ceres-using solve path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "apps/popen_cli.h"
#include "dualheading/io/csv/heading_csv.h"
#include "dualheading/io/csv/imu_csv.h"
#include "dualheading/io/csv/wheel_csv.h"
#include "dualheading/io/output/heading_writer.h"
#include "nav/fusion/gao_simulation_fixture.h"
#include "test_lines.h"

namespace dualheading {
namespace {

const std::string kDir = test::DataPath("real/septentrio_static_1m/");
const std::string kPair = "solve --base " + kDir + "base.obs --rover " + kDir + "rover.obs --nav " +
                          kDir + "base.nav --baseline-length 0.9902";

// No glog line: neither its "before InitGoogleLogging" notice nor a raw
// record ("W1220 10:04:08.123456 4242 covariance_impl.cc:647] ...").
// Captured messages quoted inside our own summary lines are fine.
bool NoThirdPartyLog(const std::string& err) {
  if (err.find("InitGoogleLogging") != std::string::npos) return false;
  std::size_t begin = 0;
  while (begin < err.size()) {
    const std::size_t end = std::min(err.find('\n', begin), err.size());
    const std::string line = err.substr(begin, end - begin);
    if (line.size() > 2 && std::string("IWEF").find(line[0]) != std::string::npos &&
        std::isdigit(static_cast<unsigned char>(line[1])) && line.find("] ") != std::string::npos)
      return false;
    begin = end + 1;
  }
  return true;
}

TEST(VocabularyCli, PlotHeadingDrawsSolveCsvAndJsonLines) {
  for (const char* format : {"csv", "jsonl"}) {
    const std::string solution = test::TmpPath(std::string("vocab_solution.") + format);
    ASSERT_EQ(test::RunCli(kPair + " --quiet --end 2320:116460 --format " + format +
                           " --time-column utc --output " + solution)
                  .exit_code,
              0);
    const std::string svg = test::TmpPath(std::string("vocab_heading_") + format + ".svg");
    const auto run =
        test::RunCliCapturingStderr("plot heading --input " + solution + " --output " + svg);
    EXPECT_EQ(run.exit_code, 0) << format << ": " << run.err;
    EXPECT_NE(run.out.find("wrote " + svg), std::string::npos) << run.out;
    EXPECT_GT(test::Slurp(svg).size(), 1000u);
  }
  // Not a heading file in either format: exit 2 naming it.
  const std::string junk = test::WriteTmpFile("vocab_junk.jsonl", "{\"a\":1}\n");
  const auto bad = test::RunCliCapturingStderr("plot heading --input " + junk + " --output " +
                                               test::TmpPath("x.svg"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find(junk), std::string::npos) << bad.err;
}

class VocabularySim : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim_ = new test::GaoSimulation();
    sim_->Generate();
    ASSERT_TRUE(io::ImuCsv::Write(Path("imu.csv"), sim_->imu));
    ASSERT_TRUE(io::WheelCsv::Write(Path("wheels.csv"), sim_->wheels));
    io::HeadingWriter csv(Path("heading.csv"), io::HeadingFormat::kCsv);
    io::HeadingWriter jsonl(Path("heading.jsonl"), io::HeadingFormat::kJsonLines);
    for (const auto& h : sim_->fixes) {
      const auto r = test::FixedHeadingRecord(2300, h.time_s, h.heading_deg, h.sigma_deg);
      csv.Write(r);
      jsonl.Write(r);
    }
    csv.Close();
    jsonl.Close();
  }
  static void TearDownTestSuite() { delete sim_; }
  static std::string Path(const std::string& name) { return test::TmpPath("vocab_" + name); }
  // fuse over the simulated drive; the output's text ("" when it failed).
  static std::string Fuse(const std::string& heading, const std::string& extra,
                          std::string* err = nullptr) {
    const std::string out = Path("fused.csv");
    std::remove(out.c_str());
    const auto r = test::RunCliCapturingStderr("fuse --imu " + Path("imu.csv") + " --wheels " +
                                               Path("wheels.csv") + " --heading " + heading +
                                               " --output " + out + " --step-s 0.5 " + extra);
    EXPECT_TRUE(NoThirdPartyLog(r.err)) << extra << ": " << r.err;
    if (err != nullptr) *err = r.err;
    return r.exit_code == 0 ? test::Slurp(out) : std::string();
  }
  static test::GaoSimulation* sim_;
};
test::GaoSimulation* VocabularySim::sim_ = nullptr;

TEST_F(VocabularySim, FuseReadsJsonLinesAndSharesOptionNames) {
  const std::string from_csv = Fuse(Path("heading.csv"), "");
  ASSERT_GT(from_csv.size(), 1000u);
  EXPECT_EQ(Fuse(Path("heading.jsonl"), ""), from_csv);
  const std::string yaw = Fuse(Path("heading.csv"), "--mounting-yaw-deg 10");
  ASSERT_FALSE(yaw.empty());
  EXPECT_NE(yaw, from_csv);
  EXPECT_EQ(Fuse(Path("heading.csv"), "--baseline-yaw-offset-deg 10"), yaw);
  const std::string arw = Fuse(Path("heading.csv"), "--gyro-arw-mdps-rthz 5");
  EXPECT_NE(arw, from_csv);
  EXPECT_EQ(Fuse(Path("heading.csv"), "--arw-mdps-rthz 5"), arw);
  const auto help = test::RunCli("fuse --help");
  EXPECT_NE(help.out.find("--mounting-yaw-deg"), std::string::npos) << help.out;
}

TEST_F(VocabularySim, NoThirdPartyLogOnAnyFusePath) {
  // Window (default), causal, batch, an IMU array of two, and a failing run.
  for (const std::string& extra :
       std::vector<std::string>{"--causal", "--batch", "--lag-s 1 --use-float",
                                "--imu " + Path("imu.csv") + " --imu-array-rate-hz 100"}) {
    std::string err;
    EXPECT_FALSE(Fuse(Path("heading.csv"), extra, &err).empty()) << extra << ": " << err;
  }
  std::string err;
  EXPECT_TRUE(Fuse(Path("heading.csv"), "--batch --gyro-z-down", &err).empty());
  EXPECT_NE(err.find("INCONSISTENT"), std::string::npos) << err;
}

TEST(VocabularyCli, NoThirdPartyLogOnCeresSolvePaths) {
  for (const char* extra : {"--baseline-sigma-m 0.05", "--search lambda", "--search direct",
                            "--mode instantaneous --frequencies single --systems G"}) {
    const auto r = test::RunCliCapturingStderr(kPair + " --end 2320:116430 --output - " + extra);
    EXPECT_EQ(r.exit_code, 0) << extra << ": " << r.err;
    EXPECT_TRUE(NoThirdPartyLog(r.err)) << extra << ": " << r.err;
  }
}

TEST(VocabularyCli, PlotAllanDrawsBothAllanOutputs) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<io::ImuSample> imu(20000);
  for (std::size_t i = 0; i < imu.size(); ++i) {
    imu[i].time_s = 1000.0 + 0.01 * static_cast<double>(i);
    for (int a = 0; a < 3; ++a) imu[i].gyro_radps[a] = 1e-3 * g(rng);
    imu[i].accel_mps2 = Eigen::Vector3d(0, 0, 9.81);
  }
  const std::string imu_path = test::TmpPath("vocab_allan_imu.csv");
  ASSERT_TRUE(io::ImuCsv::Write(imu_path, imu));
  const auto csv = test::RunCli("allan --imu " + imu_path + " --curve");
  ASSERT_EQ(csv.exit_code, 0);
  ASSERT_EQ(csv.out.rfind("tau_s,x_adev_dph,y_adev_dph,z_adev_dph\n0.01,", 0), 0u)
      << csv.out.substr(0, 100);
  const auto json = test::RunCli("allan --imu " + imu_path + " --curve --json");
  const auto no_curve = test::RunCli("allan --imu " + imu_path + " --json");
  ASSERT_EQ(json.exit_code, 0);
  ASSERT_EQ(no_curve.exit_code, 0);
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"curve.csv", csv.out}, {"curve.json", json.out}}) {
    const std::string input = test::WriteTmpFile("vocab_allan_" + name, text);
    const std::string png = test::TmpPath("vocab_allan_" + name + ".png");
    const auto run =
        test::RunCliCapturingStderr("plot allan --input " + input + " --output " + png);
    EXPECT_EQ(run.exit_code, 0) << name << ": " << run.err;
    EXPECT_GT(test::Slurp(png).size(), 1000u) << name;
  }
  const std::string bare = test::WriteTmpFile("vocab_allan_bare.json", no_curve.out);
  const auto run = test::RunCliCapturingStderr("plot allan --input " + bare + " --output " +
                                               test::TmpPath("vocab_bare.png"));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("allan --json --curve"), std::string::npos) << run.err;
}

TEST(VocabularyCli, InfoNamesAndReadsRtcm) {
  const auto help = test::RunCli("info --help");
  EXPECT_NE(help.out.find("RTCM 3"), std::string::npos) << help.out;
  const auto info = test::RunCli("info " + test::DataPath("rtcm/dropped-packets-STR24.rtcm3"));
  EXPECT_EQ(info.exit_code, 0);
  EXPECT_NE(info.out.find("RTCM 3 log"), std::string::npos) << info.out;
}

}  // namespace
}  // namespace dualheading
