// Carrier frequencies per system and RINEX 3 band digit.
#include "dualheading/io/signal.h"

#include "dualheading/io/constants.h"

namespace dualheading::io {

std::optional<double> CarrierFrequency_hz(GnssSystem system, char band, int glonass_k) {
  switch (system) {
    case GnssSystem::kGps:
    case GnssSystem::kQzss:
    case GnssSystem::kSbas:
      if (band == '1') return kFreqGpsL1_hz;
      if (band == '2') return kFreqGpsL2_hz;
      if (band == '5') return kFreqGpsL5_hz;
      if (band == '6' && system == GnssSystem::kQzss) return kFreqGalE6_hz;
      return std::nullopt;
    case GnssSystem::kGalileo:
      if (band == '1') return kFreqGpsL1_hz;
      if (band == '5') return kFreqGpsL5_hz;
      if (band == '7') return kFreqGalE5b_hz;
      if (band == '8') return kFreqGalE5_hz;
      if (band == '6') return kFreqGalE6_hz;
      return std::nullopt;
    case GnssSystem::kBeidou:
      // RINEX 3.02+ codes B1I as band 2 (3.01 used 1); B1C and B2a are 1 and 5.
      if (band == '2') return kFreqBdsB1I_hz;
      if (band == '1') return kFreqGpsL1_hz;
      if (band == '5') return kFreqGpsL5_hz;
      if (band == '7') return kFreqGalE5b_hz;
      if (band == '8') return kFreqGalE5_hz;
      if (band == '6') return kFreqBdsB3I_hz;
      return std::nullopt;
    case GnssSystem::kGlonass:
      if (band == '1') return kFreqGloG1_hz + glonass_k * kFreqGloG1Step_hz;
      if (band == '2') return kFreqGloG2_hz + glonass_k * kFreqGloG2Step_hz;
      if (band == '3') return kFreqGloG3_hz;
      return std::nullopt;
    case GnssSystem::kIrnss:
      if (band == '5') return kFreqGpsL5_hz;
      return std::nullopt;
  }
  return std::nullopt;
}

std::optional<double> Wavelength_m(GnssSystem system, char band, int glonass_k) {
  const auto f = CarrierFrequency_hz(system, band, glonass_k);
  if (!f) return std::nullopt;
  return kSpeedOfLight_mps / *f;
}

}  // namespace dualheading::io
