// Plot: a small 2-D chart writer for the CLI's figures (heading time series,
// errors against truth, the azimuth/elevation solution space, Allan curves).
// A Figure holds one or more Axes stacked top to bottom; each Axes draws line,
// scatter, filled band, heat-map and marker series with ticks, labels and a
// legend. Saved as PNG or SVG by the file extension, sized in pixels; cairo
// renders it and stays out of this header.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dualheading/io/output/output_file.h"

namespace dualheading::io {

// Colour with components in [0, 1].
struct Rgb {
  double r = 0.0, g = 0.0, b = 0.0;
  bool operator==(const Rgb&) const = default;
};

// Colours used by the figures; the fix status colours are shared by every
// heading plot and the tests that look for them in the pixels.
namespace plot_colors {
inline constexpr Rgb kBlack{0.0, 0.0, 0.0};
inline constexpr Rgb kGray{0.5, 0.5, 0.5};
inline constexpr Rgb kBlue{0.12, 0.47, 0.71};
inline constexpr Rgb kRed{0.84, 0.15, 0.16};
inline constexpr Rgb kPurple{0.58, 0.40, 0.74};
inline constexpr Rgb kFixed{0.0, 0.65, 0.0};  // fix status fixed: green
inline constexpr Rgb kFloat{1.0, 0.55, 0.0};  // fix status float: orange
}  // namespace plot_colors

enum class ColorMap { kViridis, kGray };
// Colour of `t` in [0, 1] (clamped) on the map.
Rgb MapColor(ColorMap map, double t);

// y (or x) values that are NaN break a line or band into pieces (data gaps)
// and are not drawn by a scatter series.
struct LineSeries {
  std::vector<double> x, y;
  Rgb color = plot_colors::kBlue;
  double width_px = 1.5;
  bool dashed = false;
  std::string label;  // empty: not in the legend
};

struct ScatterSeries {
  std::vector<double> x, y;
  Rgb color = plot_colors::kBlue;
  // Per-point colours; when non-empty it must have x.size() entries and
  // overrides `color` (the legend still shows `color`).
  std::vector<Rgb> colors;
  double radius_px = 2.5;
  std::string label;
};

// The region between lower(x) and upper(x), e.g. a +-2 sigma band.
struct BandSeries {
  std::vector<double> x, lower, upper;
  Rgb color = plot_colors::kBlue;
  double alpha = 0.25;
  std::string label;
};

// A regular grid of values drawn as a heat map over [x_min, x_max] x
// [y_min, y_max]; values[iy * nx + ix], iy = 0 at y_min. NaN cells are left
// blank. With log_scale the colour follows log10 of the (positive) values.
struct ImageSeries {
  int nx = 0, ny = 0;
  double x_min = 0.0, x_max = 1.0, y_min = 0.0, y_max = 1.0;
  std::vector<double> values;
  ColorMap color_map = ColorMap::kViridis;
  bool log_scale = false;
  std::string colorbar_label;  // empty: no colour bar
};

enum class MarkerShape { kCircle, kCross, kStar };
struct MarkerSeries {
  std::vector<double> x, y;
  Rgb color = plot_colors::kRed;
  MarkerShape shape = MarkerShape::kCircle;
  double size_px = 6.0;
  std::string label;
};

// Pixel rectangle of an axes' plotting area (origin top left).
struct PixelRect {
  double left = 0.0, top = 0.0, width = 0.0, height = 0.0;
};

class Axes {
 public:
  void SetTitle(std::string title) { title_ = std::move(title); }
  void SetXLabel(std::string label) { x_label_ = std::move(label); }
  void SetYLabel(std::string label) { y_label_ = std::move(label); }
  // Fixed limits; without them the limits cover every series (5 % margin for
  // lines/scatter/bands, none for images).
  void SetXLimits(double min, double max);
  void SetYLimits(double min, double max);
  // Logarithmic axes (decade ticks); non-positive values are not drawn.
  void SetLogX(bool on) { log_x_ = on; }
  void SetLogY(bool on) { log_y_ = on; }
  // Tick spacing in data units (0: automatic 1-2-5 steps). Ignored on log axes.
  void SetXTickStep(double step) { x_tick_step_ = step; }
  void SetYTickStep(double step) { y_tick_step_ = step; }
  void SetLegend(bool on) { legend_ = on; }

  LineSeries& AddLine(LineSeries s);
  ScatterSeries& AddScatter(ScatterSeries s);
  BandSeries& AddBand(BandSeries s);
  ImageSeries& AddImage(ImageSeries s);
  MarkerSeries& AddMarkers(MarkerSeries s);

  // The limits used when drawing (after auto-scaling).
  void Limits(double* x_min, double* x_max, double* y_min, double* y_max) const;

 private:
  friend class Figure;
  friend struct AxesPainter;  // plot.cpp: Figure::Save's drawing steps
  struct Entry {
    enum Kind { kLine, kScatter, kBand, kImage, kMarker } kind;
    std::size_t index;
  };
  std::string title_, x_label_, y_label_;
  bool has_x_limits_ = false, has_y_limits_ = false;
  double x_lim_[2] = {0, 1}, y_lim_[2] = {0, 1};
  bool log_x_ = false, log_y_ = false, legend_ = true;
  double x_tick_step_ = 0.0, y_tick_step_ = 0.0;
  std::vector<LineSeries> lines_;
  std::vector<ScatterSeries> scatters_;
  std::vector<BandSeries> bands_;
  std::vector<ImageSeries> images_;
  std::vector<MarkerSeries> markers_;
  std::vector<Entry> order_;  // drawing order = order added
};

class Figure {
 public:
  struct Options {
    int width_px = 1000;
    int height_px = 600;
    std::string title;  // above the first axes; empty: none
    double font_size_px = 13.0;
    bool IsValid(std::string* error) const;  // sizes 64..16384, font > 0
  };

  explicit Figure(const Options& options);

  // A new axes below the existing ones; all share the figure's height evenly.
  // The reference stays valid until the next AddAxes.
  Axes& AddAxes();
  Axes& axes(std::size_t i) { return axes_.at(i); }
  std::size_t num_axes() const { return axes_.size(); }

  // Writes the figure; the format follows the extension (.png or .svg, any
  // case). Returns false with a message on an unknown extension, invalid
  // options, no axes, inconsistent series sizes or a failed write.
  // Written as PATH.partial and renamed when complete (io::OutputFile).
  bool Save(const std::string& path, std::string* error) const;
  // The same into `out` (format from out->path()); the caller commits it.
  bool Save(OutputFile* out, std::string* error) const;

  // Where the plotting area of axes `i` lies, and the pixel of a data point
  // in it, as Save draws them (layout does not depend on the text).
  PixelRect PlotArea(std::size_t i) const;
  void DataToPixel(std::size_t i, double x, double y, double* px, double* py) const;

  const Options& options() const { return options_; }

 private:
  Options options_;
  std::vector<Axes> axes_;
};

// An 8-bit RGBA raster read back from a PNG (for checks of written figures).
struct RasterImage {
  int width = 0, height = 0;
  std::vector<std::uint32_t> argb;  // row major, 0xAARRGGBB, not premultiplied
  // Pixel colour at (x, y); black when outside.
  Rgb At(int x, int y) const;
};
bool ReadPng(const std::string& path, RasterImage* image, std::string* error);

}  // namespace dualheading::io
