// UBX log writing, the inverse of io/ubx/ubx_reader.h: frames with the Fletcher
// checksum, RXM-RAWX from ObsEpochs (trkStat and lock time consistent with
// the loss-of-lock bits), and RXM-SFRBX navigation pages encoded from
// broadcast ephemerides with their parity: GPS LNAV subframes 1-3 (and the
// Klobuchar page of subframe 4), Galileo
// I/NAV word types 0-6, BeiDou D1 subframes 1-3 (MEO/IGSO) or D2 subframe 1
// pages 1-10 (GEO), GLONASS strings 1-4. `dualheading simulate --ubx` uses it
// to write a receiver pair as a u-blox F9 would log it.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "dualheading/io/gnss_time.h"
#include "dualheading/io/nav_data.h"
#include "dualheading/io/obs_epoch.h"

namespace dualheading::io {

// Sync, class, id, length, payload and checksum of one UBX frame.
std::vector<std::uint8_t> EncodeUbxFrame(std::uint8_t msg_class, std::uint8_t msg_id,
                                         const std::vector<std::uint8_t>& payload);

// RXM-SFRBX payloads (one per subframe, page, word or string, in broadcast
// order) of ephemeris `e` as broadcast in the navigation frame containing `t`
// (GPST). Values are rounded to the message's resolution. Empty for systems
// or message types that have no UBX encoding here (QZSS, Galileo F/NAV).
std::vector<std::vector<std::uint8_t>> EncodeSfrbx(const KeplerEphemeris& e, const GnssTime& t);
std::vector<std::vector<std::uint8_t>> EncodeSfrbx(const GlonassEphemeris& e, const GnssTime& t);
// GPS LNAV subframe 4 page 18 with the Klobuchar parameters, as broadcast by
// satellite `prn` around `t` (the UTC fields are left zero).
std::vector<std::uint8_t> EncodeGpsIonosphereSfrbx(const KlobucharParams& k, int prn,
                                                   const GnssTime& t);

// Turns successive ObsEpochs into RXM-RAWX payloads. Lock time restarts at 0
// where the phase carries kLliSlip or reappears, and counts the time since
// then (ms, saturating at 64.5 s); trkStat has halfCyc clear where the phase
// carries kLliHalfCycle. The reader thus rebuilds the same LLI bits.
class RawxEncoder {
 public:
  struct Summary {
    std::size_t measurements = 0;
    std::size_t unmapped_signals = 0;  // signals RAWX has no sigId for (GPS L2W, ...)
    std::size_t truncated_epochs = 0;  // epochs with more than 255 measurements
  };
  std::vector<std::uint8_t> Encode(const ObsEpoch& epoch);
  const Summary& summary() const { return summary_; }

 private:
  std::map<std::pair<SatId, Signal>, GnssTime> lock_start_;
  Summary summary_;
};

// Writes a UBX log file. Throws ParseError (line 0) when the file cannot be
// created or written.
class UbxWriter {
 public:
  explicit UbxWriter(const std::string& path);
  ~UbxWriter();
  UbxWriter(const UbxWriter&) = delete;
  UbxWriter& operator=(const UbxWriter&) = delete;

  void WriteEpoch(const ObsEpoch& epoch);  // one RXM-RAWX
  // The SFRBX pages of one ephemeris broadcast around `t`; false (nothing
  // written) when the record has no UBX encoding.
  bool WriteEphemeris(const KeplerEphemeris& e, const GnssTime& t);
  bool WriteEphemeris(const GlonassEphemeris& e, const GnssTime& t);
  void WriteIonosphere(const KlobucharParams& k, int gps_prn, const GnssTime& t);
  void WriteFrame(std::uint8_t msg_class, std::uint8_t msg_id,
                  const std::vector<std::uint8_t>& payload);
  void Close();

  const RawxEncoder::Summary& rawx_summary() const { return rawx_.summary(); }
  std::size_t frames() const { return frames_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  RawxEncoder rawx_;
  std::size_t frames_ = 0;
};

}  // namespace dualheading::io
