// `dualheading allan` end to end on a generated IMU CSV with known gyro noise
// per axis.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "apps/popen_cli.h"
#include "dualheading/io/constants.h"
#include "dualheading/io/csv/imu_csv.h"

namespace dualheading {
namespace {

TEST(AllanCli, RecoversArwPerAxis) {
  // 100 Hz for 30 min; ARW 1.54, 3.0 and 6.0 mdps/sqrt(Hz) on x, y, z.
  const double rate_hz = 100.0;
  const double arw_dps_rts[3] = {1.54e-3, 3.0e-3, 6.0e-3};
  std::mt19937 rng(2024);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<io::ImuSample> imu(static_cast<std::size_t>(1800 * rate_hz));
  for (std::size_t i = 0; i < imu.size(); ++i) {
    imu[i].time_s = 1000.0 + static_cast<double>(i) / rate_hz;
    for (int a = 0; a < 3; ++a)
      imu[i].gyro_radps[a] = arw_dps_rts[a] * std::sqrt(rate_hz) * g(rng) * io::kDegToRad;
    imu[i].accel_mps2 = Eigen::Vector3d(0, 0, 9.81);
  }
  const std::string path = test::TmpPath("allan_cli_imu.csv");
  ASSERT_TRUE(io::ImuCsv::Write(path, imu, io::ImuCsv::GyroUnit::kRadps));
  const auto r = test::RunCli("allan --imu " + path + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("samples").get<int>(), 180000);
  EXPECT_NEAR(j.at("tau0_s").get<double>(), 0.01, 1e-6);
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const auto& ax = j.at(axes[a]);
    EXPECT_TRUE(ax.at("arw_found").get<bool>());
    EXPECT_NEAR(ax.at("arw_mdps_rthz").get<double>() / (arw_dps_rts[a] * 1e3), 1.0, 0.05)
        << axes[a];
    // B is the Allan minimum over 0.664.
    EXPECT_NEAR(ax.at("bias_instability_dph").get<double>() * 0.6643,
                ax.at("bis_dph").get<double>(), 1e-3 * ax.at("bis_dph").get<double>());
  }
}

TEST(AllanCli, BadInputExitsTwo) {
  EXPECT_EQ(test::RunCli("allan --imu " + test::TmpPath("does_not_exist.csv")).exit_code, 2);
  EXPECT_EQ(test::RunCli("allan").exit_code, 2);
}

}  // namespace
}  // namespace dualheading
