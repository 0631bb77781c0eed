// ImuCalibrationFile: a two-sensor file read back exactly, Write/Read round
// trip, and every malformed case a ParseError naming file, line or key.
#include "dualheading/io/json/imu_calibration_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dualheading/io/constants.h"
#include "test_paths.h"

namespace dualheading::io {
namespace {

using ::testing::HasSubstr;

const char* kGood = R"({
  "format": "dualheading-imu-calibration",
  "version": 1,
  "sensors": [
    {"id": "imu00",
     "gyro": {"offset_dps": [0.1, -0.2, 0.3],
              "scale_factor_error": [0.01, -0.02, 0.005],
              "cross_axis": [[0, 0.001, -0.002], [0.003, 0, 0.004], [-0.005, 0.006, 0]]},
     "accel": {"offset_mps2": [0.05, 0.06, -0.07],
               "scale_factor_error": [0.001, 0.002, 0.003],
               "cross_axis": [[0, 1e-4, 2e-4], [3e-4, 0, 4e-4], [5e-4, 6e-4, 0]]}},
    {"id": "imu01",
     "gyro": {"offset_radps": [1e-3, 2e-3, 3e-3],
              "scale_factor_error": [0, 0, 0],
              "cross_axis": [[0, 0, 0], [0, 0, 0], [0, 0, 0]]}}
  ]
})";

// kGood with one substring replaced (checked to occur).
std::string Variant(const std::string& from, const std::string& to) {
  std::string s = kGood;
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

// Parses `text` expecting a ParseError; returns its message.
std::string ErrorOf(const std::string& text, long* line = nullptr) {
  const std::string path = test::WriteTmpFile("bad_cal.json", text);
  try {
    ImuCalibrationFile::Read(path);
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), path);
    if (line != nullptr) *line = e.line();
    return e.what();
  }
  ADD_FAILURE() << "no ParseError for:\n" << text;
  return "";
}

TEST(ImuCalibrationFile, ReadsTwoSensors) {
  const auto cal = ImuCalibrationFile::Read(test::WriteTmpFile("good_cal.json", kGood));
  ASSERT_EQ(cal.size(), 2u);
  const ImuCalibration& a = cal[0];
  EXPECT_EQ(a.id, "imu00");
  EXPECT_NEAR(a.gyro_offset_radps.y(), -0.2 * kDegToRad, 1e-15);
  EXPECT_DOUBLE_EQ(a.gyro_scale_factor_error.y(), -0.02);
  EXPECT_DOUBLE_EQ(a.gyro_cross_axis(0, 1), 0.001);  // row = measured axis, column = true axis
  EXPECT_DOUBLE_EQ(a.gyro_cross_axis(2, 0), -0.005);
  EXPECT_TRUE(a.has_accel);
  EXPECT_DOUBLE_EQ(a.accel_offset_mps2.z(), -0.07);
  EXPECT_DOUBLE_EQ(a.accel_cross_axis(1, 2), 4e-4);
  const Eigen::Matrix3d m = a.GyroDistortion();
  EXPECT_DOUBLE_EQ(m(0, 0), 1.01);
  EXPECT_DOUBLE_EQ(m(2, 2), 1.005);
  EXPECT_DOUBLE_EQ(m(1, 0), 0.003);
  const ImuCalibration& b = cal[1];
  EXPECT_DOUBLE_EQ(b.gyro_offset_radps.z(), 3e-3);  // radps taken as is
  EXPECT_FALSE(b.has_accel);
  EXPECT_TRUE(b.AccelDistortion().isIdentity());
  EXPECT_EQ(ImuCalibrationFile::Find(cal, "imu01"), &cal[1]);
  EXPECT_EQ(ImuCalibrationFile::Find(cal, "imu02"), nullptr);
}

TEST(ImuCalibrationFile, WriteReadRoundTrip) {
  const auto cal = ImuCalibrationFile::Read(test::WriteTmpFile("good_cal.json", kGood));
  const std::string path = test::TmpPath("roundtrip_cal.json");
  ASSERT_TRUE(ImuCalibrationFile::Write(path, cal));
  const auto back = ImuCalibrationFile::Read(path);
  ASSERT_EQ(back.size(), cal.size());
  for (std::size_t i = 0; i < cal.size(); ++i) {
    EXPECT_EQ(back[i].id, cal[i].id);
    EXPECT_LT((back[i].gyro_offset_radps - cal[i].gyro_offset_radps).norm(), 1e-15);
    EXPECT_EQ(back[i].gyro_scale_factor_error, cal[i].gyro_scale_factor_error);
    EXPECT_EQ(back[i].gyro_cross_axis, cal[i].gyro_cross_axis);
    EXPECT_EQ(back[i].has_accel, cal[i].has_accel);
    EXPECT_EQ(back[i].accel_cross_axis, cal[i].accel_cross_axis);
  }
}

