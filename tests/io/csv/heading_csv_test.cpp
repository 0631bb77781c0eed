// HeadingCsv: the solve output format, status words, none rows with NaN,
// bad solution rows skipped, header errors fatal.
#include "dualheading/io/csv/heading_csv.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_paths.h"

namespace dualheading::io {
namespace {

TEST(HeadingCsv, ReadsStatusesAndTime) {
  const std::string text = std::string(HeadingCsv::kHeader) +
                           "\n"
                           "2200,604799.0,fixed,359.5,1.0,0.2,0.4,-0.01,1.0,0.02,1.0,9,4.5\n"
                           "2201,0.0,float,0.5,1.0,0.8,1.2,0.01,1.0,0.02,1.0,7,1.5\n"
                           "2201,1.0,none,nan,nan,nan,nan,,,,,0,\n"
                           "2201,2.0,bogus,1,1,1,1,1,1,1,1,1,1\n"      // line 5
                           "2201,3.0,fixed,nan,1,0.2,1,1,1,1,1,8,3\n"  // line 6
                           "2201,4.0,fixed,10,1,0,1,1,1,1,1,8,3\n";    // zero sigma
  WarningLog w;
  const auto r = HeadingCsv::Read(test::WriteTmpFile("heading.csv", text), &w);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].status, HeadingStatus::kFixed);
  EXPECT_EQ(r[1].status, HeadingStatus::kFloat);
  EXPECT_EQ(r[2].status, HeadingStatus::kNone);
  EXPECT_TRUE(std::isnan(r[2].heading_deg));
  EXPECT_DOUBLE_EQ(r[1].time_s - r[0].time_s, 1.0);
  EXPECT_DOUBLE_EQ(r[0].heading_deg, 359.5);
  EXPECT_DOUBLE_EQ(r[0].sigma_heading_deg, 0.2);
  EXPECT_EQ(r[0].num_sats, 9);
  EXPECT_DOUBLE_EQ(r[0].ratio, 4.5);
  EXPECT_EQ(w.count(), 3u);
  EXPECT_NE(w.messages()[0].find("heading.csv:5:"), std::string::npos);
}

TEST(HeadingCsv, HeaderProblemsAreFatal) {
  EXPECT_THROW(HeadingCsv::Read(test::WriteTmpFile("heading_bad.csv", "gps_week,tow_s,status\n")),
               ParseError);
  EXPECT_THROW(HeadingCsv::Read(test::WriteTmpFile("heading_unk.csv",
                                                   std::string(HeadingCsv::kHeader) + ",extra\n")),
               ParseError);
}

TEST(HeadingCsv, RatioMayBeInfiniteOrUnknown) {
  const std::string row = "2300,10.0,fixed,12.5,1,0.1,0.2,1,0,0,1,9,";
  const auto records = HeadingCsv::Read(test::WriteTmpFile(
      "heading_ratio.csv", std::string(HeadingCsv::kHeader) + "\n" + row + "inf\n" + "2300,11.0" +
                               row.substr(9) + "nan\n" + "2300,12.0" + row.substr(9) + "x\n"));
  ASSERT_EQ(records.size(), 2u);
  EXPECT_TRUE(std::isinf(records[0].ratio));
  EXPECT_TRUE(std::isnan(records[1].ratio));
}

TEST(HeadingCsv, ReadsPastTheColumnsOfLiveAndRelposnedRuns) {
  const auto records = HeadingCsv::Read(test::WriteTmpFile(
      "heading_live.csv", std::string(HeadingCsv::kHeader) +
                              ",latency_ms,relposned_valid\n"
                              "2300,10.0,fixed,12.5,1,0.1,0.2,1,0,0,1,9,5,0.42,1\n"));
  ASSERT_EQ(records.size(), 1u);
  EXPECT_DOUBLE_EQ(records[0].heading_deg, 12.5);
  EXPECT_EQ(records[0].num_sats, 9);
}

TEST(HeadingCsv, RoundTrip) {
  HeadingRecord a;
  a.gps_week = 2300;
  a.tow_s = 1234.5;
  a.status = HeadingStatus::kFixed;
  a.heading_deg = 123.456;
  a.sigma_heading_deg = 0.2;
  a.length_m = 1.0;
  a.num_sats = 11;
  const auto path = test::TmpPath("heading_rt.csv");
  ASSERT_TRUE(HeadingCsv::Write(path, {a}));
  const auto r = HeadingCsv::Read(path);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(r[0].heading_deg, 123.456, 1e-6);
  EXPECT_EQ(r[0].gps_week, 2300);
  EXPECT_EQ(r[0].num_sats, 11);
}

// A week or satellite count beyond int used to be narrowed to a wrong value
// (6442452144 read as week 2200); such rows are now skipped with a warning.
TEST(HeadingCsv, IntegerFieldsBeyondIntAreRejected) {
  const std::string text = std::string(HeadingCsv::kHeader) +
                           "\n"
                           "6442452144,1.0,fixed,10,1,0.2,0.4,0,1,0,1,9,4.5\n"
                           "2200,2.0,fixed,10,1,0.2,0.4,0,1,0,1,4294967305,4.5\n"
                           "2200,3.0,fixed,10,1,0.2,0.4,0,1,0,1,9,4.5\n";
  WarningLog w;
  const auto r = HeadingCsv::Read(test::WriteTmpFile("heading_bigint.csv", text), &w);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].gps_week, 2200);
  EXPECT_DOUBLE_EQ(r[0].tow_s, 3.0);
  EXPECT_EQ(w.count(), 2u);
}

}  // namespace
}  // namespace dualheading::io
