// Figure rendering: PNG read back pixel by pixel, SVG text, and the errors
// Save reports.
#include "dualheading/io/plot/plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "test_paths.h"

namespace dualheading::io {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ColorDistance(const Rgb& a, const Rgb& b) {
  return std::max({std::fabs(a.r - b.r), std::fabs(a.g - b.g), std::fabs(a.b - b.b)});
}

// True when a pixel within `radius` of (px, py) has colour `c` (within 3/255).
bool ColorNear(const RasterImage& im, double px, double py, const Rgb& c, int radius) {
  const int x0 = static_cast<int>(std::lround(px)), y0 = static_cast<int>(std::lround(py));
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx)
      if (ColorDistance(im.At(x0 + dx, y0 + dy), c) <= 3.0 / 255) return true;
  return false;
}

// Number of pixels in column x with colour c.
int CountInColumn(const RasterImage& im, int x, const Rgb& c) {
  int n = 0;
  for (int y = 0; y < im.height; ++y) n += ColorDistance(im.At(x, y), c) <= 3.0 / 255;
  return n;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Figure LineFigure(int w, int h) {
  Figure::Options o;
  o.width_px = w;
  o.height_px = h;
  o.title = "test";
  Figure fig(o);
  auto& ax = fig.AddAxes();
  ax.SetXLimits(0, 10);
  ax.SetYLimits(-1, 1);
  LineSeries s;
  for (int i = 0; i <= 100; ++i) {
    s.x.push_back(i * 0.05);  // data only on x in [0, 5]
    s.y.push_back(0.5);
  }
  s.color = plot_colors::kRed;
  s.width_px = 3;
  s.label = "flat";
  ax.AddLine(s);
  return fig;
}

TEST(PlotTest, PngHasRequestedSizeAndLineWhereDataIs) {
  const Figure fig = LineFigure(640, 400);
  const std::string path = test::TmpPath("plot_line.png");
  std::string error;
  ASSERT_TRUE(fig.Save(path, &error)) << error;
  RasterImage im;
  ASSERT_TRUE(ReadPng(path, &im, &error)) << error;
  EXPECT_EQ(im.width, 640);
  EXPECT_EQ(im.height, 400);
  double px, py;
  fig.DataToPixel(0, 2.5, 0.5, &px, &py);
  EXPECT_TRUE(ColorNear(im, px, py, plot_colors::kRed, 1));
  // The column through x = 2.5 holds the line (3 px wide) and little else red.
  const int n = CountInColumn(im, static_cast<int>(std::lround(px)), plot_colors::kRed);
  EXPECT_GE(n, 2);
  EXPECT_LE(n, 5);
  // No data at x = 7.5 (the legend sits top right, above y = 0.5's row).
  fig.DataToPixel(0, 7.5, 0.5, &px, &py);
  EXPECT_FALSE(ColorNear(im, px, py, plot_colors::kRed, 3));
  // Plot-area layout: the line's row is a quarter of the height from the top.
  const PixelRect r = fig.PlotArea(0);
  EXPECT_NEAR(py, r.top + 0.25 * r.height, 1e-9);
}

TEST(PlotTest, NanBreaksTheLine) {
  Figure fig(Figure::Options{});
  auto& ax = fig.AddAxes();
  LineSeries s;
  s.x = {0, 1, 2, 3, 4};
  s.y = {1, 1, kNaN, 1, 1};
  s.color = plot_colors::kRed;
  s.width_px = 3;
  ax.AddLine(s);
  const std::string path = test::TmpPath("plot_gap.png");
  std::string error;
  ASSERT_TRUE(fig.Save(path, &error)) << error;
  RasterImage im;
  ASSERT_TRUE(ReadPng(path, &im, &error)) << error;
  double px, py;
  fig.DataToPixel(0, 0.5, 1, &px, &py);
  EXPECT_TRUE(ColorNear(im, px, py, plot_colors::kRed, 1));
  fig.DataToPixel(0, 2.0, 1, &px, &py);
  EXPECT_FALSE(ColorNear(im, px, py, plot_colors::kRed, 2));
  fig.DataToPixel(0, 3.5, 1, &px, &py);
  EXPECT_TRUE(ColorNear(im, px, py, plot_colors::kRed, 1));
}

TEST(PlotTest, ScatterPointsHaveTheirOwnColours) {
  Figure fig(Figure::Options{});
  auto& ax = fig.AddAxes();
  ax.SetLegend(false);
  ScatterSeries s;
  s.x = {1, 2, 3};
  s.y = {1, 2, kNaN};
  s.colors = {plot_colors::kFixed, plot_colors::kFloat, plot_colors::kRed};
  s.radius_px = 4;
  ax.AddScatter(s);
  ax.SetXLimits(0, 4);
  ax.SetYLimits(0, 3);
  const std::string path = test::TmpPath("plot_scatter.png");
  std::string error;
  ASSERT_TRUE(fig.Save(path, &error)) << error;
  RasterImage im;
  ASSERT_TRUE(ReadPng(path, &im, &error)) << error;
  double px, py;
  fig.DataToPixel(0, 1, 1, &px, &py);
  EXPECT_TRUE(ColorNear(im, px, py, plot_colors::kFixed, 0));
  fig.DataToPixel(0, 2, 2, &px, &py);
  EXPECT_TRUE(ColorNear(im, px, py, plot_colors::kFloat, 0));
  // The NaN point is not drawn anywhere.
  int red = 0;
  for (int x = 0; x < im.width; ++x) red += CountInColumn(im, x, plot_colors::kRed);
  EXPECT_EQ(red, 0);
}

TEST(PlotTest, BandIsFilledBetweenItsEdgesOnly) {
  Figure fig(Figure::Options{});
  auto& ax = fig.AddAxes();
  BandSeries b;
  b.x = {0, 10};
  b.lower = {-1, -1};
  b.upper = {1, 1};
  b.color = plot_colors::kBlue;
  b.alpha = 0.5;
  ax.AddBand(b);
  ax.SetXLimits(0, 10);
  ax.SetYLimits(-4, 4);
  const std::string path = test::TmpPath("plot_band.png");
  std::string error;
  ASSERT_TRUE(fig.Save(path, &error)) << error;
  RasterImage im;
  ASSERT_TRUE(ReadPng(path, &im, &error)) << error;
  double px, py;
  fig.DataToPixel(0, 5.3, 0.3, &px, &py);
  const Rgb inside = im.At(static_cast<int>(px), static_cast<int>(py));
  // Half blue over white.
  EXPECT_NEAR(inside.r, 0.5 * plot_colors::kBlue.r + 0.5, 0.02);
  EXPECT_NEAR(inside.b, 0.5 * plot_colors::kBlue.b + 0.5, 0.02);
  fig.DataToPixel(0, 5.3, 2.7, &px, &py);
  EXPECT_EQ(im.At(static_cast<int>(px), static_cast<int>(py)), (Rgb{1, 1, 1}));
}

TEST(PlotTest, HeatMapFollowsTheColourMapAndLeavesNanBlank) {
  Figure::Options o;
  o.width_px = 500;
  o.height_px = 300;
  Figure fig(o);
  auto& ax = fig.AddAxes();
  ImageSeries s;
  s.nx = 4;
  s.ny = 2;
  s.x_min = 0;
  s.x_max = 4;
  s.y_min = 0;
  s.y_max = 2;
  s.values = {1, 2, 3, 4,  // y in [0, 1]
              1, 2, 3, kNaN};
  s.colorbar_label = "value";
  ax.AddImage(s);
  const std::string path = test::TmpPath("plot_image.png");
  std::string error;
  ASSERT_TRUE(fig.Save(path, &error)) << error;
  RasterImage im;
  ASSERT_TRUE(ReadPng(path, &im, &error)) << error;
  double px, py;
  fig.DataToPixel(0, 0.5, 0.5, &px, &py);
  EXPECT_LE(ColorDistance(im.At(int(px), int(py)), MapColor(ColorMap::kViridis, 0.0)), 2.0 / 255);
  fig.DataToPixel(0, 3.5, 0.5, &px, &py);
  EXPECT_LE(ColorDistance(im.At(int(px), int(py)), MapColor(ColorMap::kViridis, 1.0)), 2.0 / 255);
  fig.DataToPixel(0, 1.5, 1.5, &px, &py);
  EXPECT_LE(ColorDistance(im.At(int(px), int(py)), MapColor(ColorMap::kViridis, 1.0 / 3)),
            2.0 / 255);
  fig.DataToPixel(0, 3.5, 1.5, &px, &py);
  EXPECT_EQ(im.At(int(px), int(py)), (Rgb{1, 1, 1}));
  // The colour bar leaves room on the right.
  EXPECT_LT(fig.PlotArea(0).left + fig.PlotArea(0).width, 500 - 60);
}

TEST(PlotTest, LogAxesSpaceDecadesEvenly) {
  Figure fig(Figure::Options{});
  auto& ax = fig.AddAxes();
  ax.SetLogX(true);
  ax.SetLogY(true);
  LineSeries s;
  s.x = {0.01, 0.1, 1, 10, 100};
  s.y = {1, 0.1, 0.01, 0.1, 1};
  ax.AddLine(s);
  double x1, x2, x3, y1, y2, y3;
  fig.DataToPixel(0, 0.01, 1, &x1, &y1);
  fig.DataToPixel(0, 0.1, 0.1, &x2, &y2);
  fig.DataToPixel(0, 1, 0.01, &x3, &y3);
  EXPECT_NEAR(x2 - x1, x3 - x2, 1e-9);
  EXPECT_NEAR(y2 - y1, y3 - y2, 1e-9);
  EXPECT_GT(y3, y1);  // smaller values lower in the image
  const std::string path = test::TmpPath("plot_log.png");
  std::string error;
  EXPECT_TRUE(fig.Save(path, &error)) << error;
}

TEST(PlotTest, SvgIsXmlWithPaths) {
  Figure fig = LineFigure(640, 400);
  ScatterSeries s;
  s.x = {1};
  s.y = {0};
  fig.axes(0).AddScatter(s);
  const std::string path = test::TmpPath("plot_line.SVG");
  std::string error;
  ASSERT_TRUE(fig.Save(path, &error)) << error;
  const std::string text = ReadText(path);
  EXPECT_EQ(text.rfind("<?xml", 0), 0u);
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("width=\"640\""), std::string::npos);
  EXPECT_NE(text.find("height=\"400\""), std::string::npos);
  EXPECT_NE(text.find("<path"), std::string::npos);
  EXPECT_NE(text.find("</svg>"), std::string::npos);
  // The red line's colour is in the drawing.
  EXPECT_NE(text.find("stroke:rgb(84%,15%,16%)"), std::string::npos);
}

