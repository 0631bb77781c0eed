// Figure and Axes rendering with cairo (PNG image surface or SVG surface).
#include "dualheading/io/plot/plot.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>

namespace dualheading::io {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPiLocal = 3.14159265358979323846;
constexpr const char* kFontFace = "DejaVu Sans";

// Viridis at 9 stops (matplotlib's table, every 32nd entry); linear in between.
constexpr std::array<Rgb, 9> kViridis = {{{0.267, 0.005, 0.329},
                                          {0.278, 0.175, 0.483},
                                          {0.230, 0.322, 0.546},
                                          {0.172, 0.449, 0.558},
                                          {0.128, 0.567, 0.551},
                                          {0.135, 0.659, 0.518},
                                          {0.360, 0.785, 0.388},
                                          {0.668, 0.862, 0.196},
                                          {0.993, 0.906, 0.144}}};

bool Finite(double v) { return std::isfinite(v); }

// A coordinate as placed on the axis (log10 on log axes; NaN if not drawable).
double AxisValue(double v, bool log) {
  if (!Finite(v)) return kNaN;
  if (!log) return v;
  return v > 0 ? std::log10(v) : kNaN;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!Finite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool Valid() const { return lo <= hi; }
};

// Plot area and axis transform of one axes.
struct Frame {
  PixelRect area;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // limits in axis values (log10 on log axes)
  bool log_x = false, log_y = false;
  double Px(double x) const {
    return area.left + (AxisValue(x, log_x) - x0) / (x1 - x0) * area.width;
  }
  double Py(double y) const {
    return area.top + area.height - (AxisValue(y, log_y) - y0) / (y1 - y0) * area.height;
  }
};

void SetColor(cairo_t* cr, const Rgb& c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

// Text anchored at (x, y): ax/ay = 0 left/top, 0.5 centre, 1 right/bottom;
// `angle_rad` rotates about the anchor (-pi/2 for a vertical y label).
void DrawText(cairo_t* cr, const std::string& text, double x, double y, double ax, double ay,
              double angle_rad = 0.0) {
  if (text.empty()) return;
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  cairo_font_extents_t fext;
  cairo_font_extents(cr, &fext);
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle_rad);
  const double h = fext.ascent + fext.descent;
  cairo_move_to(cr, -ax * ext.x_advance, -ay * h + fext.ascent);
  cairo_show_text(cr, text.c_str());
  cairo_restore(cr);
}

double TextWidth(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  return ext.x_advance;
}

// 1-2-5 step giving about `target` intervals over `span`.
double NiceStep(double span, double target) {
  const double raw = span / std::max(1.0, target);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw * (1 - 1e-9)) return m * p;
  return 10 * p;
}

