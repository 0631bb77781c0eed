// Signal: a tracked signal as RINEX 3 band digit + attribute letter ("1C",
// "2W", "7I"), and its carrier frequency per system.
#pragma once

#include <optional>
#include <string>

#include "dualheading/io/sat_id.h"

namespace dualheading::io {

struct Signal {
  char band = '1';       // RINEX 3 frequency digit: 1 2 5 6 7 8
  char attribute = 'C';  // tracking mode / channel: C W L Q I X P ...

  std::string ToString() const { return std::string{band, attribute}; }
  auto operator<=>(const Signal&) const = default;
  bool operator==(const Signal&) const = default;
};

// Carrier frequency [Hz] of `band` for `system`; for GLONASS FDMA bands the
// channel number `glonass_k` (-7..+6) is needed. nullopt if not defined.
std::optional<double> CarrierFrequency_hz(GnssSystem system, char band, int glonass_k = 0);
// Wavelength [m] = c / f, or nullopt.
std::optional<double> Wavelength_m(GnssSystem system, char band, int glonass_k = 0);

}  // namespace dualheading::io
