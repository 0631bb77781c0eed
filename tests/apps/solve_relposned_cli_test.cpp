// `dualheading solve --compare-relposned` on a simulated UBX pair whose rover
// log gets synthetic NAV-RELPOSNED frames (the bundled UBX logs carry none):
// the three extra columns, the F9 heading matched by time tag, invalid
// messages flagged, our heading minus theirs equal to the planted offset, the
// summary line; and a clear usage error when neither log is UBX.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "dualheading/io/angles.h"
#include "dualheading/io/csv/truth_csv.h"
#include "dualheading/io/ubx/ubx_messages.h"
#include "dualheading/io/ubx/ubx_writer.h"
#include "popen_cli.h"
#include "test_paths.h"

namespace dualheading {
namespace {

constexpr double kOffsetDeg = 0.3;  // planted: RELPOSNED = truth + offset

std::vector<std::uint8_t> RelPosNedPayload(double tow_s, double heading_deg, bool valid) {
  std::vector<std::uint8_t> b(64, 0);
  b[0] = 1;  // version 1 (F9 HPG 1.10+)
  auto put = [&b](std::size_t at, std::uint32_t v) { std::memcpy(&b[at], &v, 4); };
  put(4, static_cast<std::uint32_t>(std::llround(tow_s * 1000)));
  put(24, static_cast<std::uint32_t>(std::llround(heading_deg * 1e5)));
  // gnssFixOK, diffSoln, relPosValid, carrSoln fixed, isMoving, and
  // relPosHeadingValid only when valid.
  put(60, 0x1u | 0x2u | 0x4u | (2u << 3) | 0x20u | (valid ? 0x100u : 0u));
  return b;
}

struct Row {
  std::map<std::string, std::string> f;
  double num(const std::string& k) const { return std::stod(f.at(k)); }
};

std::vector<Row> ReadCsv(const std::string& path, std::string* header) {
  std::ifstream in(path);
  std::getline(in, *header);
  std::vector<std::string> names;
  std::stringstream hs(*header);
  for (std::string n; std::getline(hs, n, ',');) names.push_back(n);
  std::vector<Row> rows;
  for (std::string line; std::getline(in, line);) {
    Row r;
    std::stringstream s(line);
    std::size_t i = 0;
    for (std::string v; std::getline(s, v, ',') && i < names.size(); ++i) r.f[names[i]] = v;
    rows.push_back(r);
  }
  return rows;
}

class SolveRelPosNedCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = test::TmpPath("relposned_sim");
    const auto sim = test::RunCli(
        "simulate --nav " + test::DataPath("real/septentrio_static_1m/base.nav") + " --scenario " +
        test::DataPath("scenarios/sway_2m.json") + " --out-dir " + dir_ + " --ubx");
    ASSERT_EQ(sim.exit_code, 0);
    truth_ = io::TruthCsv::Read(dir_ + "/truth.csv");
    ASSERT_FALSE(truth_.empty());
    std::ofstream out(dir_ + "/rover.ubx", std::ios::binary | std::ios::app);
    for (std::size_t k = 0; k < truth_.size(); ++k) {
      const double h = io::Wrap360_deg(truth_[k].heading_deg + kOffsetDeg);
      const auto frame =
          io::EncodeUbxFrame(io::kUbxClassNav, io::kUbxIdNavRelPosNed,
                             RelPosNedPayload(truth_[k].tow_s, h, /*valid=*/k % 10 != 5));
      out.write(reinterpret_cast<const char*>(frame.data()),
                static_cast<std::streamsize>(frame.size()));
    }
  }
  static std::string dir_;
  static std::vector<io::TruthRecord> truth_;
};
std::string SolveRelPosNedCli::dir_;
std::vector<io::TruthRecord> SolveRelPosNedCli::truth_;

TEST_F(SolveRelPosNedCli, AddsTheF9HeadingAndTheDifference) {
  const std::string out = dir_ + "/compare.csv";
  const auto run = test::RunCliCapturingStderr("solve --base " + dir_ + "/base.ubx --rover " +
                                               dir_ + "/rover.ubx --baseline-length 2" +
                                               " --compare-relposned --output " + out);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::string header;
  const auto rows = ReadCsv(out, &header);
  EXPECT_NE(header.find(",relposned_heading_deg,relposned_valid,heading_minus_relposned_deg"),
            std::string::npos);
  ASSERT_EQ(rows.size(), truth_.size());
  int fixed_valid = 0, invalid = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Row& r = rows[k];
    const double planted = io::Wrap360_deg(truth_[k].heading_deg + kOffsetDeg);
    EXPECT_NEAR(r.num("relposned_heading_deg"), planted, 1e-4) << k;
    const bool valid = k % 10 != 5;
    EXPECT_EQ(r.f.at("relposned_valid"), valid ? "1" : "0") << k;
    if (!valid) {
      ++invalid;
      EXPECT_EQ(r.f.at("heading_minus_relposned_deg"), "nan");
      continue;
    }
    if (r.f.at("status") == "none") {
      EXPECT_EQ(r.f.at("heading_minus_relposned_deg"), "nan");
      continue;
    }
    const double ours = r.num("heading_deg");
    const double diff = r.num("heading_minus_relposned_deg");
    EXPECT_NEAR(diff, io::AngleDiff_deg(ours, planted), 1e-3) << k;
    EXPECT_GE(diff, -180.0);
    EXPECT_LT(diff, 180.0);
    if (r.f.at("status") == "fixed") {
      ++fixed_valid;
      EXPECT_NEAR(diff, -kOffsetDeg, 0.5) << "epoch " << k;  // ours is right to ~0.1 deg
    }
  }
  EXPECT_EQ(invalid, static_cast<int>(truth_.size() / 10));
  EXPECT_GT(fixed_valid, static_cast<int>(truth_.size()) / 2);
  // Summary: matched epochs and the mean difference near the planted offset.
  const auto at = run.err.find("heading - RELPOSNED mean ");
  ASSERT_NE(at, std::string::npos) << run.err;
  const double mean = std::stod(run.err.substr(at + 25));
  EXPECT_NEAR(mean, -kOffsetDeg, 0.1) << run.err;
  EXPECT_NE(run.err.find(std::to_string(truth_.size()) + " messages"), std::string::npos)
      << run.err;
}

TEST_F(SolveRelPosNedCli, JsonLinesCarryTheColumnsToo) {
  const auto run = test::RunCli("solve --base " + dir_ + "/base.ubx --rover " + dir_ +
                                "/rover.ubx --baseline-length 2 --compare-relposned --quiet" +
                                " --format jsonl");
  ASSERT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("\"relposned_valid\":0"), std::string::npos);
  EXPECT_NE(run.out.find("\"relposned_valid\":1,\"heading_minus_relposned_deg\":"),
            std::string::npos);
}

TEST(SolveRelPosNedCliErrors, NeitherLogUbxIsAUsageError) {
  const std::string d = test::DataPath("real/septentrio_static_1m/");
  const auto run = test::RunCliCapturingStderr(
      "solve --base " + d + "base.obs --rover " + d + "rover.obs --nav " + d +
      "base.nav --baseline-length 0.99 --compare-relposned");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--compare-relposned needs a UBX log"), std::string::npos) << run.err;
  EXPECT_TRUE(run.out.empty());
}

}  // namespace
}  // namespace dualheading
