// RINEX 2/3 navigation file parsing: fixed 19-column fields, D or E exponents.
#include "dualheading/io/rinex/rinex_nav_reader.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string_view>
#include <system_error>
#include <vector>

#include "dualheading/io/constants.h"
#include "dualheading/io/text_line_reader.h"

namespace dualheading::io {
namespace {

enum class FieldState { kOk, kBlank, kBad };

// Parses a Fortran-style number ("0.1D+01", "-1.2E-08", "5"). A number
// whose exponent letter is missing ("0.499063314480-269") is kBad.
FieldState ParseNumber(std::string_view text, double* value) {
  std::size_t b = 0, e = text.size();
  while (b < e && (text[b] == ' ' || text[b] == '\t')) ++b;
  while (e > b && (text[e - 1] == ' ' || text[e - 1] == '\t')) --e;
  if (b == e) {
    *value = 0.0;
    return FieldState::kBlank;
  }
  std::string s(text.substr(b, e - b));
  for (char& c : s) {
    if (c == 'D' || c == 'd') c = 'E';
  }
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) {
    *value = 0.0;
    return FieldState::kBad;
  }
  *value = v;
  return FieldState::kOk;
}

std::string_view Column(const std::string& line, std::size_t pos, std::size_t len) {
  if (pos >= line.size()) return {};
  return std::string_view(line).substr(pos, std::min(len, line.size() - pos));
}

// A double field as int; nullopt when it does not fit (a damaged field such as
// 2.0E+16 must not reach static_cast<int>, which is undefined out of range).
std::optional<int> ToInt(double v) {
  if (!(v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max()))
    return std::nullopt;
  return static_cast<int>(v);
}

std::optional<int> ParseInt(std::string_view text) {
  double v = 0;
  if (ParseNumber(text, &v) != FieldState::kOk || v != std::floor(v)) return std::nullopt;
  return ToInt(v);
}

std::string Label(const std::string& line) {
  std::string l(Column(line, 60, 20));
  while (!l.empty() && l.back() == ' ') l.pop_back();
  return l;
}

// One record: the epoch of line 1 and the numbers in reading order
// (line 1: three after the epoch, then four per line), as RTKLIB indexes them.
struct RawRecord {
  SatId sat;
  CalendarTime epoch;
  std::vector<double> data;
  std::vector<FieldState> state;
  long first_line = 0;
};

class NavParser {
 public:
  NavParser(std::istream* in, std::string path, WarningLog* warnings, const RinexNavLimits& limits)
      : path_(std::move(path)), warnings_(warnings), limits_(limits), lines_(in, path_, warnings) {}

  NavData Run() {
    ReadHeader();
    ReadRecords();
    return std::move(nav_);
  }

 private:
  void Warn(long line, const std::string& msg) {
    if (warnings_) warnings_->Add(path_, line, msg);
  }

  // Next line (the one pushed back first, if any); false at the end.
  bool NextLine(std::string* line, long* line_no) {
    if (has_pushed_back_) {
      has_pushed_back_ = false;
      line->swap(pushed_back_);
      *line_no = pushed_back_line_;
      return true;
    }
    if (!lines_.Next(line)) return false;
    *line_no = lines_.line();
    if (*line_no > limits_.max_lines)
      throw ParseError(path_, *line_no,
                       "more than " + std::to_string(limits_.max_lines) +
                           " lines: not a navigation file (or one too long to read)");
    return true;
  }
  void PushBack(std::string* line, long line_no) {
    pushed_back_.swap(*line);
    pushed_back_line_ = line_no;
    has_pushed_back_ = true;
  }

