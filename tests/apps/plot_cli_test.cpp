// `dualheading plot` end to end on the bundled Septentrio static log: solve,
// then draw the heading plot, the error plot and epoch 0's solution space.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "apps/popen_cli.h"
#include "io/heading_csv.h"
#include "io/plot.h"
#include "test_paths.h"

namespace dualheading {
namespace {

const std::string kDir = "real/septentrio_static_1m/";

std::string LogArgs() {
  return "--base " + test::DataPath(kDir + "base.obs") + " --rover " +
         test::DataPath(kDir + "rover.obs") + " --nav " + test::DataPath(kDir + "base.nav") +
         " --baseline-length 0.9902";
}

// Pixels within 3/255 of `c`.
int CountColor(const io::RasterImage& im, const io::Rgb& c) {
  int n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const io::Rgb p = im.At(x, y);
      n += std::max({std::fabs(p.r - c.r), std::fabs(p.g - c.g), std::fabs(p.b - c.b)}) <=
           3.0 / 255;
    }
  return n;
}

class PlotCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    solve_csv_ = new std::string(test::TmpPath("plot_cli_solve.csv"));
    solve_rc_ = test::RunCli("solve " + LogArgs() + " --quiet --output " + *solve_csv_).exit_code;
  }
  static void TearDownTestSuite() { delete solve_csv_; }
  void SetUp() override { ASSERT_EQ(solve_rc_, 0); }

  static std::string* solve_csv_;
  static int solve_rc_;
};
std::string* PlotCliTest::solve_csv_ = nullptr;
int PlotCliTest::solve_rc_ = -1;

TEST_F(PlotCliTest, HeadingPlotHasRequestedSizeAndFixedColour) {
  const std::string png = test::TmpPath("plot_cli_heading.png");
  std::remove(png.c_str());
  const auto run = test::RunCli("plot heading --input " + *solve_csv_ + " --output " + png +
                                " --width-px 800 --height-px 500");
  ASSERT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("wrote"), std::string::npos);
  io::RasterImage im;
  std::string error;
  ASSERT_TRUE(io::ReadPng(png, &im, &error)) << error;
  EXPECT_EQ(im.width, 800);
  EXPECT_EQ(im.height, 500);
  // Every epoch of this log is fixed: many green points (two panels of ~300
  // points each), nothing in the float colour outside the legend sample.
  const auto records = io::HeadingCsv::Read(*solve_csv_);
  long fixed = 0;
  for (const auto& r : records) fixed += r.status == io::HeadingStatus::kFixed;
  ASSERT_GT(fixed, 250);
  EXPECT_GT(CountColor(im, io::plot_colors::kFixed), 300);
  EXPECT_LT(CountColor(im, io::plot_colors::kFloat), 60);
}

TEST_F(PlotCliTest, HeadingPlotAsSvg) {
  const std::string svg = test::TmpPath("plot_cli_heading.svg");
  ASSERT_EQ(test::RunCli("plot heading --input " + *solve_csv_ + " --output " + svg).exit_code, 0);
  std::ifstream in(svg);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("<svg"), std::string::npos);
  EXPECT_NE(ss.str().find("<path"), std::string::npos);
}

TEST_F(PlotCliTest, ErrorPlotAgainstConstantTruth) {
  const std::string png = test::TmpPath("plot_cli_error.png");
  const auto run = test::RunCli("plot error --input " + *solve_csv_ +
                                " --truth-heading-deg 193.05 --output " + png);
  ASSERT_EQ(run.exit_code, 0);
  // The static log's fixed headings scatter by a few tenths of a degree.
  double rms = -1;
  const auto pos = run.out.find("rms ");
  ASSERT_NE(pos, std::string::npos) << run.out;
  rms = std::stod(run.out.substr(pos + 4));
  EXPECT_GT(rms, 0.0);
  EXPECT_LT(rms, 0.5);
  io::RasterImage im;
  std::string error;
  ASSERT_TRUE(io::ReadPng(png, &im, &error)) << error;
  EXPECT_EQ(im.width, 1000);
  EXPECT_EQ(im.height, 600);
  EXPECT_GT(CountColor(im, io::plot_colors::kFixed), 150);
}

TEST_F(PlotCliTest, SolutionSpaceOfEpochZero) {
  const std::string png = test::TmpPath("plot_cli_space.png");
  const auto run = test::RunCli("plot solution-space " + LogArgs() +
                                " --epoch-index 0 --grid-step-deg 1 --width-px 900"
                                " --height-px 500 --output " + png);
  ASSERT_EQ(run.exit_code, 0) << run.out;
  EXPECT_NE(run.out.find("candidate 1"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("status fixed"), std::string::npos) << run.out;
  // Epoch 0 agrees with the solve run's first row.
  const auto records = io::HeadingCsv::Read(*solve_csv_);
  ASSERT_FALSE(records.empty());
  const auto pos = run.out.find("status fixed  heading ");
  ASSERT_NE(pos, std::string::npos);
  EXPECT_NEAR(std::stod(run.out.substr(pos + 22)), records.front().heading_deg, 0.01);
  io::RasterImage im;
  std::string error;
  ASSERT_TRUE(io::ReadPng(png, &im, &error)) << error;
  EXPECT_EQ(im.width, 900);
  EXPECT_EQ(im.height, 500);
  // The winner is drawn in the fixed colour on top of the heat map.
  EXPECT_GT(CountColor(im, io::plot_colors::kFixed), 20);
  // The heat map spans viridis from dark to bright.
  EXPECT_GT(CountColor(im, io::MapColor(io::ColorMap::kViridis, 1.0)), 0);
}

TEST_F(PlotCliTest, BadInputsGiveUsageErrors) {
  EXPECT_EQ(test::RunCli("plot heading --input " + test::DataPath(kDir + "base.nav") +
                         " --output " + test::TmpPath("x.png"))
                .exit_code,
            2);
  EXPECT_EQ(test::RunCli("plot error --input " + *solve_csv_ + " --output " +
                         test::TmpPath("x.png"))
                .exit_code,
            2);  // neither --truth nor --truth-heading-deg
  EXPECT_EQ(test::RunCli("plot heading --input " + *solve_csv_ + " --output " +
                         test::TmpPath("x.bmp"))
                .exit_code,
            1);
  EXPECT_NE(test::RunCli("plot").exit_code, 0);
}

}  // namespace
}  // namespace dualheading