TEST(ImuCalibrationFile, MissingKeysNameTheKey) {
  EXPECT_THAT(ErrorOf(Variant(R"("scale_factor_error": [0.01, -0.02, 0.005],)", "")),
              HasSubstr("sensors[0].gyro.scale_factor_error': missing"));
  EXPECT_THAT(ErrorOf(Variant(R"("offset_radps": [1e-3, 2e-3, 3e-3],)", "")),
              HasSubstr("sensors[1].gyro.offset_dps': give exactly one"));
  EXPECT_THAT(ErrorOf(Variant(R"("id": "imu01",)", "")), HasSubstr("sensors[1].id': missing"));
  EXPECT_THAT(ErrorOf(R"({"version": 1})"), HasSubstr("'sensors': missing"));
  EXPECT_THAT(ErrorOf(R"({"sensors": []})"), HasSubstr("non-empty"));
  // Both units at once, a misspelt key, a duplicate id.
  EXPECT_THAT(ErrorOf(Variant(R"("offset_radps")", R"("offset_dps": [0,0,0], "offset_radps")")),
              HasSubstr("exactly one"));
  EXPECT_THAT(ErrorOf(Variant("cross_axis", "crossaxis")),
              HasSubstr("sensors[0].gyro.crossaxis': unknown key"));
  EXPECT_THAT(ErrorOf(Variant(R"("id": "imu01")", R"("id": "imu00")")),
              HasSubstr("duplicate id imu00"));
  EXPECT_THAT(ErrorOf(Variant("\"version\": 1", "\"version\": 2")), HasSubstr("'version'"));
}

TEST(ImuCalibrationFile, BadMatrixAndVectorSizes) {
  EXPECT_THAT(ErrorOf(Variant("[[0, 0.001, -0.002], [0.003, 0, 0.004], [-0.005, 0.006, 0]]",
                              "[[0, 0.001, -0.002], [0.003, 0, 0.004]]")),
              HasSubstr("sensors[0].gyro.cross_axis': must be a 3x3 array"));
  EXPECT_THAT(ErrorOf(Variant("[0.003, 0, 0.004]", "[0.003, 0]")),
              HasSubstr("sensors[0].gyro.cross_axis[1]': must be a row of 3"));
  EXPECT_THAT(ErrorOf(Variant("[0.1, -0.2, 0.3]", "[0.1, -0.2]")),
              HasSubstr("sensors[0].gyro.offset_dps': must be an array of 3"));
  EXPECT_THAT(ErrorOf(Variant("[0.003, 0, 0.004]", "[0.003, 0.01, 0.004]")),
              HasSubstr("diagonal must be 0"));
  // Percent instead of a fraction.
  EXPECT_THAT(ErrorOf(Variant("[0.01, -0.02, 0.005]", "[1.0, -2.0, 0.5]")),
              HasSubstr("sensors[0].gyro.scale_factor_error': entries must be below 0.5"));
}

TEST(ImuCalibrationFile, NanAndNonNumbers) {
  // NaN is not JSON: a syntax error with the line of the literal (line 6).
  long line = 0;
  EXPECT_THAT(ErrorOf(Variant("[0.1, -0.2, 0.3]", "[NaN, -0.2, 0.3]"), &line),
              HasSubstr("invalid JSON"));
  EXPECT_EQ(line, 6);
  EXPECT_THAT(ErrorOf(Variant("[0.1, -0.2, 0.3]", R"([0.1, "nan", 0.3])")),
              HasSubstr("sensors[0].gyro.offset_dps[1]': must be a number"));
  EXPECT_THAT(ErrorOf(Variant("[0.1, -0.2, 0.3]", "[0.1, 1e999, 0.3]")), HasSubstr("bad_cal.json"));
  EXPECT_THAT(ErrorOf(""), HasSubstr("invalid JSON"));
}

TEST(ImuCalibrationFile, BundledExampleIsValid) {
  const auto cal =
      ImuCalibrationFile::Read(test::DataPath("calibration/example_imu_calibration.json"));
  ASSERT_EQ(cal.size(), 2u);
  EXPECT_TRUE(cal[0].has_accel);
  EXPECT_FALSE(cal[1].has_accel);
  EXPECT_NEAR(cal[0].gyro_offset_radps.x(), 0.012 * kDegToRad, 1e-15);
  EXPECT_DOUBLE_EQ(cal[1].gyro_offset_radps.z(), -0.00041);
}

TEST(ImuCalibrationFile, MissingFile) {
  try {
    ImuCalibrationFile::Read(test::TmpPath("no_such_cal.json"));
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot open"));
  }
}

}  // namespace
}  // namespace dualheading::io