std::string FormatTick(double v, double step) {
  int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  decimals = std::clamp(decimals, 0, 8);
  if (std::fabs(v) < step * 1e-6) v = 0.0;  // no "-0"
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

std::string FormatDecade(int k) {
  char b[32];
  if (k >= -3 && k <= 4)
    std::snprintf(b, sizeof b, "%g", std::pow(10.0, k));
  else
    std::snprintf(b, sizeof b, "1e%d", k);
  return b;
}

struct Tick {
  double value;  // axis value (log10 on log axes)
  std::string label;
  bool major;
};

std::vector<Tick> MakeTicks(double lo, double hi, bool log, double step, double target) {
  std::vector<Tick> ticks;
  if (log) {
    for (int k = static_cast<int>(std::floor(lo)); k <= static_cast<int>(std::ceil(hi)); ++k) {
      if (k >= lo - 1e-9 && k <= hi + 1e-9) ticks.push_back({double(k), FormatDecade(k), true});
      for (int m = 2; m <= 9; ++m) {
        const double v = k + std::log10(double(m));
        if (v > lo && v < hi) ticks.push_back({v, "", false});
      }
    }
    return ticks;
  }
  if (step <= 0) step = NiceStep(hi - lo, target);
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (int i = 0; i < 1000; ++i) {
    const double v = first + i * step;
    if (v > hi + step * 1e-9) break;
    ticks.push_back({v, FormatTick(v, step), true});
  }
  return ticks;
}

// Calls `segment(begin, end)` for every maximal run [begin, end) of indices
// where `ok(i)` holds.
template <typename Ok, typename Segment>
void ForRuns(std::size_t n, Ok ok, Segment segment) {
  std::size_t i = 0;
  while (i < n) {
    while (i < n && !ok(i)) ++i;
    const std::size_t begin = i;
    while (i < n && ok(i)) ++i;
    if (i > begin) segment(begin, i);
  }
}

void MarkerPath(cairo_t* cr, MarkerShape shape, double x, double y, double size) {
  const double r = size / 2;
  switch (shape) {
    case MarkerShape::kCircle:
      cairo_new_sub_path(cr);
      cairo_arc(cr, x, y, r, 0, 2 * kPiLocal);
      break;
    case MarkerShape::kCross:
      cairo_move_to(cr, x - r, y - r);
      cairo_line_to(cr, x + r, y + r);
      cairo_move_to(cr, x - r, y + r);
      cairo_line_to(cr, x + r, y - r);
      break;
    case MarkerShape::kStar:
      for (int k = 0; k < 10; ++k) {
        const double a = -kPiLocal / 2 + k * kPiLocal / 5;
        const double rr = k % 2 == 0 ? r * 1.3 : r * 0.55;
        if (k == 0)
          cairo_move_to(cr, x + rr * std::cos(a), y + rr * std::sin(a));
        else
          cairo_line_to(cr, x + rr * std::cos(a), y + rr * std::sin(a));
      }
      cairo_close_path(cr);
      break;
  }
}

void DrawMarker(cairo_t* cr, const MarkerSeries& m, double x, double y) {
  MarkerPath(cr, m.shape, x, y, m.size_px);
  if (m.shape == MarkerShape::kCross) {
    SetColor(cr, m.color);
    cairo_set_line_width(cr, 2.0);
    cairo_stroke(cr);
    return;
  }
  SetColor(cr, m.color);
  cairo_fill_preserve(cr);
  // Outline in the contrasting shade so light markers show on white too.
  const double luma = 0.3 * m.color.r + 0.59 * m.color.g + 0.11 * m.color.b;
  SetColor(cr, luma > 0.7 ? plot_colors::kBlack : Rgb{1, 1, 1});
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
}

// Value -> colour scale of an image (log10 when log_scale).
struct ImageScale {
  double lo = 0, hi = 1;
  bool valid = false;
};
ImageScale ScaleOf(const ImageSeries& im) {
  Range r;
  for (double v : im.values) r.Add(AxisValue(v, im.log_scale));
  ImageScale s;
  if (!r.Valid()) return s;
  s.lo = r.lo;
  s.hi = r.hi > r.lo ? r.hi : r.lo + 1.0;
  s.valid = true;
  return s;
}

void DrawImage(cairo_t* cr, const Frame& f, const ImageSeries& im) {
  const ImageScale s = ScaleOf(im);
  if (!s.valid) return;
  cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, im.nx, im.ny);
  if (cairo_surface_status(surf) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surf);
    return;
  }
  cairo_surface_flush(surf);
  unsigned char* data = cairo_image_surface_get_data(surf);
  const int stride = cairo_image_surface_get_stride(surf);
  for (int iy = 0; iy < im.ny; ++iy) {
    // Row 0 of the surface is the top, i.e. y_max.
    auto* row = reinterpret_cast<std::uint32_t*>(data + (im.ny - 1 - iy) * stride);
    for (int ix = 0; ix < im.nx; ++ix) {
      const double v = AxisValue(im.values[std::size_t(iy) * im.nx + ix], im.log_scale);
      if (!Finite(v)) {
        row[ix] = 0;  // transparent
        continue;
      }
      const Rgb c = MapColor(im.color_map, (v - s.lo) / (s.hi - s.lo));
      const auto b = [](double x) {
        return std::uint32_t(std::lround(std::clamp(x, 0.0, 1.0) * 255));
      };
      row[ix] = 0xFF000000u | b(c.r) << 16 | b(c.g) << 8 | b(c.b);
    }
  }
  cairo_surface_mark_dirty(surf);
  const double px0 = f.Px(im.x_min), px1 = f.Px(im.x_max);
  const double py0 = f.Py(im.y_max), py1 = f.Py(im.y_min);
  cairo_save(cr);
  cairo_translate(cr, px0, py0);
  cairo_scale(cr, (px1 - px0) / im.nx, (py1 - py0) / im.ny);
  cairo_set_source_surface(cr, surf, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_rectangle(cr, 0, 0, im.nx, im.ny);
  cairo_fill(cr);
  cairo_restore(cr);
  cairo_surface_destroy(surf);
}

