// RTCM 10403.x message payload decoding: a big-endian bit reader, the CRC-24Q
// of the transport layer, Multiple Signal Messages (MSM4..MSM7 of GPS,
// GLONASS, Galileo, QZSS, BeiDou), broadcast ephemerides (1019, 1020, 1042,
// 1044, 1045, 1046) and the station position (1005/1006). Field numbers
// (DFnnn) refer to the RTCM standard's data field table.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "dualheading/io/gnss_time.h"
#include "dualheading/io/nav_data.h"
#include "dualheading/io/sat_id.h"
#include "dualheading/io/signal.h"

namespace dualheading::io {

// Reads unsigned, two's-complement and sign-magnitude integers of up to 64
// bits, most significant bit first. Reading past the end sets overrun() and
// yields zeros, so a decoder checks once at the end instead of per field.
class BitReader {
 public:
  BitReader(const std::uint8_t* data, std::size_t size_bytes)
      : data_(data), size_bits_(size_bytes * 8) {}
  std::uint64_t U(int bits);
  std::int64_t S(int bits);   // two's complement
  std::int64_t SM(int bits);  // sign-magnitude (GLONASS fields): MSB is the sign
  void Skip(int bits) { pos_ += static_cast<std::size_t>(bits); }
  std::size_t position_bits() const { return pos_; }
  bool overrun() const { return pos_ > size_bits_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_bits_;
  std::size_t pos_ = 0;
};

// CRC-24Q (generator 0x1864CFB, initial value 0) over `size` bytes, as the
// RTCM 3 transport layer computes it over preamble, length and payload.
std::uint32_t Crc24q(const std::uint8_t* data, std::size_t size);
// CRC-24Q algebra for O(1) checks of any byte range: with running values
// P[k] = CRC of the first k bytes (Crc24qExtend byte by byte from 0), the
// CRC of bytes [s, e) is P[e] ^ Crc24qShift(P[s], e - s), since the CRC is
// linear with zero start and no final xor. Crc24qShift(crc, n) is
// crc * x^(8n) mod the generator, n <= kCrc24qMaxShiftBytes.
inline constexpr std::size_t kCrc24qMaxShiftBytes = 1029;
std::uint32_t Crc24qExtend(std::uint32_t crc, std::uint8_t byte);
std::uint32_t Crc24qShift(std::uint32_t crc, std::size_t bytes);

// DF002 of a payload; 0 if shorter than 12 bits.
int RtcmMessageNumber(const std::uint8_t* payload, std::size_t size);

// RINEX signal of an MSM signal ID (1..32) per the RTCM MSM signal tables of
// `system`; nullopt for reserved IDs.
std::optional<Signal> MsmSignal(GnssSystem system, int signal_id);

// MSM lock time indicators to the minimum lock time [ms]: DF402 (MSM4/5,
// 4 bits) and DF407 (MSM6/7, 10 bits). MsmLockTimeUpper_ms gives the largest
// lock time an indicator allows (infinity for the top value).
double MsmLockTimeMin_ms(int indicator, bool extended);
double MsmLockTimeUpper_ms(int indicator, bool extended);

struct MsmCell {
  int signal_id = 0;  // 1..32 (RTCM table row)
  // Ranges [ms of light travel]; NaN when the field holds its invalid value.
  double pseudorange_ms = std::numeric_limits<double>::quiet_NaN();
  double phaserange_ms = std::numeric_limits<double>::quiet_NaN();
  double phaserange_rate_mps = std::numeric_limits<double>::quiet_NaN();  // MSM5/7
  int lock_indicator = 0;                                                 // DF402 or DF407 as sent
  bool half_cycle = false;  // DF420: half-cycle ambiguity unresolved
  double cnr_dbhz = std::numeric_limits<double>::quiet_NaN();  // NaN if 0 (not computed)
};

struct MsmSatellite {
  int sat_id = 0;  // 1..64 (PRN; GLONASS slot; QZSS: PRN - 192; SBAS: PRN - 119)
  // Extended satellite info (MSM5/7); for GLONASS the frequency channel + 7
  // (0..13 valid). -1 when absent.
  int extended_info = -1;
  std::vector<MsmCell> cells;
};

struct MsmMessage {
  int message_number = 0;
  int msm_type = 0;  // 4..7 (1, 2, 3 are not decoded)
  GnssSystem system = GnssSystem::kGps;
  int station_id = 0;
  // Epoch time as sent: GPS/QZSS/Galileo/BeiDou time of week in their own
  // scale [ms]; GLONASS time of day in UTC(SU) + 3 h [ms] plus day of week
  // (0 = Sunday, 7 = unknown).
  std::uint32_t epoch_ms = 0;
  int glonass_day_of_week = 7;
  bool multiple_message = false;  // DF393: more MSMs of this epoch follow
  int iods = 0;
  std::vector<MsmSatellite> sats;
};

// Decodes MSM4..MSM7 of 1071..1127 (GPS, GLONASS, Galileo, SBAS, QZSS,
// BeiDou). Returns nullopt and sets `error` for other messages, an oversized
// cell mask or a payload too short for its masks.
std::optional<MsmMessage> DecodeMsm(const std::uint8_t* payload, std::size_t size,
                                    std::string* error);

// Ephemeris messages. `reference` is a GPST instant within a few days of the
// message (resolves the 10-bit GPS/QZSS week and the GLONASS day); it also
// becomes the record's transmission time, which RTCM does not carry.
std::optional<KeplerEphemeris> DecodeKeplerEphemeris(const std::uint8_t* payload, std::size_t size,
                                                     const GnssTime& reference, std::string* error);
std::optional<GlonassEphemeris> DecodeGlonassEphemeris(const std::uint8_t* payload,
                                                       std::size_t size, const GnssTime& reference,
                                                       std::string* error);

// Full week in GPS weeks of an ephemeris message without needing a
// reference: 1042 (13-bit BDT week), 1045/1046 (12-bit GST week). 1019 and
// 1044 give their 10-bit week in [0, 1024). nullopt for other messages.
std::optional<int> EphemerisWeek(const std::uint8_t* payload, std::size_t size, bool* full_week);

// 1005 / 1006 stationary reference station ARP.
struct StationPosition {
  int station_id = 0;
  Eigen::Vector3d arp_ecef_m = Eigen::Vector3d::Zero();
  double antenna_height_m = 0.0;  // 1006 only
};
std::optional<StationPosition> DecodeStationPosition(const std::uint8_t* payload, std::size_t size,
                                                     std::string* error);

}  // namespace dualheading::io
