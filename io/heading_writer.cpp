// HeadingWriter: fixed-precision CSV and JSON lines.
#include "io/heading_writer.h"

#include <cmath>

#include "io/diagnostics.h"

namespace dualheading::io {
namespace {

// JSON has no NaN: solution fields of a `none` epoch are written as null.
std::string JsonNumber(double v, int decimals) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

std::string CsvNumber(double v, int decimals) {
  if (!std::isfinite(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

}  // namespace

HeadingWriter::HeadingWriter(const std::string& path, HeadingFormat format) : format_(format) {
  if (path == "-") {
    file_ = stdout;
  } else {
    file_ = std::fopen(path.c_str(), "w");
    owns_ = true;
    if (file_ == nullptr) throw ParseError(path, 0, "cannot open for writing");
  }
  if (format_ == HeadingFormat::kCsv) std::fprintf(file_, "%s\n", HeadingCsv::kHeader);
}

HeadingWriter::~HeadingWriter() {
  if (owns_ && file_ != nullptr) std::fclose(file_);
}

std::string HeadingWriter::Format(const HeadingRecord& r, HeadingFormat format) {
  const bool csv = format == HeadingFormat::kCsv;
  auto num = [csv](double v, int d) { return csv ? CsvNumber(v, d) : JsonNumber(v, d); };
  const std::string status = HeadingStatusName(r.status);
  const std::string fields[] = {std::to_string(r.gps_week),
                                num(r.tow_s, 3),
                                status,
                                num(r.heading_deg, 4),
                                num(r.pitch_deg, 4),
                                num(r.sigma_heading_deg, 4),
                                num(r.sigma_pitch_deg, 4),
                                num(r.baseline_e_m, 4),
                                num(r.baseline_n_m, 4),
                                num(r.baseline_u_m, 4),
                                num(r.length_m, 4),
                                std::to_string(r.num_sats),
                                num(r.ratio, 2)};
  static const char* kNames[] = {
      "gps_week",          "tow_s",           "status",       "heading_deg",  "pitch_deg",
      "sigma_heading_deg", "sigma_pitch_deg", "baseline_e_m", "baseline_n_m", "baseline_u_m",
      "length_m",          "num_sats",        "ratio"};
  std::string out = csv ? "" : "{";
  for (int i = 0; i < 13; ++i) {
    if (i > 0) out += ",";
    if (csv) {
      out += fields[i];
    } else {
      out += '"';
      out += kNames[i];
      out += "\":";
      const bool quoted = i == 2;  // status is the one string field
      if (quoted) out += '"';
      out += fields[i];
      if (quoted) out += '"';
    }
  }
  if (!csv) out += "}";
  return out;
}

void HeadingWriter::Write(const HeadingRecord& record) {
  std::fprintf(file_, "%s\n", Format(record, format_).c_str());
  std::fflush(file_);
}

}  // namespace dualheading::io
