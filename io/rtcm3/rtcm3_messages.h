// RTCM 10403.x message payload decoding (bit fields and the transport layer's
// CRC-24Q are io/nav_message/): Multiple Signal Messages (MSM4..MSM7 of GPS,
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