  void ReadHeader() {
    std::string first;
    long line_no = 0;
    // The first line decides: anything else (binary data, /dev/zero, an
    // observation file) is refused before more is read.
    if (!NextLine(&first, &line_no) || Label(first) != "RINEX VERSION / TYPE")
      throw ParseError(path_, 1, "not a RINEX file (no RINEX VERSION / TYPE)");
    double v = 0;
    if (ParseNumber(Column(first, 0, 9), &v) != FieldState::kOk)
      throw ParseError(path_, 1, "unreadable RINEX version");
    version_ = v;
    const char type = first.size() > 20 ? first[20] : ' ';
    if (version_ < 2.0 || version_ >= 4.0)
      throw ParseError(path_, 1, "unsupported RINEX version " + std::string(Column(first, 0, 9)));
    if (version_ < 3.0) {
      if (type == 'N') {
        rinex2_system_ = GnssSystem::kGps;
      } else if (type == 'G') {
        rinex2_system_ = GnssSystem::kGlonass;
      } else {
        throw ParseError(path_, 1,
                         std::string("not a GPS/GLONASS navigation file (type '") + type + "')");
      }
    } else if (type != 'N') {
      throw ParseError(path_, 1, std::string("not a navigation file (type '") + type + "')");
    }
    bool have_alpha = false, have_beta = false;
    std::string l;
    while (NextLine(&l, &line_no)) {
      const std::string label = Label(l);
      if (label == "END OF HEADER") {
        nav_.klobuchar.valid = have_alpha && have_beta;
        return;
      }
      if (line_no > kMaxHeaderLines)
        throw ParseError(path_, line_no,
                         "no END OF HEADER in the first " + std::to_string(kMaxHeaderLines) +
                             " lines: not a RINEX navigation file");
      std::array<double, 4>* target = nullptr;
      std::size_t start = 2;
      if (label == "ION ALPHA") {
        target = &nav_.klobuchar.alpha;
        have_alpha = ReadIono(l, start, target, line_no);
      } else if (label == "ION BETA") {
        target = &nav_.klobuchar.beta;
        have_beta = ReadIono(l, start, target, line_no);
      } else if (label == "IONOSPHERIC CORR") {
        const std::string_view kind = Column(l, 0, 4);
        if (kind == "GPSA") have_alpha = ReadIono(l, 5, &nav_.klobuchar.alpha, line_no);
        if (kind == "GPSB") have_beta = ReadIono(l, 5, &nav_.klobuchar.beta, line_no);
      } else if (label == "LEAP SECONDS") {
        if (auto leap = ParseInt(Column(l, 0, 6))) nav_.leap_seconds = *leap;
      }
    }
    throw ParseError(path_, std::max(line_no, 1L), "no END OF HEADER");
  }

  bool ReadIono(const std::string& l, std::size_t start, std::array<double, 4>* out, long line_no) {
    for (int k = 0; k < 4; ++k) {
      double v = 0;
      if (ParseNumber(Column(l, start + 12 * k, 12), &v) != FieldState::kOk) {
        Warn(line_no, "unreadable ionosphere parameter; Klobuchar set ignored");
        return false;
      }
      (*out)[k] = v;
    }
    return true;
  }

  // Lines per record for a system (0: unknown).
  int RecordLines(GnssSystem sys) const {
    switch (sys) {
      case GnssSystem::kGlonass:
        return version_ >= 3.05 - 1e-9 ? 5 : 4;
      case GnssSystem::kSbas:
        return 4;
      default:
        return 8;
    }
  }

  bool IsContinuation(const std::string& l) const {
    const std::size_t indent = version_ < 3.0 ? 3 : 4;
    if (l.size() <= indent) return false;
    for (std::size_t i = 0; i < indent; ++i) {
      if (l[i] != ' ') return false;
    }
    return true;
  }

  // A body that yields no record for this many lines in a row is not a
  // navigation file (random bytes after a plausible header): refused.
  void CountUnusable(long line_no) {
    if (++unusable_in_a_row_ > kMaxUnusableNavLinesInARow)
      throw ParseError(path_, line_no,
                       std::to_string(kMaxUnusableNavLinesInARow) +
                           " lines in a row without a readable record: not a navigation file");
  }

