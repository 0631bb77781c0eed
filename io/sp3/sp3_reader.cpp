// SP3 parsing (km -> m, microseconds -> s) and Lagrange interpolation.
#include "dualheading/io/sp3/sp3_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "dualheading/io/text_line_reader.h"

namespace dualheading::io {
namespace {

bool ParseDouble(const std::string& line, std::size_t pos, std::size_t len, double* out) {
  if (pos >= line.size()) return false;
  std::string s = line.substr(pos, len);
  const std::size_t b = s.find_first_not_of(' ');
  if (b == std::string::npos) return false;
  s = s.substr(b);
  while (!s.empty() && s.back() == ' ') s.pop_back();
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

TimeScale ScaleFromName(const std::string& name) {
  if (name == "UTC") return TimeScale::kUtc;
  if (name == "GAL") return TimeScale::kGalileo;
  if (name == "BDT") return TimeScale::kBeidou;
  if (name == "GLO") return TimeScale::kGlonass;
  return TimeScale::kGps;  // GPS, and IGS time (within nanoseconds of GPST)
}

}  // namespace

Sp3Data ReadSp3(const std::string& path, WarningLog* warnings) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot open SP3 file");
  Sp3Data data;
  std::string line;
  long line_no = 0;
  bool have_epoch = false;
  GnssTime epoch;
  bool time_system_read = false;
  TextLineReader lines(&in, path, warnings);
  while (lines.Next(&line)) {
    line_no = lines.line();
    if (line_no == 1) {
      if (line.size() < 3 || line[0] != '#' || (line[1] != 'c' && line[1] != 'd'))
        throw ParseError(path, 1, "not an SP3-c/SP3-d file");
      data.version = line[1];
      if (line.size() > 2 && line[2] != 'P')
        throw ParseError(path, 1, "only position (P) SP3 files are supported");
      continue;
    }
    if (line.rfind("##", 0) == 0) {
      ParseDouble(line, 24, 14, &data.interval_s);
      continue;
    }
    if (line.rfind("%c", 0) == 0) {
      if (!time_system_read && line.size() >= 12) {
        data.time_scale = ScaleFromName(line.substr(9, 3));
        time_system_read = true;
      }
      continue;
    }
    if (line.rfind("EOF", 0) == 0) break;
    if (line.rfind("* ", 0) == 0) {
      double y, mo, d, h, mi, s;
      if (!ParseDouble(line, 3, 4, &y) || !ParseDouble(line, 8, 2, &mo) ||
          !ParseDouble(line, 11, 2, &d) || !ParseDouble(line, 14, 2, &h) ||
          !ParseDouble(line, 17, 2, &mi) || !ParseDouble(line, 20, 11, &s) ||
          // "9e99" fits the year field; out of range it must not reach static_cast<int>.
          !(y >= 1900 && y <= 2200 && mo >= 1 && mo <= 12 && d >= 1 && d <= 31 && h >= 0 &&
            h <= 24 && mi >= 0 && mi <= 60 && s >= 0 && s <= 61)) {
        if (warnings) warnings->Add(path, line_no, "unreadable epoch line; epoch skipped");
        have_epoch = false;
        continue;
      }
      epoch =
          GnssTime::FromCalendar({static_cast<int>(y), static_cast<int>(mo), static_cast<int>(d),
                                  static_cast<int>(h), static_cast<int>(mi), s},
                                 data.time_scale);
      data.epochs.push_back(epoch);
      have_epoch = true;
      continue;
    }
    if (line[0] == 'P' && line.size() >= 4) {
      if (!have_epoch) continue;
      const auto sat = SatId::Parse(line.substr(1, 3));
      double x, y, z;
      if (!sat || !ParseDouble(line, 4, 14, &x) || !ParseDouble(line, 18, 14, &y) ||
          !ParseDouble(line, 32, 14, &z)) {
        if (warnings) warnings->Add(path, line_no, "unreadable position line, skipped");
        continue;
      }
      if (x == 0.0 && y == 0.0 && z == 0.0) continue;  // no position
      Sp3Sample sample;
      sample.time = epoch;
      sample.position_ecef_m = Eigen::Vector3d(x, y, z) * 1e3;
      double clk = 0;
      if (ParseDouble(line, 46, 14, &clk) && std::abs(clk) < 999999.0) {
        sample.clock_s = clk * 1e-6;
        sample.clock_valid = true;
      }
      auto& v = data.samples[*sat];
      if (!v.empty() && !(v.back().time < epoch)) {
        if (warnings) warnings->Add(path, line_no, "epoch out of order, sample skipped");
        continue;
      }
      v.push_back(sample);
    }
  }
  if (data.epochs.empty()) throw ParseError(path, line_no, "SP3 file has no epochs");
  return data;
}

Sp3Orbit::Sp3Orbit(Sp3Data data, const Options& options)
    : data_(std::move(data)), options_(options) {}

std::optional<Eigen::Vector3d> Sp3Orbit::Position(const SatId& sat, const GnssTime& t) const {
  const auto it = data_.samples.find(sat);
  if (it == data_.samples.end()) return std::nullopt;
  const std::vector<Sp3Sample>& s = it->second;
  const int n = options_.interpolation_order + 1;
  if (static_cast<int>(s.size()) < n) return std::nullopt;
  if (t < s.front().time || s.back().time < t) return std::nullopt;
  const auto upper = std::lower_bound(
      s.begin(), s.end(), t, [](const Sp3Sample& a, const GnssTime& b) { return a.time < b; });
  const int idx = static_cast<int>(upper - s.begin());
  int first = std::clamp(idx - n / 2, 0, static_cast<int>(s.size()) - n);
  for (int k = first; k + 1 < first + n; ++k) {
    if (s[k + 1].time - s[k].time > options_.max_gap_s) return std::nullopt;
  }
  // Lagrange basis on times relative to t (seconds, well conditioned).
  Eigen::Vector3d result = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const double ti = s[first + i].time - t;
    if (ti == 0.0) return s[first + i].position_ecef_m;
    double w = 1.0;
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      const double tj = s[first + j].time - t;
      w *= (0.0 - tj) / (ti - tj);
    }
    result += w * s[first + i].position_ecef_m;
  }
  return result;
}

std::optional<double> Sp3Orbit::Clock(const SatId& sat, const GnssTime& t) const {
  const auto it = data_.samples.find(sat);
  if (it == data_.samples.end()) return std::nullopt;
  const std::vector<Sp3Sample>& s = it->second;
  const auto upper = std::lower_bound(
      s.begin(), s.end(), t, [](const Sp3Sample& a, const GnssTime& b) { return a.time < b; });
  if (upper == s.end()) return std::nullopt;
  if (upper->time == t) {
    if (!upper->clock_valid) return std::nullopt;
    return upper->clock_s;
  }
  if (upper == s.begin()) return std::nullopt;
  const Sp3Sample& a = *(upper - 1);
  const Sp3Sample& b = *upper;
  if (!a.clock_valid || !b.clock_valid || b.time - a.time > options_.max_gap_s) return std::nullopt;
  const double f = (t - a.time) / (b.time - a.time);
  return a.clock_s + f * (b.clock_s - a.clock_s);
}

}  // namespace dualheading::io
