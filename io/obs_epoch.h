// ObsEpoch: one receiver's observations at one epoch, format independent.
// Missing values are NaN, never zero.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "dualheading/io/gnss_time.h"
#include "dualheading/io/sat_id.h"
#include "dualheading/io/signal.h"

namespace dualheading::io {

inline constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

// Loss-of-lock indicator bits (RINEX): bit 0 = slip possible since the last
// epoch, bit 1 = half-cycle ambiguity possible (RINEX 3: "half-cycle
// ambiguity/slip"), bit 2 = BOC tracking / anti-spoofing.
inline constexpr std::uint8_t kLliSlip = 0x1;
inline constexpr std::uint8_t kLliHalfCycle = 0x2;
inline constexpr std::uint8_t kLliAntiSpoofing = 0x4;

struct SignalObs {
  Signal signal;
  double pseudorange_m = kMissing;
  double phase_cycles = kMissing;  // sign of the pseudorange (RINEX)
  double doppler_hz = kMissing;    // D = -range rate / wavelength
  double snr_dbhz = kMissing;
  std::uint8_t phase_lli = 0;        // LLI bits of the phase observation
  std::uint8_t signal_strength = 0;  // RINEX signal-strength digit 1..9, 0 = unknown
  // Seconds of continuous phase tracking when the format reports it (UBX
  // lock time); NaN otherwise.
  double lock_time_s = kMissing;

  bool HasPhase() const { return phase_cycles == phase_cycles; }
  bool HasPseudorange() const { return pseudorange_m == pseudorange_m; }
  bool HasDoppler() const { return doppler_hz == doppler_hz; }
};

struct SatObs {
  SatId sat;
  int glonass_k = 0;  // GLONASS frequency channel, from the header's slot list
  std::vector<SignalObs> signals;

  const SignalObs* Find(Signal s) const {
    for (const auto& o : signals)
      if (o.signal == s) return &o;
    return nullptr;
  }
};

// RINEX epoch flags: 0 ok, 1 power failure since previous epoch, 2-5 events,
// 6 cycle-slip records.
struct ObsEpoch {
  GnssTime time;  // receiver time tag (GPST)
  int flag = 0;
  double receiver_clock_offset_s = kMissing;  // as reported by the file, if any
  std::vector<SatObs> sats;

  const SatObs* Find(const SatId& id) const {
    for (const auto& s : sats)
      if (s.sat == id) return &s;
    return nullptr;
  }
};

}  // namespace dualheading::io
