// WheelCsv: cumulative integer ticks, tolerance to bad rows, fatal header errors.
#include "dualheading/io/csv/wheel_csv.h"

#include <gtest/gtest.h>

#include "test_paths.h"

namespace dualheading::io {
namespace {

TEST(WheelCsv, ReadsTicksAndSkipsBadRows) {
  const auto path = test::WriteTmpFile("wheel.csv",
                                       "time_s,left_ticks,right_ticks\n"
                                       "0.00,0,0\n"
                                       "0.02,20,22\n"
                                       "0.01,10,11\n"
                                       "\n"
                                       "0.03,3.5,33\n"  // line 6: not an integer
                                       "nan,40,44\n"    // line 7
                                       "0.05,-5,50\n");
  WarningLog w;
  const auto s = WheelCsv::Read(path, &w);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[1].left_ticks, 10);
  EXPECT_EQ(s[2].right_ticks, 22);
  EXPECT_EQ(s[3].left_ticks, -5);
  EXPECT_EQ(w.count(), 2u);
  EXPECT_NE(w.messages()[0].find("wheel.csv:6:"), std::string::npos);
}

TEST(WheelCsv, DuplicateTimeIsWarned) {
  WarningLog w;
  const auto s = WheelCsv::Read(
      test::WriteTmpFile("wheel_dup.csv", "right_ticks,time_s,left_ticks\n1,0,2\n3,0,4\n"), &w);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].left_ticks, 2);
  EXPECT_EQ(s[0].right_ticks, 1);
  EXPECT_EQ(w.count(), 1u);
}

TEST(WheelCsv, HeaderProblemsAreFatal) {
  EXPECT_THROW(WheelCsv::Read(test::WriteTmpFile("wheel_nohdr.csv", "")), ParseError);
  EXPECT_THROW(WheelCsv::Read(test::WriteTmpFile("wheel_miss.csv", "time_s,left_ticks\n0,1\n")),
               ParseError);
  EXPECT_THROW(WheelCsv::Read(test::WriteTmpFile("wheel_unk.csv",
                                                 "time_s,left_ticks,right_ticks,speed_mps\n")),
               ParseError);
  // A data row where the header should be: its fields are not column names.
  EXPECT_THROW(WheelCsv::Read(test::WriteTmpFile("wheel_data.csv", "0.0,1,2\n")), ParseError);
}

TEST(WheelCsv, RoundTrip) {
  const std::vector<WheelSample> in = {{0.0, 0, 0}, {0.02, 100000000000LL, -7}};
  const auto path = test::TmpPath("wheel_rt.csv");
  ASSERT_TRUE(WheelCsv::Write(path, in));
  const auto out = WheelCsv::Read(path);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].left_ticks, 100000000000LL);
  EXPECT_EQ(out[1].right_ticks, -7);
}

}  // namespace
}  // namespace dualheading::io

namespace dualheading::io {
namespace {

TEST(WheelCsv, AbsurdTicksAndTimesAreSkippedWithAWarning) {
  const auto path = test::WriteTmpFile("wheel_absurd.csv",
                                       "time_s,left_ticks,right_ticks\n"
                                       "0.0,0,0\n"
                                       "0.1,9007199254740993,5\n"
                                       "9e99,1,1\n"
                                       "0.2,20,21\n");
  WarningLog w;
  const auto s = WheelCsv::Read(path, &w);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1].left_ticks, 20);
  ASSERT_EQ(w.count(), 2u);
  EXPECT_EQ(w.messages()[0].rfind(path + ":3: tick count beyond", 0), 0u) << w.messages()[0];
  EXPECT_EQ(w.messages()[1].rfind(path + ":4: absurd time", 0), 0u) << w.messages()[1];
}

}  // namespace
}  // namespace dualheading::io