void DrawColorbar(cairo_t* cr, const Frame& f, const ImageSeries& im, double font) {
  const ImageScale s = ScaleOf(im);
  if (!s.valid) return;
  const double left = f.area.left + f.area.width + 1.2 * font, width = 1.2 * font;
  const double top = f.area.top, height = f.area.height;
  const int steps = 128;
  for (int k = 0; k < steps; ++k) {
    SetColor(cr, MapColor(im.color_map, (k + 0.5) / steps));
    cairo_rectangle(cr, left, top + height * (1 - double(k + 1) / steps), width,
                    height / steps + 0.5);
    cairo_fill(cr);
  }
  SetColor(cr, plot_colors::kBlack);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, left, top, width, height);
  cairo_stroke(cr);
  for (const Tick& t : MakeTicks(s.lo, s.hi, im.log_scale, 0.0, height / (3 * font))) {
    const double y = top + height * (1 - (t.value - s.lo) / (s.hi - s.lo));
    cairo_move_to(cr, left + width, y);
    cairo_line_to(cr, left + width + (t.major ? 4 : 2), y);
    cairo_stroke(cr);
    DrawText(cr, t.label, left + width + 6, y, 0.0, 0.5);
  }
  DrawText(cr, im.colorbar_label, left + width + 4.6 * font, top + height / 2, 0.5, 1.0,
           kPiLocal / 2);
}

bool HasColorbar(const std::vector<ImageSeries>& images) {
  for (const auto& im : images)
    if (!im.colorbar_label.empty()) return true;
  return false;
}

// cairo's write callback: the bytes go through OutputFile's checked write.
cairo_status_t WriteToOutput(void* closure, const unsigned char* data, unsigned int length) {
  try {
    static_cast<OutputFile*>(closure)->Write(
        std::string_view(reinterpret_cast<const char*>(data), length));
    return CAIRO_STATUS_SUCCESS;
  } catch (const OutputError&) {
    return CAIRO_STATUS_WRITE_ERROR;
  }
}

std::string LowerExtension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

Rgb MapColor(ColorMap map, double t) {
  if (!Finite(t)) t = 0.0;
  t = std::clamp(t, 0.0, 1.0);
  if (map == ColorMap::kGray) return {t, t, t};
  const double u = t * (kViridis.size() - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(u), kViridis.size() - 2);
  const double w = u - double(i);
  const Rgb& a = kViridis[i];
  const Rgb& b = kViridis[i + 1];
  return {a.r + w * (b.r - a.r), a.g + w * (b.g - a.g), a.b + w * (b.b - a.b)};
}

void Axes::SetXLimits(double min, double max) {
  has_x_limits_ = true;
  x_lim_[0] = min;
  x_lim_[1] = max;
}
void Axes::SetYLimits(double min, double max) {
  has_y_limits_ = true;
  y_lim_[0] = min;
  y_lim_[1] = max;
}

LineSeries& Axes::AddLine(LineSeries s) {
  lines_.push_back(std::move(s));
  order_.push_back({Entry::kLine, lines_.size() - 1});
  return lines_.back();
}
ScatterSeries& Axes::AddScatter(ScatterSeries s) {
  scatters_.push_back(std::move(s));
  order_.push_back({Entry::kScatter, scatters_.size() - 1});
  return scatters_.back();
}
BandSeries& Axes::AddBand(BandSeries s) {
  bands_.push_back(std::move(s));
  order_.push_back({Entry::kBand, bands_.size() - 1});
  return bands_.back();
}
ImageSeries& Axes::AddImage(ImageSeries s) {
  images_.push_back(std::move(s));
  order_.push_back({Entry::kImage, images_.size() - 1});
  return images_.back();
}
MarkerSeries& Axes::AddMarkers(MarkerSeries s) {
  markers_.push_back(std::move(s));
  order_.push_back({Entry::kMarker, markers_.size() - 1});
  return markers_.back();
}

