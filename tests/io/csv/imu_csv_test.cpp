// ImuCsv: units from column names, tolerance to blank/out-of-order/bad rows,
// fatal header problems.
#include "dualheading/io/csv/imu_csv.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dualheading/io/constants.h"
#include "dualheading/io/diagnostics.h"
#include "test_paths.h"

namespace dualheading::io {
namespace {

constexpr const char* kHeaderDps =
    "time_s,gyro_x_dps,gyro_y_dps,gyro_z_dps,accel_x_mps2,accel_y_mps2,accel_z_mps2\n";

TEST(ImuCsv, ReadsDegreesAndConvertsToRadians) {
  const auto path = test::WriteTmpFile("imu_dps.csv", std::string(kHeaderDps) +
                                                          "0.000,1,2,90,0.1,0.2,9.81\n"
                                                          "0.005,0,0,-45,0,0,9.8\n");
  WarningLog w;
  const auto s = ImuCsv::Read(path, &w);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(w.count(), 0u);
  EXPECT_NEAR(s[0].gyro_radps.z(), kPi / 2, 1e-12);
  EXPECT_NEAR(s[0].gyro_radps.x(), kDegToRad, 1e-12);
  EXPECT_NEAR(s[1].gyro_radps.z(), -kPi / 4, 1e-12);
  EXPECT_DOUBLE_EQ(s[0].accel_mps2.z(), 9.81);
  EXPECT_DOUBLE_EQ(s[1].time_s, 0.005);
}

TEST(ImuCsv, RadpsColumnsInAnyOrder) {
  const auto path = test::WriteTmpFile("imu_radps.csv",
                                       "accel_z_mps2,gyro_z_radps,time_s,gyro_x_radps,gyro_y_radps,"
                                       "accel_x_mps2,accel_y_mps2\n9.8,0.5,1.0,0.1,0.2,0,0\n");
  const auto s = ImuCsv::Read(path);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_DOUBLE_EQ(s[0].gyro_radps.z(), 0.5);
  EXPECT_DOUBLE_EQ(s[0].gyro_radps.x(), 0.1);
  EXPECT_DOUBLE_EQ(s[0].time_s, 1.0);
  EXPECT_DOUBLE_EQ(s[0].accel_mps2.z(), 9.8);
}

TEST(ImuCsv, TolerantToBlankReorderedAndBadRows) {
  const auto path = test::WriteTmpFile("imu_messy.csv", std::string("# comment\n\n") + kHeaderDps +
                                                            "0.00,0,0,1,0,0,9.8\n"
                                                            "\n"
                                                            "0.02,0,0,3,0,0,9.8\n"
                                                            "0.01,0,0,2,0,0,9.8\n"    // reordered
                                                            "0.03,nan,0,4,0,0,9.8\n"  // line 8: NaN
                                                            "0.04,0,abc,5,0,0,9.8\n"  // line 9
                                                            "0.05,0,0,6,0,0\n"  // line 10: short
                                                            "0.06,0,0,7,0,0,9.8\n");
  WarningLog w;
  const auto s = ImuCsv::Read(path, &w);
  ASSERT_EQ(s.size(), 4u);
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_LT(s[i - 1].time_s, s[i].time_s);
  EXPECT_NEAR(s[1].gyro_radps.z(), 2 * kDegToRad, 1e-12);
  EXPECT_EQ(w.count(), 3u);
  ASSERT_GE(w.messages().size(), 1u);
  EXPECT_NE(w.messages()[0].find("imu_messy.csv:8:"), std::string::npos) << w.messages()[0];
}

TEST(ImuCsv, RowBeyondReorderWindowIsDroppedWithWarning) {
  std::string text = kHeaderDps;
  for (int i = 1; i <= 40; ++i) text += std::to_string(i) + ",0,0,0,0,0,9.8\n";
  text += "0.5,0,0,0,0,0,9.8\n";  // 40 rows late
  WarningLog w;
  const auto s = ImuCsv::Read(test::WriteTmpFile("imu_late.csv", text), &w);
  EXPECT_EQ(s.size(), 40u);
  EXPECT_EQ(w.count(), 1u);
}

TEST(ImuCsv, HeaderProblemsAreFatal) {
  EXPECT_THROW(ImuCsv::Read(test::TmpPath("no_such_imu.csv")), ParseError);
  EXPECT_THROW(ImuCsv::Read(test::WriteTmpFile("imu_empty.csv", "\n\n")), ParseError);
  EXPECT_THROW(
      ImuCsv::Read(test::WriteTmpFile("imu_missing.csv", "time_s,gyro_x_dps,gyro_y_dps\n")),
      ParseError);
  EXPECT_THROW(
      ImuCsv::Read(test::WriteTmpFile("imu_unknown.csv",
                                      "time_s,gyro_x_dps,gyro_y_dps,gyro_z_dps,accel_x_mps2,"
                                      "accel_y_mps2,accel_z_mps2,temp_c\n")),
      ParseError);
  EXPECT_THROW(
      ImuCsv::Read(test::WriteTmpFile("imu_mixed.csv",
                                      "time_s,gyro_x_dps,gyro_y_radps,gyro_z_dps,accel_x_mps2,"
                                      "accel_y_mps2,accel_z_mps2\n")),
      ParseError);
  try {
    ImuCsv::Read(test::WriteTmpFile("imu_line.csv", "\ntime_s,gyro_x_dps\n"));
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 2);
  }
}

TEST(ImuCsv, WriteThenReadRoundTrips) {
  std::vector<ImuSample> in(3);
  for (int i = 0; i < 3; ++i) {
    in[i].time_s = 0.005 * i;
    in[i].gyro_radps = Eigen::Vector3d(0.001 * i, -0.002, 0.3);
    in[i].accel_mps2 = Eigen::Vector3d(0.1, 0.2, 9.81);
  }
  for (auto unit : {ImuCsv::GyroUnit::kDps, ImuCsv::GyroUnit::kRadps}) {
    const auto path = test::TmpPath("imu_rt.csv");
    ASSERT_TRUE(ImuCsv::Write(path, in, unit));
    const auto out = ImuCsv::Read(path);
    ASSERT_EQ(out.size(), 3u);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(out[i].time_s, in[i].time_s, 1e-9);
      EXPECT_NEAR((out[i].gyro_radps - in[i].gyro_radps).norm(), 0.0, 1e-9);
    }
  }
}

}  // namespace
}  // namespace dualheading::io

