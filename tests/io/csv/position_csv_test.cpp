// PositionCsv: the simulator's trajectory.csv layout (week/tow, ENU, extra
// columns), time_s with ECEF, bad rows skipped, header errors fatal.
#include "dualheading/io/csv/position_csv.h"

#include <gtest/gtest.h>

#include "dualheading/io/constants.h"
#include "test_paths.h"

namespace dualheading::io {
namespace {

TEST(PositionCsv, ReadsTrajectoryCsvLayout) {
  const auto path =
      test::WriteTmpFile("traj.csv",
                         "gps_week,tow_s,east_m,north_m,up_m,speed_mps,heading_deg\n"
                         "2320,117000.000,0.0,0.0,0.0,0.0,80.0\n"
                         "2320,117002.000,2.0,0.5,0.1,5.0,80.0\n"
                         "2320,117001.000,1.0,0.2,0.0,5.0,80.0\n"  // out of order
                         "2320,117003.000,nan,0.5,0.1,5.0,80.0\n"  // line 5
                         "2320,117004.000,4.0,0.9\n"               // line 6: short
                         "2320,117005.000,5.0,1.0,0.1,x,80.0\n");  // extra columns unparsed
  WarningLog w;
  PositionCsv::Frame frame = PositionCsv::Frame::kEcef;
  const auto r = PositionCsv::Read(path, &w, &frame);
  EXPECT_EQ(frame, PositionCsv::Frame::kEnu);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r[1].gps_week, 2320);
  EXPECT_DOUBLE_EQ(r[1].tow_s, 117001.0);
  EXPECT_DOUBLE_EQ(r[1].time_s, 2320 * kSecondsPerWeek + 117001.0);
  EXPECT_DOUBLE_EQ(r[2].pos_m.y(), 0.5);
  EXPECT_DOUBLE_EQ(r[3].pos_m.x(), 5.0);
  EXPECT_EQ(w.count(), 2u);
  EXPECT_NE(w.messages()[0].find("traj.csv:5:"), std::string::npos) << w.messages()[0];
}

TEST(PositionCsv, TimeSecondsAndEcefRoundTrip) {
  std::vector<PositionRecord> in(3);
  for (int k = 0; k < 3; ++k) {
    in[k].time_s = 1000.5 + k;
    in[k].pos_m = Eigen::Vector3d(-3950000.0 + k, 3350000.0, 3700000.0 - 2 * k);
  }
  const std::string path = test::TmpPath("ecef.csv");
  ASSERT_TRUE(PositionCsv::Write(path, in, PositionCsv::Frame::kEcef));
  PositionCsv::Frame frame = PositionCsv::Frame::kEnu;
  const auto r = PositionCsv::Read(path, nullptr, &frame);
  EXPECT_EQ(frame, PositionCsv::Frame::kEcef);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[2].gps_week, -1);
  EXPECT_DOUBLE_EQ(r[2].time_s, 1002.5);
  EXPECT_DOUBLE_EQ(r[2].tow_s, 1002.5);
  EXPECT_NEAR((r[2].pos_m - in[2].pos_m).norm(), 0.0, 1e-4);
}

TEST(PositionCsv, HeaderErrorsAreFatal) {
  EXPECT_THROW(PositionCsv::Read(test::TmpPath("no_such_positions.csv")), ParseError);
  // truth.csv has no positions.
  EXPECT_THROW(
      PositionCsv::Read(test::WriteTmpFile("p1.csv", "gps_week,tow_s,heading_deg\n1,2,3\n")),
      ParseError);
  EXPECT_THROW(PositionCsv::Read(test::WriteTmpFile("p2.csv", "time_s,east_m,north_m\n1,2,3\n")),
               ParseError);
  EXPECT_THROW(PositionCsv::Read(test::WriteTmpFile("p3.csv", "east_m,north_m,up_m\n1,2,3\n")),
               ParseError);
  EXPECT_THROW(PositionCsv::Read(test::WriteTmpFile(
                   "p4.csv", "time_s,east_m,north_m,up_m,x_ecef_m\n1,2,3,4,5\n")),
               ParseError);
  try {
    PositionCsv::Read(test::WriteTmpFile("p5.csv", "# comment\ntime_s,east_m,up_m,north\n"));
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("north_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dualheading::io