void Axes::Limits(double* x_min, double* x_max, double* y_min, double* y_max) const {
  Range rx, ry;  // in axis values
  const auto add = [&](const std::vector<double>& xs, const std::vector<double>& ys) {
    const std::size_t n = std::min(xs.size(), ys.size());
    for (std::size_t i = 0; i < n; ++i) {
      const double x = AxisValue(xs[i], log_x_), y = AxisValue(ys[i], log_y_);
      if (!Finite(x) || !Finite(y)) continue;
      rx.Add(x);
      ry.Add(y);
    }
  };
  for (const auto& s : lines_) add(s.x, s.y);
  for (const auto& s : scatters_) add(s.x, s.y);
  for (const auto& s : markers_) add(s.x, s.y);
  for (const auto& s : bands_) {
    add(s.x, s.lower);
    add(s.x, s.upper);
  }
  const double margin = images_.empty() ? 0.05 : 0.0;
  for (const auto& im : images_) {
    rx.Add(AxisValue(im.x_min, log_x_));
    rx.Add(AxisValue(im.x_max, log_x_));
    ry.Add(AxisValue(im.y_min, log_y_));
    ry.Add(AxisValue(im.y_max, log_y_));
  }
  const auto finish = [&](Range r, bool fixed, const double* lim, bool log, double* lo,
                          double* hi) {
    if (fixed) {
      *lo = lim[0];
      *hi = lim[1];
      return;
    }
    if (!r.Valid()) {
      r.lo = 0.0;
      r.hi = 1.0;
    }
    if (r.hi - r.lo <= 0) {
      const double pad = log ? 1.0 : std::max(1.0, std::fabs(r.lo) * 0.1);
      r.lo -= pad;
      r.hi += pad;
    } else {
      const double pad = margin * (r.hi - r.lo);
      r.lo -= pad;
      r.hi += pad;
    }
    *lo = log ? std::pow(10.0, r.lo) : r.lo;
    *hi = log ? std::pow(10.0, r.hi) : r.hi;
  };
  finish(rx, has_x_limits_, x_lim_, log_x_, x_min, x_max);
  finish(ry, has_y_limits_, y_lim_, log_y_, y_min, y_max);
}

bool Figure::Options::IsValid(std::string* error) const {
  const auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (width_px < 64 || width_px > 16384 || height_px < 64 || height_px > 16384)
    return fail("figure width and height must be 64..16384 pixels");
  if (!(font_size_px > 0)) return fail("font size must be positive");
  return true;
}

Figure::Figure(const Options& options) : options_(options) {}

Axes& Figure::AddAxes() {
  axes_.emplace_back();
  return axes_.back();
}

PixelRect Figure::PlotArea(std::size_t i) const {
  const double f = options_.font_size_px;
  const double title_h = options_.title.empty() ? 0.0 : 2.2 * f;
  const double slot_h = (options_.height_px - title_h) / std::max<std::size_t>(1, axes_.size());
  const Axes& a = axes_.at(i);
  const double top = title_h + slot_h * double(i) + (a.title_.empty() ? 0.8 * f : 2.0 * f);
  const double bottom = title_h + slot_h * double(i + 1) - 3.4 * f;
  const double left = 6.5 * f;
  const double right = options_.width_px - (HasColorbar(a.images_) ? 8.0 * f : 1.5 * f);
  PixelRect r;
  r.left = left;
  r.top = top;
  r.width = std::max(1.0, right - left);
  r.height = std::max(1.0, bottom - top);
  return r;
}

namespace {

bool CheckSeries(const std::vector<LineSeries>& lines, const std::vector<ScatterSeries>& scatters,
                 const std::vector<BandSeries>& bands, const std::vector<ImageSeries>& images,
                 const std::vector<MarkerSeries>& markers, std::string* error) {
  const auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  for (const auto& s : lines)
    if (s.x.size() != s.y.size()) return fail("line series: x and y sizes differ");
  for (const auto& s : scatters) {
    if (s.x.size() != s.y.size()) return fail("scatter series: x and y sizes differ");
    if (!s.colors.empty() && s.colors.size() != s.x.size())
      return fail("scatter series: colors must have one entry per point");
  }
  for (const auto& s : bands)
    if (s.x.size() != s.lower.size() || s.x.size() != s.upper.size())
      return fail("band series: x, lower and upper sizes differ");
  for (const auto& s : markers)
    if (s.x.size() != s.y.size()) return fail("marker series: x and y sizes differ");
  for (const auto& s : images) {
    if (s.nx <= 0 || s.ny <= 0 || s.values.size() != std::size_t(s.nx) * std::size_t(s.ny))
      return fail("image series: values must hold nx * ny > 0 cells");
    if (!(s.x_max > s.x_min) || !(s.y_max > s.y_min)) return fail("image series: empty extent");
  }
  return true;
}

}  // namespace

