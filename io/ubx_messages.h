// Decoders for the u-blox UBX messages a dual-antenna heading setup logs
// (u-blox F9 HPG interface description): RXM-RAWX raw measurements into
// ObsEpoch (with loss-of-lock bits from trkStat and lock time), RXM-SFRBX
// broadcast subframes into ephemerides (GPS LNAV subframes 1-3, Galileo I/NAV
// word types 1-5, BeiDou D1 subframes 1-3), NAV-PVT and NAV-RELPOSNED.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/gnss_time.h"
#include "io/nav_data.h"
#include "io/obs_epoch.h"
#include "io/sat_id.h"
#include "io/signal.h"

namespace dualheading::io {

// UBX class / id pairs used here.
inline constexpr std::uint8_t kUbxClassNav = 0x01;
inline constexpr std::uint8_t kUbxClassRxm = 0x02;
inline constexpr std::uint8_t kUbxIdNavPvt = 0x07;
inline constexpr std::uint8_t kUbxIdNavRelPosNed = 0x3C;
inline constexpr std::uint8_t kUbxIdRxmSfrbx = 0x13;
inline constexpr std::uint8_t kUbxIdRxmRawx = 0x15;

// u-blox gnssId/svId -> SatId (GPS 0, SBAS 1, Galileo 2, BeiDou 3, QZSS 5,
// GLONASS 6, NavIC 7). nullopt for IMES, unknown GLONASS slots (svId 255) and
// ids out of range.
std::optional<SatId> UbxSatId(int gnss_id, int sv_id);
// u-blox gnssId/sigId -> RINEX 3 signal (GPS L1C/A 1C, L2CL 2L, L2CM 2S,
// L5I/Q 5I/5Q; Galileo E1C/B 1C/1B, E5aI/Q 5I/5Q, E5bI/Q 7I/7Q; BeiDou B1I
// D1/D2 2I, B2I 7I, B1C 1P, B2a 5P; QZSS L1C/A 1C, L1S 1Z, L2CM/L 2S/2L,
// L5I/Q 5I/5Q; GLONASS L1OF 1C, L2OF 2C; SBAS L1 1C; NavIC L5A 5A).
std::optional<Signal> UbxSignal(int gnss_id, int sig_id);

// One RXM-RAWX measurement as the receiver reports it.
struct UbxRawxMeasurement {
  int gnss_id = 0, sv_id = 0, sig_id = 0, freq_id = 0;
  double pseudorange_m = 0.0;
  double phase_cycles = 0.0;
  double doppler_hz = 0.0;
  double cno_dbhz = 0.0;
  double lock_time_s = 0.0;  // locktime, ms in the message, saturates at 64.5 s
  bool pr_valid = false;
  bool cp_valid = false;
  bool half_cycle_valid = false;       // trkStat bit 2: half-cycle ambiguity resolved
  bool half_cycle_subtracted = false;  // trkStat bit 3: half cycle subtracted from phase
  double pr_std_m = 0.0;               // 0.01 * 2^n m
  double cp_std_cycles = 0.0;          // 0.004 * n cycles
};

struct UbxRawx {
  double rcv_tow_s = 0.0;
  int week = 0;
  int leap_s = 0;
  bool leap_valid = false;   // recStat bit 0
  bool clock_reset = false;  // recStat bit 1
  int version = 0;
  GnssTime time;  // rcvTow/week on GPST
  std::vector<UbxRawxMeasurement> measurements;
};

// Decodes an RXM-RAWX payload; false (with `error`) if its length does not
// match numMeas.
bool DecodeRawx(const std::uint8_t* payload, std::size_t length, UbxRawx* out, std::string* error);

// Turns successive RAWX messages into ObsEpochs and keeps, per signal, the
// previous lock time so that a reset of the lock counter sets the slip bit.
class RawxEpochBuilder {
 public:
  struct Options {
    // Phases reported with a larger cpStdev are dropped (NaN). The default
    // keeps everything the receiver marks cpValid; RTKLIB uses 0.02 cycles
    // (cpStdev index 5), which drops about half of a moving F9P's phases.
    double max_phase_std_cycles = 1.0;
  };
  RawxEpochBuilder() = default;
  explicit RawxEpochBuilder(const Options& options) : options_(options) {}
  struct Summary {
    std::size_t unknown_signals = 0;       // measurements with an unmapped gnssId/sigId
    std::size_t slips_flagged = 0;         // phase observations given kLliSlip
    std::size_t noisy_phases_dropped = 0;  // above Options::max_phase_std_cycles
  };
  // Phase LLI: kLliSlip when the signal was not tracked with phase in the
  // previous epoch, its lock time decreased, it is shorter than the time since
  // the previous epoch, or the receiver reset its clock; kLliHalfCycle while
  // the half-cycle ambiguity is unresolved (trkStat halfCyc == 0).
  // Pseudorange / phase are NaN when prValid / cpValid are clear.
  void Build(const UbxRawx& rawx, ObsEpoch* epoch);
  const Summary& summary() const { return summary_; }

