// SatId: a satellite as system + PRN/slot, with RINEX 3 "G05" text form.
#pragma once

#include <compare>
#include <optional>
#include <string>
#include <string_view>

namespace dualheading::io {

enum class GnssSystem : char {
  kGps = 'G',
  kGlonass = 'R',
  kGalileo = 'E',
  kBeidou = 'C',
  kQzss = 'J',
  kSbas = 'S',
  kIrnss = 'I',
};

// The RINEX system letter and a readable name ("GPS", "Galileo", ...).
char SystemLetter(GnssSystem system);
std::string SystemName(GnssSystem system);
std::optional<GnssSystem> SystemFromLetter(char letter);

struct SatId {
  GnssSystem system = GnssSystem::kGps;
  int prn = 0;  // PRN, GLONASS slot, or SBAS PRN - 100 as RINEX writes it

  // Parses "G05", "G 5" and, for RINEX 2 files, " 5" (blank system = GPS).
  static std::optional<SatId> Parse(std::string_view text);
  std::string ToString() const;  // "G05"

  auto operator<=>(const SatId&) const = default;
  bool operator==(const SatId&) const = default;
};

struct SatIdHash {
  std::size_t operator()(const SatId& s) const {
    return static_cast<std::size_t>(static_cast<unsigned char>(s.system)) * 1000u +
           static_cast<std::size_t>(s.prn);
  }
};

}  // namespace dualheading::io