// Figure::Save's steps per axes: grid, series, frame with ticks and labels,
// legend. A friend of Axes (plot.h), so they read its series.
struct AxesPainter {
  // The axes' limits (after auto-scaling) in axis values, on `area`.
  static Frame FrameOf(const Axes& a, const PixelRect& area) {
    Frame fr;
    fr.area = area;
    double x0, x1, y0, y1;
    a.Limits(&x0, &x1, &y0, &y1);
    fr.log_x = a.log_x_;
    fr.log_y = a.log_y_;
    fr.x0 = AxisValue(x0, a.log_x_);
    fr.x1 = AxisValue(x1, a.log_x_);
    fr.y0 = AxisValue(y0, a.log_y_);
    fr.y1 = AxisValue(y1, a.log_y_);
    return fr;
  }
  // Tick values are already axis values (log10 on log axes).
  static double TickX(const Frame& fr, const Tick& t) {
    const PixelRect& r = fr.area;
    return r.left + (t.value - fr.x0) / (fr.x1 - fr.x0) * r.width;
  }
  static double TickY(const Frame& fr, const Tick& t) {
    const PixelRect& r = fr.area;
    return r.top + r.height - (t.value - fr.y0) / (fr.y1 - fr.y0) * r.height;
  }
  static void Stroke(cairo_t* cr, double x0, double y0, double x1, double y1) {
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x1, y1);
    cairo_stroke(cr);
  }

  // Grid, on pixel centres so 1 px lines stay sharp.
  static void Grid(cairo_t* cr, const Frame& fr, const std::vector<Tick>& xticks,
                   const std::vector<Tick>& yticks) {
    const PixelRect& r = fr.area;
    cairo_set_line_width(cr, 1.0);
    for (const Tick& t : xticks) {
      SetColor(cr, Rgb{0.85, 0.85, 0.85}, t.major ? 1.0 : 0.5);
      const double x = std::round(TickX(fr, t)) + 0.5;
      Stroke(cr, x, r.top, x, r.top + r.height);
    }
    for (const Tick& t : yticks) {
      SetColor(cr, Rgb{0.85, 0.85, 0.85}, t.major ? 1.0 : 0.5);
      const double y = std::round(TickY(fr, t)) + 0.5;
      Stroke(cr, r.left, y, r.left + r.width, y);
    }
  }

  // Series in the order added, clipped to the plot area.
  static void Series(cairo_t* cr, const Frame& fr, const Axes& a) {
    const PixelRect& r = fr.area;
    cairo_save(cr);
    cairo_rectangle(cr, r.left, r.top, r.width, r.height);
    cairo_clip(cr);
    for (const auto& e : a.order_) {
      switch (e.kind) {
        case Axes::Entry::kImage:
          DrawImage(cr, fr, a.images_[e.index]);
          break;
        case Axes::Entry::kBand: {
          const BandSeries& s = a.bands_[e.index];
          const auto ok = [&](std::size_t i) {
            return Finite(fr.Px(s.x[i])) && Finite(fr.Py(s.lower[i])) && Finite(fr.Py(s.upper[i]));
          };
          ForRuns(s.x.size(), ok, [&](std::size_t b, std::size_t end) {
            for (std::size_t i = b; i < end; ++i)
              cairo_line_to(cr, fr.Px(s.x[i]), fr.Py(s.upper[i]));
            for (std::size_t i = end; i-- > b;) cairo_line_to(cr, fr.Px(s.x[i]), fr.Py(s.lower[i]));
            cairo_close_path(cr);
            SetColor(cr, s.color, s.alpha);
            cairo_fill(cr);
          });
          break;
        }
        case Axes::Entry::kLine: {
          const LineSeries& s = a.lines_[e.index];
          const auto ok = [&](std::size_t i) {
            return Finite(fr.Px(s.x[i])) && Finite(fr.Py(s.y[i]));
          };
          SetColor(cr, s.color);
          cairo_set_line_width(cr, s.width_px);
          const double dash[] = {6.0, 4.0};
          cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0);
          ForRuns(s.x.size(), ok, [&](std::size_t b, std::size_t end) {
            cairo_move_to(cr, fr.Px(s.x[b]), fr.Py(s.y[b]));
            for (std::size_t i = b + 1; i < end; ++i)
              cairo_line_to(cr, fr.Px(s.x[i]), fr.Py(s.y[i]));
            if (end - b == 1) cairo_line_to(cr, fr.Px(s.x[b]) + 0.01, fr.Py(s.y[b]));
            cairo_stroke(cr);
          });
          cairo_set_dash(cr, dash, 0, 0);
          break;
        }
        case Axes::Entry::kScatter: {
          const ScatterSeries& s = a.scatters_[e.index];
          for (std::size_t i = 0; i < s.x.size(); ++i) {
            const double px = fr.Px(s.x[i]), py = fr.Py(s.y[i]);
            if (!Finite(px) || !Finite(py)) continue;
            SetColor(cr, s.colors.empty() ? s.color : s.colors[i]);
            cairo_new_sub_path(cr);
            cairo_arc(cr, px, py, s.radius_px, 0, 2 * kPiLocal);
            cairo_fill(cr);
          }
          break;
        }
        case Axes::Entry::kMarker: {
          const MarkerSeries& s = a.markers_[e.index];
          for (std::size_t i = 0; i < s.x.size(); ++i) {
            const double px = fr.Px(s.x[i]), py = fr.Py(s.y[i]);
            if (Finite(px) && Finite(py)) DrawMarker(cr, s, px, py);
          }
          break;
        }
      }
    }
    cairo_restore(cr);
  }

  // Frame, ticks and labels (and the first image's colour bar).
  static void FrameAndLabels(cairo_t* cr, const Frame& fr, const Axes& a,
                             const std::vector<Tick>& xticks, const std::vector<Tick>& yticks,
                             double font) {
    const PixelRect& r = fr.area;
    SetColor(cr, plot_colors::kBlack);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, std::round(r.left) + 0.5, std::round(r.top) + 0.5, std::round(r.width),
                    std::round(r.height));
    cairo_stroke(cr);
    for (const Tick& t : xticks) {
      const double x = TickX(fr, t), bottom = r.top + r.height;
      Stroke(cr, x, bottom, x, bottom + (t.major ? 5 : 3));
      DrawText(cr, t.label, x, bottom + 0.5 * font, 0.5, 0.0);
    }
    for (const Tick& t : yticks) {
      const double y = TickY(fr, t);
      Stroke(cr, r.left, y, r.left - (t.major ? 5 : 3), y);
      DrawText(cr, t.label, r.left - 0.6 * font, y, 1.0, 0.5);
    }
    DrawText(cr, a.x_label_, r.left + r.width / 2, r.top + r.height + 1.9 * font, 0.5, 0.0);
    DrawText(cr, a.y_label_, 1.0 * font, r.top + r.height / 2, 0.5, 0.5, -kPiLocal / 2);
    if (!a.title_.empty()) {
      cairo_select_font_face(cr, kFontFace, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
      DrawText(cr, a.title_, r.left + r.width / 2, r.top - 0.4 * font, 0.5, 1.0);
      cairo_select_font_face(cr, kFontFace, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    }
    for (const auto& im : a.images_)
      if (!im.colorbar_label.empty()) {
        DrawColorbar(cr, fr, im, font);
        break;
      }
  }

  // Legend in the corner of the plot area covering the fewest data points.
  static void Legend(cairo_t* cr, const Frame& fr, const Axes& a, double font) {
    const PixelRect& r = fr.area;
    struct Item {
      Axes::Entry entry;
      std::string label;
    };
    std::vector<Item> items;
    double text_w = 0;
    for (const auto& e : a.order_) {
      std::string label;
      switch (e.kind) {
        case Axes::Entry::kLine:
          label = a.lines_[e.index].label;
          break;
        case Axes::Entry::kScatter:
          label = a.scatters_[e.index].label;
          break;
        case Axes::Entry::kBand:
          label = a.bands_[e.index].label;
          break;
        case Axes::Entry::kMarker:
          label = a.markers_[e.index].label;
          break;
        case Axes::Entry::kImage:
          break;
      }
      if (label.empty()) continue;
      items.push_back({e, label});
      text_w = std::max(text_w, TextWidth(cr, label));
    }
    if (!items.empty()) {
      const double row_h = 1.4 * font, sample_w = 2.2 * font, pad = 0.5 * font;
      const double box_w = pad * 3 + sample_w + text_w, box_h = pad * 2 + row_h * items.size();
      // The corner covering the fewest data points: top right, top left,
      // bottom right, bottom left.
      const double m = 0.5 * font;
      const double corners[4][2] = {{r.left + r.width - box_w - m, r.top + m},
                                    {r.left + m, r.top + m},
                                    {r.left + r.width - box_w - m, r.top + r.height - box_h - m},
                                    {r.left + m, r.top + r.height - box_h - m}};
      std::array<long, 4> covered{};
      const auto count = [&](const std::vector<double>& xs, const std::vector<double>& ys) {
        for (std::size_t i = 0; i < xs.size() && i < ys.size(); ++i) {
          const double px = fr.Px(xs[i]), py = fr.Py(ys[i]);
          for (int c = 0; c < 4; ++c)
            covered[c] += px >= corners[c][0] && px <= corners[c][0] + box_w &&
                          py >= corners[c][1] && py <= corners[c][1] + box_h;
        }
      };
      for (const auto& s : a.lines_) count(s.x, s.y);
      for (const auto& s : a.scatters_) count(s.x, s.y);
      for (const auto& s : a.markers_) count(s.x, s.y);
      for (const auto& s : a.bands_) {
        count(s.x, s.lower);
        count(s.x, s.upper);
      }
      const int best =
          static_cast<int>(std::min_element(covered.begin(), covered.end()) - covered.begin());
      const double bx = corners[best][0], by = corners[best][1];
      cairo_rectangle(cr, bx, by, box_w, box_h);
      cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
      cairo_fill_preserve(cr);
      SetColor(cr, Rgb{0.6, 0.6, 0.6});
      cairo_stroke(cr);
      for (std::size_t k = 0; k < items.size(); ++k) {
        const double cy = by + pad + row_h * (k + 0.5), sx = bx + pad;
        const auto& e = items[k].entry;
        switch (e.kind) {
          case Axes::Entry::kLine: {
            const auto& s = a.lines_[e.index];
            SetColor(cr, s.color);
            cairo_set_line_width(cr, s.width_px);
            const double dash[] = {6.0, 4.0};
            cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0);
            cairo_move_to(cr, sx, cy);
            cairo_line_to(cr, sx + sample_w, cy);
            cairo_stroke(cr);
            cairo_set_dash(cr, dash, 0, 0);
            break;
          }
          case Axes::Entry::kScatter: {
            const auto& s = a.scatters_[e.index];
            SetColor(cr, s.color);
            cairo_new_sub_path(cr);
            cairo_arc(cr, sx + sample_w / 2, cy, std::max(3.0, s.radius_px), 0, 2 * kPiLocal);
            cairo_fill(cr);
            break;
          }
          case Axes::Entry::kBand: {
            const auto& s = a.bands_[e.index];
            SetColor(cr, s.color, s.alpha);
            cairo_rectangle(cr, sx, cy - 0.4 * font, sample_w, 0.8 * font);
            cairo_fill(cr);
            break;
          }
          case Axes::Entry::kMarker:
            DrawMarker(cr, a.markers_[e.index], sx + sample_w / 2, cy);
            break;
          case Axes::Entry::kImage:
            break;
        }
        SetColor(cr, plot_colors::kBlack);
        DrawText(cr, items[k].label, sx + sample_w + pad, cy, 0.0, 0.5);
      }
    }
  }
};

