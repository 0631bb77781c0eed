// RinexObsWriter: RINEX 3.04 observation output, column layout per the
// RINEX 3.04 specification (tables A2-A3).
#include "dualheading/io/rinex/rinex_obs_writer.h"

#include <cmath>
#include <ctime>

#include "dualheading/io/diagnostics.h"

namespace dualheading::io {
namespace {

bool Writable(const std::string& code) {
  return code.size() == 3 &&
         (code[0] == 'C' || code[0] == 'L' || code[0] == 'D' || code[0] == 'S') && code[1] >= '0' &&
         code[1] <= '9';
}

const char* TimeSystemText(TimeScale s) {
  switch (s) {
    case TimeScale::kGalileo:
      return "GAL";
    case TimeScale::kBeidou:
      return "BDT";
    case TimeScale::kGlonass:
      return "GLO";
    default:
      return "GPS";
  }
}

// Calendar reading of `t` in `scale`, rounded to the 1e-7 s the format keeps
// so that 59.99999999 s never prints as "60.0000000".
CalendarTime Rounded(const GnssTime& t, TimeScale scale) {
  const double f = t.FractionSeconds();
  const double r = std::round(f * 1e7) / 1e7;
  return (t + (r - f)).ToCalendar(scale);
}

std::string Fit(const std::string& s, std::size_t n) {
  std::string out = s.substr(0, n);
  out.resize(n, ' ');
  return out;
}

}  // namespace

RinexObsWriter::RinexObsWriter(const std::string& path, const RinexObsHeader& header)
    : RinexObsWriter(path, header, Options{}) {}

RinexObsWriter::RinexObsWriter(const std::string& path, const RinexObsHeader& header,
                               const Options& options)
    : path_(path), header_(header) {
  for (auto& [sys, codes] : header_.obs_types) {
    std::vector<std::string> keep;
    for (const auto& c : codes)
      if (Writable(c)) keep.push_back(c);
    codes = keep;
  }
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw ParseError(path, 0, "cannot create file");
  WriteHeader(options);
}

RinexObsWriter::~RinexObsWriter() {
  try {
    Close();
  } catch (const ParseError&) {
  }
}

void RinexObsWriter::Close() {
  if (!file_) return;
  const bool ok = std::fflush(file_) == 0 && !std::ferror(file_);
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed) throw ParseError(path_, 0, "write error");
}

void RinexObsWriter::Line(const std::string& content, const char* label) {
  std::fprintf(file_, "%-60.60s%-20.20s\n", content.c_str(), label);
}

void RinexObsWriter::WriteHeader(const Options& options) {
  const auto& h = header_;
  char b[128];
  std::snprintf(b, sizeof(b), "%9.2f%11s%-20s%c", 3.04, "", "OBSERVATION DATA", h.satellite_system);
  Line(b, "RINEX VERSION / TYPE");
  std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char date[32];
  std::strftime(date, sizeof(date), "%Y%m%d %H%M%S UTC", &tm);
  Line(Fit(h.program.empty() ? options.program : h.program, 20) + Fit(h.run_by, 20) + date,
       "PGM / RUN BY / DATE");
  Line(h.marker_name, "MARKER NAME");
  Line(Fit(h.receiver_number, 20) + Fit(h.receiver_type, 20) + Fit(h.receiver_version, 20),
       "REC # / TYPE / VERS");
  Line(Fit(h.antenna_number, 20) + Fit(h.antenna_type, 20), "ANT # / TYPE");
  const auto& p = h.approx_position_ecef_m;
  std::snprintf(b, sizeof(b), "%14.4f%14.4f%14.4f", p.x(), p.y(), p.z());
  Line(b, "APPROX POSITION XYZ");
  const auto& d = h.antenna_delta_hen_m;
  std::snprintf(b, sizeof(b), "%14.4f%14.4f%14.4f", d.x(), d.y(), d.z());
  Line(b, "ANTENNA: DELTA H/E/N");
  for (const auto& [sys, codes] : h.obs_types) {
    std::string content;
    for (std::size_t i = 0; i < codes.size() || i == 0; ++i) {
      if (i % 13 == 0) {
        if (i > 0) {
          Line(content, "SYS / # / OBS TYPES");
          content = std::string(6, ' ');
        } else {
          std::snprintf(b, sizeof(b), "%c  %3zu", SystemLetter(sys), codes.size());
          content = b;
        }
      }
      if (i < codes.size()) content += " " + codes[i];
    }
    Line(content, "SYS / # / OBS TYPES");
  }
  if (!h.signal_strength_unit.empty()) Line(h.signal_strength_unit, "SIGNAL STRENGTH UNIT");
  if (h.interval_s > 0) {
    std::snprintf(b, sizeof(b), "%10.3f", h.interval_s);
    Line(b, "INTERVAL");
  }
  auto time_line = [&](const GnssTime& t, const char* label) {
    const CalendarTime c = Rounded(t, h.time_system);
    std::snprintf(b, sizeof(b), "%6d%6d%6d%6d%6d%13.7f%5s%3s", c.year, c.month, c.day, c.hour,
                  c.minute, c.second, "", TimeSystemText(h.time_system));
    Line(b, label);
  };
  if (h.first_obs) time_line(*h.first_obs, "TIME OF FIRST OBS");
  if (h.last_obs) time_line(*h.last_obs, "TIME OF LAST OBS");
  for (const auto& ps : h.phase_shifts) {
    if (ps.cycles == ps.cycles)
      std::snprintf(b, sizeof(b), "%c %-3.3s %8.5f", SystemLetter(ps.system), ps.code.c_str(),
                    ps.cycles);
    else
      std::snprintf(b, sizeof(b), "%c %-3.3s", SystemLetter(ps.system), ps.code.c_str());
    Line(b, "SYS / PHASE SHIFT");
  }
  if (h.obs_types.count(GnssSystem::kGlonass) || !h.glonass_k.empty()) {
    std::string content;
    std::size_t i = 0;
    std::snprintf(b, sizeof(b), "%3zu ", h.glonass_k.size());
    content = b;
    for (const auto& [sat, k] : h.glonass_k) {
      if (i > 0 && i % 8 == 0) {
        Line(content, "GLONASS SLOT / FRQ #");
        content = std::string(4, ' ');
      }
      std::snprintf(b, sizeof(b), "%s %2d ", sat.ToString().c_str(), k);
      content += b;
      ++i;
    }
    Line(content, "GLONASS SLOT / FRQ #");
    // Mandatory in 3.04 for GLONASS; blank = biases unknown.
    Line("", "GLONASS COD/PHS/BIS");
  }
  if (h.leap_seconds >= 0) {
    std::snprintf(b, sizeof(b), "%6d", h.leap_seconds);
    Line(b, "LEAP SECONDS");
  }
  Line("", "END OF HEADER");
}

