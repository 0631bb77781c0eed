// Rtcm3Reader: streaming reader for RTCM 3 logs (transport frames 0xD3 with
// 10-bit length and CRC-24Q). Assembles MSM4..MSM7 messages of all systems
// into one ObsEpoch per epoch and hands decoded broadcast ephemerides over
// through DrainNavData. Rtcm3Framer is the transport layer alone.
//
// Week ambiguity: MSM epoch times carry only the time of week (GLONASS: day
// of week and time of day), and the GPS/QZSS ephemeris week has 10 bits. The
// reader therefore needs a reference time: Options::approximate_time if set
// (within +-3.5 days), else it scans ahead for the first ephemeris message:
// 1042 (BeiDou) or 1045/1046 (Galileo) carry an unambiguous week; a 1019 /
// 1044 week (mod 1024) is placed in [gps_week_window_start,
// gps_week_window_start + 1024). After the first epoch each time tag is
// resolved against the previous one, so week rollovers inside the stream are
// handled.
#pragma once

#include <cstdint>
#include <deque>
#include <fstream>
#include <istream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dualheading/io/diagnostics.h"
#include "dualheading/io/obs_source.h"
#include "dualheading/io/rtcm3/rtcm3_messages.h"

namespace dualheading::io {

// Splits a byte stream into RTCM 3 frames. Bytes outside frames (NMEA,
// other protocols, noise) are skipped and counted; a frame with a bad CRC or
// cut off at the end is a counted warning naming its byte offset, and the
// search resumes one byte after its preamble. Each candidate's CRC comes
// from running values in O(1), so false preambles cost O(n) in all. A run of
// kNulPaddingBinaryBytes NULs outside a frame (a zero-filled log tail) ends
// the stream with one warning.
class Rtcm3Framer {
 public:
  struct Frame {
    std::uint64_t offset = 0;  // byte offset of the 0xD3 preamble
    int message_number = 0;
    std::vector<std::uint8_t> payload;
  };

  // `name` is used in warnings; `warnings` may be null.
  Rtcm3Framer(std::istream* in, std::string name, WarningLog* warnings);
  // Next frame with a valid CRC; false at the end of the stream.
  bool Next(Frame* frame);

  std::uint64_t skipped_bytes() const { return skipped_bytes_; }
  std::size_t crc_errors() const { return crc_errors_; }
  std::size_t truncated_frames() const { return truncated_frames_; }
  // Bytes fed to the CRC: each byte about once, however many false frame
  // candidates cover it, so resynchronising costs O(n).
  std::uint64_t crc_bytes() const { return crc_bytes_; }
  bool ended_at_nul_padding() const { return nul_padding_; }

 private:
  // Makes at least `n` bytes available from buf_[start_]; false at EOF.
  bool Fill(std::size_t n);
  // CRC-24Q of buf_[b, e) from the running CRC values (extended to e).
  std::uint32_t RangeCrc(std::size_t b, std::size_t e);
  void Warn(std::uint64_t offset, const std::string& message);

  std::istream* in_;
  std::string name_;
  WarningLog* warnings_;
  std::vector<std::uint8_t> buf_;
  std::size_t start_ = 0;         // first unconsumed byte in buf_
  std::uint64_t buf_offset_ = 0;  // stream offset of buf_[0]
  std::uint64_t skipped_bytes_ = 0;
  std::size_t crc_errors_ = 0;
  std::size_t truncated_frames_ = 0;
  std::uint64_t crc_bytes_ = 0;
  // crc_prefix_[k]: CRC-24Q of buf_[0, k), valid for k < crc_end_.
  std::vector<std::uint32_t> crc_prefix_;
  std::size_t crc_end_ = 0;
  std::size_t nul_run_ = 0;  // NULs in a row while looking for a preamble
  bool nul_padding_ = false;
};

class Rtcm3Reader : public ObsSource {
 public:
  struct Options {
    // Approximate GPST of the data (within +-3.5 days); unset = derive it
    // from the first ephemeris message (see the file comment).
    std::optional<GnssTime> approximate_time;
    // How far ahead the constructor looks for an ephemeris when
    // approximate_time is unset.
    std::uint64_t reference_scan_bytes = 16u << 20;
    // First GPS week of the 1024-week window a 10-bit week is placed in
    // when only GPS/QZSS ephemerides give the week (1780 = 2014-02-16, so
    // the window ends in 2033).
    int gps_week_window_start = 1780;
    // MSM messages whose epoch differs from the epoch being assembled by
    // less than this [s] are merged into it (receivers tag all systems of one
    // epoch identically; this only absorbs rounding).
    double epoch_tolerance_s = 0.0005;
  };