  void ReadRecords() {
    std::string head;
    long line_no = 0;
    std::vector<std::string> record(8);
    while (NextLine(&head, &line_no)) {
      if (head.find_first_not_of(' ') == std::string::npos) {
        CountUnusable(line_no);
        continue;
      }
      RawRecord rec;
      rec.first_line = line_no;
      std::size_t data_col = 0;
      std::size_t cont_col = 0;
      std::string l;
      long l_no = 0;
      if (!ParseRecordHead(head, &rec, &data_col, &cont_col)) {
        Warn(line_no, "unreadable record header line, skipped");
        CountUnusable(line_no);
        while (NextLine(&l, &l_no)) {
          if (!IsContinuation(l)) {
            PushBack(&l, l_no);
            break;
          }
          CountUnusable(l_no);
        }
        continue;
      }
      const int n_lines = RecordLines(rec.sat.system);
      // Gather continuation lines.
      if (record.size() < static_cast<std::size_t>(n_lines)) record.resize(n_lines);
      record[0].swap(head);
      int got = 1;
      while (got < n_lines && NextLine(&l, &l_no)) {
        if (!IsContinuation(l)) {
          PushBack(&l, l_no);
          break;
        }
        record[got++].swap(l);
      }
      if (got < n_lines) {
        Warn(line_no, "truncated " + rec.sat.ToString() + " record (" + std::to_string(got) +
                          " of " + std::to_string(n_lines) + " lines), dropped");
        CountUnusable(line_no);
        continue;
      }
      unusable_in_a_row_ = 0;
      for (int k = 0; k < n_lines; ++k) {
        const std::size_t col = k == 0 ? data_col : cont_col;
        const int n = k == 0 ? 3 : 4;
        for (int f = 0; f < n; ++f) {
          double v = 0;
          rec.state.push_back(ParseNumber(Column(record[k], col + 19 * f, 19), &v));
          rec.data.push_back(v);
        }
      }
      Convert(rec);
    }
  }

  bool ParseRecordHead(const std::string& l, RawRecord* rec, std::size_t* data_col,
                       std::size_t* cont_col) {
    std::optional<int> y, mo, d, h, mi;
    double sec = 0;
    if (version_ < 3.0) {
      const auto prn = ParseInt(Column(l, 0, 2));
      if (!prn) return false;
      rec->sat = SatId{rinex2_system_, *prn};
      y = ParseInt(Column(l, 2, 3));
      mo = ParseInt(Column(l, 5, 3));
      d = ParseInt(Column(l, 8, 3));
      h = ParseInt(Column(l, 11, 3));
      mi = ParseInt(Column(l, 14, 3));
      if (ParseNumber(Column(l, 17, 5), &sec) != FieldState::kOk) return false;
      if (y) *y += *y < 80 ? 2000 : 1900;
      *data_col = 22;
      *cont_col = 3;
    } else {
      const auto sat = SatId::Parse(Column(l, 0, 3));
      if (!sat) return false;
      rec->sat = *sat;
      y = ParseInt(Column(l, 4, 4));
      mo = ParseInt(Column(l, 9, 2));
      d = ParseInt(Column(l, 12, 2));
      h = ParseInt(Column(l, 15, 2));
      mi = ParseInt(Column(l, 18, 2));
      if (ParseNumber(Column(l, 21, 2), &sec) != FieldState::kOk) return false;
      *data_col = 23;
      *cont_col = 4;
    }
    if (!y || !mo || !d || !h || !mi || *mo < 1 || *mo > 12 || *d < 1 || *d > 31 || *h < 0 ||
        *h > 23 || *mi < 0 || *mi > 59 || sec < 0 || sec >= 61)
      return false;
    rec->epoch = CalendarTime{*y, *mo, *d, *h, *mi, sec};
    return true;
  }

  // Checks that every used field was read; counts bad optional ones.
  bool CheckFields(const RawRecord& rec, const std::vector<int>& optional_fields) {
    for (std::size_t k = 0; k < rec.state.size(); ++k) {
      const bool optional = std::find(optional_fields.begin(), optional_fields.end(),
                                      static_cast<int>(k)) != optional_fields.end();
      if (rec.state[k] == FieldState::kOk) continue;
      if (optional) {
        if (rec.state[k] == FieldState::kBad) ++nav_.ignored_bad_fields;
        continue;
      }
      const long line = rec.first_line + (k < 3 ? 0 : static_cast<long>((k - 3) / 4) + 1);
      Warn(line, rec.sat.ToString() +
                     " record: " + (rec.state[k] == FieldState::kBlank ? "blank" : "unreadable") +
                     " field " + std::to_string(k) + ", record dropped");
      return false;
    }
    return true;
  }

  // Checks that the integer-valued fields `ks` that were read fit an int.
  bool CheckIntFields(const RawRecord& rec, std::initializer_list<int> ks) {
    for (const int k : ks) {
      if (rec.state[k] != FieldState::kOk || ToInt(rec.data[k])) continue;
      Warn(rec.first_line, rec.sat.ToString() + " record: field " + std::to_string(k) +
                               " out of integer range, record dropped");
      return false;
    }
    return true;
  }