TEST(PlotTest, SaveReportsWhatIsWrong) {
  std::string error;
  Figure empty(Figure::Options{});
  EXPECT_FALSE(empty.Save(test::TmpPath("plot_empty.png"), &error));
  EXPECT_NE(error.find("no axes"), std::string::npos);

  Figure fig = LineFigure(300, 200);
  EXPECT_FALSE(fig.Save(test::TmpPath("plot.jpg"), &error));
  EXPECT_NE(error.find("jpg"), std::string::npos);
  EXPECT_FALSE(fig.Save(test::TmpPath("no_such_dir/plot.png"), &error));
  EXPECT_NE(error.find("cannot write"), std::string::npos);

  LineSeries bad;
  bad.x = {1, 2};
  bad.y = {1};
  fig.axes(0).AddLine(bad);
  EXPECT_FALSE(fig.Save(test::TmpPath("plot_bad.png"), &error));
  EXPECT_NE(error.find("sizes differ"), std::string::npos);

  Figure::Options tiny;
  tiny.width_px = 10;
  Figure small(tiny);
  small.AddAxes();
  EXPECT_FALSE(small.Save(test::TmpPath("plot_tiny.png"), &error));

  Figure log(Figure::Options{});
  log.AddAxes().SetLogY(true);
  log.axes(0).SetYLimits(-1, 1);
  EXPECT_FALSE(log.Save(test::TmpPath("plot_log_bad.png"), &error));
  EXPECT_NE(error.find("positive"), std::string::npos);

  RasterImage im;
  EXPECT_FALSE(ReadPng(test::TmpPath("no_such.png"), &im, &error));
}

TEST(PlotTest, ColourMapEnds) {
  EXPECT_EQ(MapColor(ColorMap::kGray, -1.0), (Rgb{0, 0, 0}));
  EXPECT_EQ(MapColor(ColorMap::kGray, 2.0), (Rgb{1, 1, 1}));
  const Rgb lo = MapColor(ColorMap::kViridis, 0.0), hi = MapColor(ColorMap::kViridis, 1.0);
  EXPECT_LT(lo.g, 0.05);  // dark purple
  EXPECT_GT(hi.r, 0.95);  // yellow
  EXPECT_GT(hi.g, 0.85);
  double prev = -1;
  for (int k = 0; k <= 20; ++k) {  // viridis brightens monotonically
    const Rgb c = MapColor(ColorMap::kViridis, k / 20.0);
    const double luma = 0.3 * c.r + 0.59 * c.g + 0.11 * c.b;
    EXPECT_GT(luma, prev);
    prev = luma;
  }
}

}  // namespace
}  // namespace dualheading::io
