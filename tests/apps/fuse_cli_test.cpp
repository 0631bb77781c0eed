// `dualheading fuse` end to end: the synthetic drive of
// tests/nav/gao_simulation_fixture.h written as IMU, wheel and heading CSVs
// (times as GPS seconds of week), fused in batch and window mode.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "apps/popen_cli.h"
#include "io/heading_csv.h"
#include "io/imu_csv.h"
#include "io/wheel_csv.h"
#include "nav/gao_simulation_fixture.h"

namespace dualheading {
namespace {

constexpr double kTow0 = 345600.0;  // the drive starts Wednesday 00:00 GPS time
constexpr int kWeek = 2300;

struct Files {
  std::string imu, wheels, heading;
};

Files WriteInputs(const test::GaoSimulation& sim) {
  Files f{test::TmpPath("fuse_imu.csv"), test::TmpPath("fuse_wheels.csv"),
          test::TmpPath("fuse_heading.csv")};
  auto imu = sim.imu;
  for (auto& s : imu) s.time_s += kTow0;
  auto wheels = sim.wheels;
  for (auto& w : wheels) w.time_s += kTow0;
  std::vector<io::HeadingRecord> recs;
  for (const auto& h : sim.fixes) {
    io::HeadingRecord r;
    r.gps_week = kWeek;
    r.tow_s = h.time_s + kTow0;
    r.status = io::HeadingStatus::kFixed;
    r.heading_deg = h.heading_deg;
    r.sigma_heading_deg = h.sigma_deg;
    r.sigma_pitch_deg = 0.4;
    r.length_m = 1.0;
    r.num_sats = 10;
    r.ratio = 5.0;
    recs.push_back(r);
  }
  io::HeadingRecord none;  // an epoch without a solution is ignored
  none.gps_week = kWeek;
  none.tow_s = kTow0 + 150.5;
  none.status = io::HeadingStatus::kNone;
  const auto pos =
      std::find_if(recs.begin(), recs.end(), [&](const auto& r) { return r.tow_s > none.tow_s; });
  recs.insert(pos, none);
  EXPECT_TRUE(io::ImuCsv::Write(f.imu, imu));
  EXPECT_TRUE(io::WheelCsv::Write(f.wheels, wheels));
  EXPECT_TRUE(io::HeadingCsv::Write(f.heading, recs));
  return f;
}

struct Row {
  double t, heading, sigma, east, north, bias;
};

std::vector<Row> ReadOutput(const std::string& path, std::string* header) {
  std::ifstream in(path);
  std::getline(in, *header);
  std::vector<Row> rows;
  std::string line;
  while (std::getline(in, line)) {
    Row r{};
    char c;
    std::istringstream ss(line);
    ss >> r.t >> c >> r.heading >> c >> r.sigma >> c >> r.east >> c >> r.north >> c >> r.bias;
    if (ss) rows.push_back(r);
  }
  return rows;
}

class FuseCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim_ = new test::GaoSimulation();
    sim_->Generate();
    files_ = new Files(WriteInputs(*sim_));
  }
  static void TearDownTestSuite() {
    delete sim_;
    delete files_;
  }
  void CheckRun(const std::string& extra) {
    const std::string out = test::TmpPath("fuse_out.csv");
    std::remove(out.c_str());
    const auto r = test::RunCli("fuse --imu " + files_->imu + " --wheels " + files_->wheels +
                                " --heading " + files_->heading + " --output " + out + " " + extra);
    ASSERT_EQ(r.exit_code, 0);
    std::string header;
    const auto rows = ReadOutput(out, &header);
    EXPECT_EQ(header, "time_s,heading_deg,sigma_heading_deg,east_m,north_m,gyro_bias_dps");
    ASSERT_EQ(rows.size(), 2951u);
    EXPECT_NEAR(rows.front().t, kTow0, 1e-6);
    double sum2 = 0.0, bias = 0.0;
    for (const auto& row : rows) {
      const double e = test::AngleDiffDeg(row.heading, sim_->TrueHeadingDeg(row.t - kTow0));
      sum2 += e * e;
      bias += row.bias;
      EXPECT_GT(row.sigma, 0.0);
    }
    const double rmse = std::sqrt(sum2 / rows.size());
    std::printf("fuse %s: rmse %.4f deg, mean bias %.5f dps\n", extra.c_str(), rmse,
                bias / rows.size());
    EXPECT_LT(rmse, sim_->fix_sigma_deg);
    EXPECT_NEAR(bias / rows.size(), sim_->gyro_bias_dps, 0.03 * sim_->gyro_bias_dps);
  }
  static test::GaoSimulation* sim_;
  static Files* files_;
};
test::GaoSimulation* FuseCli::sim_ = nullptr;
Files* FuseCli::files_ = nullptr;

TEST_F(FuseCli, Batch) { CheckRun("--batch"); }
TEST_F(FuseCli, SlidingWindow) { CheckRun(""); }

TEST_F(FuseCli, BadInputExitsTwo) {
  const std::string out = test::TmpPath("fuse_bad.csv");
  EXPECT_EQ(test::RunCli("fuse --imu " + test::TmpPath("missing.csv") + " --wheels " +
                         files_->wheels + " --heading " + files_->heading + " --output " + out)
                .exit_code,
            2);
  // A heading file where an IMU file is expected: unknown columns.
  EXPECT_EQ(test::RunCli("fuse --imu " + files_->heading + " --wheels " + files_->wheels +
                         " --heading " + files_->heading + " --output " + out)
                .exit_code,
            2);
  EXPECT_EQ(test::RunCli("fuse --imu " + files_->imu).exit_code, 2);
}

}  // namespace
}  // namespace dualheading
