// TruthCsv: the simulator's truth file read back, with optional bounds.
#include "dualheading/io/csv/truth_csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "test_paths.h"

namespace dualheading::io {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = test::TmpPath(name);
  std::ofstream(path) << text;
  return path;
}

TEST(TruthCsvTest, ReadsRowsAndMissingBoundsAsNan) {
  const std::string path =
      Write("truth_ok.csv", std::string(TruthCsv::kHeader) +
                                "\n2320,100.000,45.5,1.25,0.7,0.7,0.02,12,0.05,0.1\n"
                                "2320,102.000,46.0,1.0,0.69,0.71,0.02,3,nan,nan\n"
                                "2320,101.000,45.7,1.1,0.7,0.7,0.02,12,0.06,0.11\n");
  WarningLog w;
  const auto r = TruthCsv::Read(path, &w);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(w.count(), 0u);
  EXPECT_DOUBLE_EQ(r[0].tow_s, 100.0);
  EXPECT_DOUBLE_EQ(r[1].tow_s, 101.0);  // re-sorted
  EXPECT_DOUBLE_EQ(r[0].time_s, 2320 * 604800.0 + 100.0);
  EXPECT_DOUBLE_EQ(r[0].heading_deg, 45.5);
  EXPECT_DOUBLE_EQ(r[0].pitch_deg, 1.25);
  EXPECT_DOUBLE_EQ(r[0].crb_heading_deg, 0.05);
  EXPECT_EQ(r[0].num_sats, 12);
  EXPECT_TRUE(std::isnan(r[2].crb_heading_deg));
  EXPECT_TRUE(std::isnan(r[2].crb_pitch_deg));
}

TEST(TruthCsvTest, BadRowsAreSkippedWithWarnings) {
  const std::string path = Write("truth_bad.csv", std::string(TruthCsv::kHeader) +
                                                      "\n2320,100,nan,1,0,1,0,12,0.05,0.1\n"
                                                      "2320,101,10,1,0,1,0,12\n"
                                                      "2320,102,10,1,0,1,0,12,x,0.1\n");
  WarningLog w;
  const auto r = TruthCsv::Read(path, &w);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_DOUBLE_EQ(r[0].tow_s, 102.0);
  EXPECT_TRUE(std::isnan(r[0].crb_heading_deg));
  EXPECT_EQ(w.count(), 3u);
}

TEST(TruthCsvTest, MissingColumnOrFileThrows) {
  const std::string path = Write("truth_cols.csv", "gps_week,tow_s,heading_deg\n2320,1,2\n");
  EXPECT_THROW(TruthCsv::Read(path), ParseError);
  EXPECT_THROW(TruthCsv::Read(test::TmpPath("no_such_truth.csv")), ParseError);
}

}  // namespace
}  // namespace dualheading::io