  // Opens `path` (throws ParseError if it cannot be opened); `warnings` may
  // be null.
  explicit Rtcm3Reader(const std::string& path, WarningLog* warnings = nullptr);
  Rtcm3Reader(const std::string& path, WarningLog* warnings, const Options& options);
  // Reads from an open stream (a FIFO, socket or followed file: see
  // io/stream/byte_stream.h). A stream cannot be scanned ahead, so without
  // Options::approximate_time the MSM epochs cannot be dated (warned).
  Rtcm3Reader(std::unique_ptr<std::istream> in, std::string name, WarningLog* warnings,
              const Options& options);

  bool Next(ObsEpoch* epoch) override;
  const std::string& name() const override { return path_; }
  // Ephemerides decoded so far, each (satellite, message kind, IODE, toe)
  // once.
  void DrainNavData(NavData* out) override;

  // Valid frames per message number so far.
  const std::map<int, std::size_t>& message_counts() const { return message_counts_; }
  const Rtcm3Framer& framer() const { return framer_; }
  // Last 1005/1006 station position seen.
  const std::optional<StationPosition>& station_position() const { return station_; }
  // Reference used to resolve the week (nullopt if none could be found).
  const std::optional<GnssTime>& reference_time() const { return reference_; }
  // Valid frames that failed to decode (counted warnings).
  std::size_t decode_errors() const { return decode_errors_; }
  // MSM epochs dropped for lack of a reference time or for going backwards.
  std::size_t dropped_epochs() const { return dropped_epochs_; }

 private:
  struct LockState {
    double lock_min_ms = 0;
    GnssTime time;
  };
  struct KeplerKey {
    SatId sat;
    NavMessageType type;
    auto operator<=>(const KeplerKey&) const = default;
  };

  void FindReference();
  // Reads frames until an epoch is complete or the stream ends.
  bool ReadUntilEpoch();
  void HandleFrame(const Rtcm3Framer::Frame& frame);
  void HandleMsm(const MsmMessage& msm, std::uint64_t offset);
  std::optional<GnssTime> MsmTime(const MsmMessage& msm) const;
  void FinishPending();
  void Warn(std::uint64_t offset, const std::string& message);

  std::string path_;
  WarningLog* warnings_;
  Options options_;
  std::unique_ptr<std::istream> in_;
  Rtcm3Framer framer_;
  bool eof_ = false;

  std::optional<GnssTime> reference_;
  std::optional<ObsEpoch> pending_;
  std::uint64_t pending_offset_ = 0;  // of the pending epoch's first MSM frame
  std::deque<ObsEpoch> ready_;
  std::optional<GnssTime> last_emitted_;
  std::optional<GnssTime> first_time_;  // of the first dated MSM

  std::map<int, std::size_t> message_counts_;
  std::optional<StationPosition> station_;
  std::size_t decode_errors_ = 0;
  std::size_t dropped_epochs_ = 0;

  std::map<int, int> glonass_k_;  // slot -> frequency channel, from 1020
  std::map<std::pair<SatId, Signal>, LockState> lock_;
  std::map<KeplerKey, std::pair<int, GnssTime>> last_kepler_;  // IODE, toe
  std::map<SatId, GnssTime> last_glonass_;                     // toe
  NavData nav_;
};

}  // namespace dualheading::io