 private:
  struct Lock {
    double lock_time_s;
    GnssTime time;
  };
  Options options_;
  std::map<std::pair<SatId, Signal>, Lock> previous_;
  std::optional<GnssTime> previous_time_;
  Summary summary_;
};

// NAV-PVT: the receiver's own navigation solution.
struct UbxNavPvt {
  std::uint32_t itow_ms = 0;
  GnssTime time;     // itow on GPST; the week comes from the reader's last RAWX (or UTC date)
  int fix_type = 0;  // 0 none, 2 2D, 3 3D, 4 GNSS+DR, 5 time only
  bool gnss_fix_ok = false;
  int carr_soln = 0;  // 0 none, 1 float, 2 fixed
  int num_sv = 0;
  double lat_deg = 0, lon_deg = 0, height_m = 0;  // WGS84 ellipsoidal height
  double h_acc_m = 0, v_acc_m = 0;
  double vel_ned_mps[3] = {0, 0, 0};
};
bool DecodeNavPvt(const std::uint8_t* payload, std::size_t length, UbxNavPvt* out);

// NAV-RELPOSNED: the F9P moving-base baseline and heading (versions 0 and 1).
struct UbxRelPosNed {
  int version = 0;
  std::uint32_t itow_ms = 0;
  GnssTime time;  // iTOW on GPST with the week of the reader's last RAWX
  int ref_station_id = 0;
  double rel_pos_ned_m[3] = {0, 0, 0};  // cm part + 0.1 mm high-precision part
  double rel_pos_length_m = 0;          // version 1 only
  double rel_pos_heading_deg = 0;       // version 1 only
  double acc_ned_m[3] = {0, 0, 0};
  double acc_length_m = 0;
  double acc_heading_deg = 0;
  bool gnss_fix_ok = false;
  bool diff_soln = false;
  bool rel_pos_valid = false;
  int carr_soln = 0;  // 0 none, 1 float, 2 fixed
  bool is_moving = false;
  bool rel_pos_heading_valid = false;  // version 1 only
};
bool DecodeRelPosNed(const std::uint8_t* payload, std::size_t length, UbxRelPosNed* out);

// Collects RXM-SFRBX subframes per satellite and emits each ephemeris once:
// GPS LNAV when subframes 1-3 share one IODE (IODC low byte), Galileo I/NAV
// when word types 1-4 share one IODnav and a word type 5 was seen, BeiDou D1
// (non-GEO) when subframes 1-3 are from the same toe. A satellite's record is
// emitted again only when its IODE (Galileo IODnav, BeiDou toe/AODE) changes,
// so a multi-hour log grows the store by one record per upload, not per
// broadcast. Memory is bounded by the number of satellites.
class UbxNavDecoder {
 public:
  struct Summary {
    std::size_t gps_subframes = 0, galileo_words = 0, beidou_subframes = 0;
    std::size_t galileo_crc_failures = 0;  // I/NAV pages with a bad CRC-24Q
    std::size_t bad_frames = 0;            // wrong preamble, even/odd order, size
    std::size_t ignored = 0;               // other systems / signals / pages
    std::size_t ephemerides = 0;           // records emitted
  };

  // Week reference (GPST) for the 10-bit GPS week; the reader sets it from RAWX.
  void SetReferenceTime(const GnssTime& t) { reference_ = t; }
  // Decodes one SFRBX payload; malformed ones are counted, never thrown.
  void Add(const std::uint8_t* payload, std::size_t length);
  // Moves the ephemerides completed since the last call into `out`.
  void Drain(NavData* out);
  const Summary& summary() const { return summary_; }

 private:
  struct GpsState {
    std::array<std::array<std::uint8_t, 30>, 3> subframe{};  // 240 data bits each
    std::array<bool, 3> have{};
    int last_iode = -1;
    double last_toe_s = -1;
  };
  struct GalState {
    std::array<std::array<std::uint8_t, 16>, 6> word{};  // word types 0-5, 128 bits
    std::array<bool, 6> have{};
    int last_iod = -1;
    double last_toe_s = -1;
  };
  struct BdsState {
    std::array<std::array<std::uint8_t, 28>, 3> subframe{};  // 224 information bits
    std::array<bool, 3> have{};
    int last_aode = -1;
    double last_toe_s = -1;
  };
  void AddGps(const SatId& sat, const std::uint32_t* words, int n);
  void AddGalileo(const SatId& sat, int sig_id, const std::uint32_t* words, int n);
  void AddBeidou(const SatId& sat, const std::uint32_t* words, int n);

  std::optional<GnssTime> reference_;
  std::map<SatId, GpsState> gps_;
  std::map<SatId, GalState> gal_;
  std::map<SatId, BdsState> bds_;
  std::vector<KeplerEphemeris> pending_;
  Summary summary_;
};

}  // namespace dualheading::io