void RinexObsWriter::Write(const ObsEpoch& e) {
  if (!file_) throw ParseError(path_, 0, "write after Close()");
  std::size_t nsat = 0;
  for (const auto& s : e.sats) nsat += header_.obs_types.count(s.sat.system);
  values_dropped_ += e.sats.size() - nsat;
  const CalendarTime c = Rounded(e.time, header_.time_system);
  char b[64];
  buf_.clear();
  std::snprintf(b, sizeof(b), "> %4d %02d %02d %02d %02d%11.7f  %1d%3zu", c.year, c.month, c.day,
                c.hour, c.minute, c.second, e.flag, nsat);
  buf_ += b;
  if (e.receiver_clock_offset_s == e.receiver_clock_offset_s) {
    std::snprintf(b, sizeof(b), "      %15.12f", e.receiver_clock_offset_s);
    buf_ += b;
  }
  buf_ += '\n';
  for (const auto& s : e.sats) {
    const auto it = header_.obs_types.find(s.sat.system);
    if (it == header_.obs_types.end()) continue;
    buf_ += s.sat.ToString();
    for (const auto& code : it->second) {
      const SignalObs* o = s.Find(Signal{code[1], code[2]});
      double v = kMissing;
      if (o) {
        switch (code[0]) {
          case 'C':
            v = o->pseudorange_m;
            break;
          case 'L':
            v = o->phase_cycles;
            break;
          case 'D':
            v = o->doppler_hz;
            break;
          case 'S':
            v = o->snr_dbhz;
            break;
        }
      }
      if (v != v) {
        buf_.append(16, ' ');
        continue;
      }
      if (!(v < 9999999999.9995 && v > -999999999.9995)) {  // what F14.3 can hold
        ++values_dropped_;
        buf_.append(16, ' ');
        continue;
      }
      std::snprintf(b, sizeof(b), "%14.3f", v);
      buf_ += b;
      buf_ += (code[0] == 'L' && o->phase_lli) ? static_cast<char>('0' + (o->phase_lli % 10)) : ' ';
      buf_ += (code[0] != 'S' && o->signal_strength)
                  ? static_cast<char>('0' + (o->signal_strength % 10))
                  : ' ';
    }
    while (!buf_.empty() && buf_.back() == ' ') buf_.pop_back();
    buf_ += '\n';
  }
  if (std::fwrite(buf_.data(), 1, buf_.size(), file_) != buf_.size())
    throw ParseError(path_, 0, "write error");
  ++epochs_written_;
}

}  // namespace dualheading::io