void Figure::DataToPixel(std::size_t i, double x, double y, double* px, double* py) const {
  const Frame fr = AxesPainter::FrameOf(axes_.at(i), PlotArea(i));
  *px = fr.Px(x);
  *py = fr.Py(y);
}

bool Figure::Save(const std::string& path, std::string* error) const {
  try {
    OutputFile out(path);  // PATH.partial until Commit()
    if (!Save(&out, error)) return false;
    out.Commit();
    return true;
  } catch (const OutputError& e) {
    if (error) *error = std::string("cannot write ") + e.what();
    return false;
  }
}

bool Figure::Save(OutputFile* out, std::string* error) const {
  const std::string& path = out->path();
  const auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!options_.IsValid(error)) return false;
  if (axes_.empty()) return fail("figure has no axes");
  for (const auto& a : axes_)
    if (!CheckSeries(a.lines_, a.scatters_, a.bands_, a.images_, a.markers_, error)) return false;
  const std::string ext = LowerExtension(path);
  if (ext != "png" && ext != "svg")
    return fail("unknown plot format '" + ext + "' (use .png or .svg): " + path);

  const int w = options_.width_px, h = options_.height_px;
  cairo_surface_t* surface = ext == "png"
                                 ? cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h)
                                 : cairo_svg_surface_create_for_stream(WriteToOutput, out, w, h);
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
    const std::string m = cairo_status_to_string(cairo_surface_status(surface));
    cairo_surface_destroy(surface);
    return fail("cannot create " + path + ": " + m);
  }
  cairo_t* cr = cairo_create(surface);
  const double font = options_.font_size_px;
  cairo_select_font_face(cr, kFontFace, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, font);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  if (!options_.title.empty()) {
    SetColor(cr, plot_colors::kBlack);
    cairo_set_font_size(cr, font * 1.25);
    DrawText(cr, options_.title, w / 2.0, 1.1 * font, 0.5, 0.5);
    cairo_set_font_size(cr, font);
  }

  for (std::size_t ai = 0; ai < axes_.size(); ++ai) {
    const Axes& a = axes_[ai];
    const Frame fr = AxesPainter::FrameOf(a, PlotArea(ai));
    if (!Finite(fr.x0) || !Finite(fr.x1) || !(fr.x1 > fr.x0) || !Finite(fr.y0) || !Finite(fr.y1) ||
        !(fr.y1 > fr.y0)) {
      cairo_destroy(cr);
      cairo_surface_destroy(surface);
      return fail("axes limits must be finite, increasing (and positive on log axes)");
    }
    const PixelRect& r = fr.area;
    const auto xticks = MakeTicks(fr.x0, fr.x1, a.log_x_, a.x_tick_step_, r.width / (7 * font));
    const auto yticks = MakeTicks(fr.y0, fr.y1, a.log_y_, a.y_tick_step_, r.height / (3 * font));

    AxesPainter::Grid(cr, fr, xticks, yticks);
    AxesPainter::Series(cr, fr, a);
    AxesPainter::FrameAndLabels(cr, fr, a, xticks, yticks, font);
    if (a.legend_) AxesPainter::Legend(cr, fr, a, font);
  }

  cairo_destroy(cr);
  cairo_status_t status = CAIRO_STATUS_SUCCESS;
  if (ext == "png") {
    status = cairo_surface_write_to_png_stream(surface, WriteToOutput, out);
  } else {
    cairo_surface_finish(surface);
    status = cairo_surface_status(surface);
  }
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    return fail("cannot write " + path + ": " + cairo_status_to_string(status));
  return true;
}

