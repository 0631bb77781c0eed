// Format detection by content and the matching reader.
#include "dualheading/io/obs_source_factory.h"

#include <fstream>

#include "dualheading/io/rinex/rinex_obs_reader.h"
#include "dualheading/io/rtcm3/rtcm3_reader.h"
#include "dualheading/io/ubx/ubx_reader.h"

namespace dualheading::io {

const char* ObsFormatName(ObsFormat format) {
  switch (format) {
    case ObsFormat::kRinex:
      return "RINEX";
    case ObsFormat::kUbx:
      return "UBX";
    case ObsFormat::kRtcm3:
      return "RTCM 3";
    case ObsFormat::kUnknown:
      break;
  }
  return "unknown";
}

ObsFormat DetectObsFormatFromHead(std::string_view head) {
  // RINEX: the first line carries the label in columns 61-80.
  const auto eol = head.find('\n');
  if (eol != std::string_view::npos &&
      head.substr(0, eol).find("RINEX VERSION / TYPE") != std::string_view::npos)
    return ObsFormat::kRinex;
  // Binary formats may follow text (NMEA, comments): look for their sync.
  for (std::size_t i = 0; i + 1 < head.size(); ++i) {
    const auto c0 = static_cast<unsigned char>(head[i]);
    const auto c1 = static_cast<unsigned char>(head[i + 1]);
    if (c0 == 0xB5 && c1 == 0x62) return ObsFormat::kUbx;
    if (c0 == 0xD3 && (c1 & 0xFC) == 0) return ObsFormat::kRtcm3;
  }
  return ObsFormat::kUnknown;
}

ObsFormat DetectObsFormat(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot open file");
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return DetectObsFormatFromHead(head);
}

std::unique_ptr<ObsSource> OpenObsSource(const std::string& path, WarningLog* warnings) {
  switch (DetectObsFormat(path)) {
    case ObsFormat::kRinex:
      return std::make_unique<RinexObsReader>(path, warnings);
    case ObsFormat::kRtcm3:
      return std::make_unique<Rtcm3Reader>(path, warnings);
    case ObsFormat::kUbx:
      return std::make_unique<UbxReader>(path, warnings);
    case ObsFormat::kUnknown:
      break;
  }
  throw ParseError(path, 0, "not a supported observation format (RINEX 2/3, UBX, RTCM 3)");
}

}  // namespace dualheading::io
