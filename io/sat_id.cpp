// SatId parsing and printing.
#include "dualheading/io/sat_id.h"

#include <cctype>
#include <cstdio>

namespace dualheading::io {

char SystemLetter(GnssSystem system) { return static_cast<char>(system); }

std::string SystemName(GnssSystem system) {
  switch (system) {
    case GnssSystem::kGps:
      return "GPS";
    case GnssSystem::kGlonass:
      return "GLONASS";
    case GnssSystem::kGalileo:
      return "Galileo";
    case GnssSystem::kBeidou:
      return "BeiDou";
    case GnssSystem::kQzss:
      return "QZSS";
    case GnssSystem::kSbas:
      return "SBAS";
    case GnssSystem::kIrnss:
      return "NavIC";
  }
  return "?";
}

std::optional<GnssSystem> SystemFromLetter(char letter) {
  switch (letter) {
    case 'G':
    case ' ':
      return GnssSystem::kGps;
    case 'R':
      return GnssSystem::kGlonass;
    case 'E':
      return GnssSystem::kGalileo;
    case 'C':
      return GnssSystem::kBeidou;
    case 'J':
      return GnssSystem::kQzss;
    case 'S':
      return GnssSystem::kSbas;
    case 'I':
      return GnssSystem::kIrnss;
    default:
      return std::nullopt;
  }
}

std::optional<SatId> SatId::Parse(std::string_view text) {
  if (text.size() < 2 || text.size() > 3) return std::nullopt;
  if (text.size() == 2) {  // RINEX 2 may write " 5" or "05" without a letter
    if (!std::isdigit(static_cast<unsigned char>(text[1]))) return std::nullopt;
  }
  char letter = text.size() == 3 ? text[0] : ' ';
  std::string_view digits = text.size() == 3 ? text.substr(1) : text;
  const auto system = SystemFromLetter(letter);
  if (!system) return std::nullopt;
  int prn = 0;
  bool any = false;
  for (char c : digits) {
    if (c == ' ' && !any) continue;
    if (!std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
    prn = prn * 10 + (c - '0');
    any = true;
  }
  if (!any || prn <= 0) return std::nullopt;
  return SatId{*system, prn};
}

std::string SatId::ToString() const {
  char buf[8];
  std::snprintf(buf, sizeof(buf), "%c%02d", SystemLetter(system), prn % 100);
  return buf;
}

}  // namespace dualheading::io