Rgb RasterImage::At(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height) return {};
  const std::uint32_t p = argb[std::size_t(y) * width + x];
  return {((p >> 16) & 0xFF) / 255.0, ((p >> 8) & 0xFF) / 255.0, (p & 0xFF) / 255.0};
}

bool ReadPng(const std::string& path, RasterImage* image, std::string* error) {
  cairo_surface_t* png = cairo_image_surface_create_from_png(path.c_str());
  if (cairo_surface_status(png) != CAIRO_STATUS_SUCCESS) {
    if (error) *error = path + ": " + cairo_status_to_string(cairo_surface_status(png));
    cairo_surface_destroy(png);
    return false;
  }
  // Paint onto an ARGB32 surface so every PNG colour type reads the same way.
  const int w = cairo_image_surface_get_width(png), h = cairo_image_surface_get_height(png);
  cairo_surface_t* argb = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  cairo_t* cr = cairo_create(argb);
  cairo_set_source_surface(cr, png, 0, 0);
  cairo_set_operator(cr, CAIRO_OPERATOR_SOURCE);
  cairo_paint(cr);
  cairo_destroy(cr);
  cairo_surface_flush(argb);
  image->width = w;
  image->height = h;
  image->argb.assign(std::size_t(w) * h, 0);
  const unsigned char* data = cairo_image_surface_get_data(argb);
  const int stride = cairo_image_surface_get_stride(argb);
  for (int y = 0; y < h; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + y * stride);
    for (int x = 0; x < w; ++x) {
      std::uint32_t p = row[x];
      const std::uint32_t a = p >> 24;
      if (a != 0 && a != 255) {  // cairo stores premultiplied colour
        const auto un = [a](std::uint32_t c) {
          return std::min<std::uint32_t>(255, (c * 255 + a / 2) / a);
        };
        p = a << 24 | un((p >> 16) & 0xFF) << 16 | un((p >> 8) & 0xFF) << 8 | un(p & 0xFF);
      }
      image->argb[std::size_t(y) * w + x] = p;
    }
  }
  cairo_surface_destroy(argb);
  cairo_surface_destroy(png);
  return true;
}

}  // namespace dualheading::io