namespace dualheading::io {
namespace {

// A gyro value of 1e308 made `allan` print inf and `fuse` die: values beyond
// the physical limits are rows skipped with a warning naming file and line.
TEST(ImuCsv, AbsurdValuesAreSkippedWithAWarningNamingTheLine) {
  const auto path = test::WriteTmpFile("imu_absurd.csv", std::string(kHeaderDps) +
                                                             "0.00,1,2,3,0,0,9.8\n"
                                                             "0.01,1e308,2,3,0,0,9.8\n"
                                                             "0.02,1,-6000,3,0,0,9.8\n"
                                                             "0.03,1,2,3,0,2500,9.8\n"
                                                             "1e300,1,2,3,0,0,9.8\n"
                                                             "0.05,4999,2,3,0,0,1999\n");
  WarningLog w;
  const auto s = ImuCsv::Read(path, &w);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[1].time_s, 0.05);
  ASSERT_EQ(w.count(), 4u);
  const auto m = w.messages();
  EXPECT_EQ(m[0].rfind(path + ":3: gyro rate beyond", 0), 0u) << m[0];
  EXPECT_EQ(m[1].rfind(path + ":4: gyro rate beyond", 0), 0u) << m[1];
  EXPECT_EQ(m[2].rfind(path + ":5: specific force beyond", 0), 0u) << m[2];
  EXPECT_EQ(m[3].rfind(path + ":6: absurd time", 0), 0u) << m[3];
  // The same limit in rad/s.
  const auto radps = test::WriteTmpFile(
      "imu_absurd_radps.csv",
      "time_s,gyro_x_radps,gyro_y_radps,gyro_z_radps,accel_x_mps2,accel_y_mps2,accel_z_mps2\n"
      "0,80,0,0,0,0,9.8\n1,90,0,0,0,0,9.8\n");
  WarningLog w2;
  EXPECT_EQ(ImuCsv::Read(radps, &w2).size(), 1u);
  EXPECT_EQ(w2.count(), 1u);
}

// Endless or binary input is refused at once, a zero-filled tail ends the
// file with a warning.
TEST(ImuCsv, DevZeroRandomBytesAndNulTail) {
  EXPECT_THROW(ImuCsv::Read("/dev/zero"), ParseError);
  try {
    ImuCsv::Read("/dev/urandom");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_LE(e.line(), 2) << e.what();
  }
  const auto path = test::WriteTmpFile("imu_nul.csv", std::string(kHeaderDps) +
                                                          "0.00,1,2,3,0,0,9.8\n"
                                                          "0.01,1,2,3,0,0,9.8\n" +
                                                          std::string(100000, '\0'));
  WarningLog w;
  EXPECT_EQ(ImuCsv::Read(path, &w).size(), 2u);
  ASSERT_EQ(w.count(), 1u);
  EXPECT_EQ(w.messages()[0].rfind(path + ":4: NUL bytes", 0), 0u) << w.messages()[0];
}

}  // namespace
}  // namespace dualheading::io