  void Convert(const RawRecord& rec) {
    switch (rec.sat.system) {
      case GnssSystem::kGps:
      case GnssSystem::kQzss:
      case GnssSystem::kGalileo:
      case GnssSystem::kBeidou:
        ConvertKepler(rec);
        return;
      case GnssSystem::kGlonass:
        ConvertGlonass(rec);
        return;
      case GnssSystem::kSbas:
      case GnssSystem::kIrnss:
        return;  // not used by this library
    }
  }

  void ConvertKepler(const RawRecord& rec) {
    const GnssSystem sys = rec.sat.system;
    // Fields that are spares or carry nothing we use.
    std::vector<int> optional_fields;
    switch (sys) {
      case GnssSystem::kGps:
      case GnssSystem::kQzss:
        optional_fields = {20, 22, 28, 29, 30};  // L2 codes, L2 P flag, fit, spares
        break;
      case GnssSystem::kGalileo:
        optional_fields = {22, 28, 29, 30};
        break;
      default:                                   // BeiDou
        optional_fields = {20, 22, 28, 29, 30};  // spares, AODC
        break;
    }
    if (!CheckFields(rec, optional_fields)) return;
    if (!CheckIntFields(rec, {3, 21, 24})) return;
    if ((sys == GnssSystem::kGps || sys == GnssSystem::kQzss) && !CheckIntFields(rec, {26})) return;
    if (sys == GnssSystem::kGalileo && !CheckIntFields(rec, {20})) return;
    if (sys == GnssSystem::kBeidou && !CheckIntFields(rec, {28})) return;
    // Seconds of week far beyond any real value (RINEX uses 0.9999E+09 for an
    // unknown transmission time) would overflow the integer seconds of GnssTime.
    constexpr double kMaxSecondsOfWeek = 1e12;
    if (!(std::abs(rec.data[11]) <= kMaxSecondsOfWeek &&
          std::abs(rec.data[27]) <= kMaxSecondsOfWeek)) {
      Warn(rec.first_line, rec.sat.ToString() + " record: toe or transmission time out of range, " +
                               "record dropped");
      return;
    }
    const std::vector<double>& d = rec.data;

    KeplerEphemeris eph;
    eph.sat = rec.sat;
    eph.af0_s = d[0];
    eph.af1_sps = d[1];
    eph.af2_sps2 = d[2];
    eph.iode = static_cast<int>(d[3]);
    eph.crs_m = d[4];
    eph.delta_n_radps = d[5];
    eph.m0_rad = d[6];
    eph.cuc_rad = d[7];
    eph.e = d[8];
    eph.cus_rad = d[9];
    eph.sqrt_a_sqrtm = d[10];
    const double toe_s = d[11];
    eph.cic_rad = d[12];
    eph.omega0_rad = d[13];
    eph.cis_rad = d[14];
    eph.i0_rad = d[15];
    eph.crc_m = d[16];
    eph.omega_rad = d[17];
    eph.omega_dot_radps = d[18];
    eph.idot_radps = d[19];
    const int week = static_cast<int>(d[21]);
    eph.accuracy_m = d[23];
    eph.health = static_cast<int>(d[24]);
    eph.group_delay_s = {d[25], d[26]};
    const double tot_s = d[27];

    TimeScale scale = TimeScale::kGps;
    switch (sys) {
      case GnssSystem::kGps:
      case GnssSystem::kQzss:
        eph.type = sys == GnssSystem::kGps ? NavMessageType::kGpsLnav : NavMessageType::kQzssLnav;
        eph.group_delay_s = {d[25], 0.0};
        eph.iodc = static_cast<int>(d[26]);
        if (sys == GnssSystem::kGps) {
          eph.fit_interval_h = rec.state[28] == FieldState::kOk && d[28] > 0 ? d[28] : 4.0;
        } else {
          // QZSS carries a flag: 0 = 2 h, 1 = more than 2 h; some writers give hours.
          const double f = rec.state[28] == FieldState::kOk ? d[28] : 0.0;
          eph.fit_interval_h = f > 1.5 ? f : (f > 0.5 ? 4.0 : 2.0);
        }
        break;
      case GnssSystem::kGalileo: {
        eph.data_sources = static_cast<int>(d[20]);
        const bool inav = (eph.data_sources & 0x5) != 0;
        const bool fnav = (eph.data_sources & 0x2) != 0;
        if (inav == fnav) {
          Warn(rec.first_line, rec.sat.ToString() + " record: data sources " +
                                   std::to_string(eph.data_sources) +
                                   " name neither or both of I/NAV and F/NAV, dropped");
          return;
        }
        eph.type = inav ? NavMessageType::kGalileoInav : NavMessageType::kGalileoFnav;
        eph.fit_interval_h = 0.0;
        eph.iodc = eph.iode;
        // The RINEX 3 Galileo week is continuous with the GPS week.
        break;
      }
      case GnssSystem::kBeidou: {
        const int prn = rec.sat.prn;
        const bool geo = prn <= 5 || (prn >= 59 && prn <= 63);
        eph.type = geo ? NavMessageType::kBeidouD2 : NavMessageType::kBeidouD1;
        eph.iodc = rec.state[28] == FieldState::kOk ? static_cast<int>(d[28]) : 0;
        eph.fit_interval_h = 0.0;
        scale = TimeScale::kBeidou;
        break;
      }
      default:
        return;
    }
    eph.toc = GnssTime::FromCalendar(rec.epoch, scale);
    // Week and seconds refer to toe; keep toe and transmission within half a
    // week of toc so that files with an unadjusted week still read right.
    eph.toe = NearTo(GnssTime::FromWeekTow(week, toe_s, scale), eph.toc);
    eph.transmission_time = NearTo(GnssTime::FromWeekTow(week, tot_s, scale), eph.toc);
    nav_.kepler.push_back(eph);
  }

  static GnssTime NearTo(GnssTime t, const GnssTime& ref) {
    const double dt = t - ref;
    if (dt > 0.5 * kSecondsPerWeek) t += -kSecondsPerWeek;
    if (dt < -0.5 * kSecondsPerWeek) t += kSecondsPerWeek;
    return t;
  }

  void ConvertGlonass(const RawRecord& rec) {
    // tk (2) and age of information (14), and the RINEX 3.05 fifth line, are not used.
    std::vector<int> optional_fields = {2, 14};
    for (int k = 15; k < static_cast<int>(rec.data.size()); ++k) optional_fields.push_back(k);
    if (!CheckFields(rec, optional_fields)) return;
    if (!CheckIntFields(rec, {6, 10})) return;
    const std::vector<double>& d = rec.data;
    GlonassEphemeris eph;
    eph.sat = rec.sat;
    eph.toe = GnssTime::FromCalendar(rec.epoch, TimeScale::kUtc);
    eph.tau_n_s = -d[0];  // RINEX gives -TauN
    eph.gamma_n = d[1];
    eph.position_m = {d[3] * 1e3, d[7] * 1e3, d[11] * 1e3};
    eph.velocity_mps = {d[4] * 1e3, d[8] * 1e3, d[12] * 1e3};
    eph.acceleration_mps2 = {d[5] * 1e3, d[9] * 1e3, d[13] * 1e3};
    eph.health = static_cast<int>(d[6]);
    eph.frequency_k = static_cast<int>(d[10]);
    nav_.glonass.push_back(eph);
  }

  std::string path_;
  WarningLog* warnings_;
  RinexNavLimits limits_;
  TextLineReader lines_;
  std::string pushed_back_;
  long pushed_back_line_ = 0;
  bool has_pushed_back_ = false;
  long unusable_in_a_row_ = 0;
  double version_ = 0;
  GnssSystem rinex2_system_ = GnssSystem::kGps;
  NavData nav_;
};

}  // namespace

NavData ReadRinexNav(const std::string& path, WarningLog* warnings) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ParseError(path, 0, "is a directory, not a navigation file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot open navigation file");
  return ReadRinexNav(in, path, warnings);
}

NavData ReadRinexNav(std::istream& in, const std::string& name, WarningLog* warnings,
                     const RinexNavLimits& limits) {
  return NavParser(&in, name, warnings, limits).Run();
}

}  // namespace dualheading::io
