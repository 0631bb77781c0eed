// RTCM 3 transport framing and epoch assembly from MSM messages.
#include "dualheading/io/rtcm3/rtcm3_reader.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "dualheading/io/constants.h"
#include "dualheading/io/nav_message/crc24q.h"
#include "dualheading/io/stream/byte_stream.h"

namespace dualheading::io {
namespace {

constexpr std::size_t kChunk = 1 << 16;

bool IsMsm(int type) {
  const int base = type / 10 * 10;
  const int sub = type % 10;
  return (base == 1070 || base == 1080 || base == 1090 || base == 1100 || base == 1110 ||
          base == 1120) &&
         sub >= 4 && sub <= 7;
}

bool IsKepler(int type) {
  return type == 1019 || type == 1042 || type == 1044 || type == 1045 || type == 1046;
}

// The instant nearest to `reference` whose time within a period of
// `period_s` (week or day) is `t_in_period_s`.
GnssTime Nearest(const GnssTime& reference, double ref_in_period_s, double t_in_period_s,
                 double period_s) {
  double dt = std::fmod(t_in_period_s - ref_in_period_s, period_s);
  if (dt > 0.5 * period_s) dt -= period_s;
  if (dt < -0.5 * period_s) dt += period_s;
  return reference + dt;
}

// GPS time of week [s] of an MSM epoch for systems tagged by time of week.
double MsmTowGps_s(const MsmMessage& m) {
  double tow = m.epoch_ms * 1e-3;
  if (m.system == GnssSystem::kBeidou) tow -= kBdtMinusGpst_s;
  return tow;
}

}  // namespace

Rtcm3Framer::Rtcm3Framer(std::istream* in, std::string name, WarningLog* warnings)
    : in_(in), name_(std::move(name)), warnings_(warnings) {}

bool Rtcm3Framer::Fill(std::size_t n) {
  while (buf_.size() - start_ < n) {
    if (!*in_) return false;
    if (start_ > kChunk) {  // drop consumed bytes so memory stays bounded
      buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(start_));
      buf_offset_ += start_;
      start_ = 0;
      crc_end_ = 0;  // the running CRC starts again at the new buf_[0]
    }
    const std::size_t old = buf_.size();
    buf_.resize(old + kChunk);
    // What is there now, not a full chunk: a live stream delivers frame by frame.
    const std::size_t got = ReadAvailable(*in_, reinterpret_cast<char*>(buf_.data() + old), kChunk);
    buf_.resize(old + got);
    if (got == 0) return false;
  }
  return true;
}

void Rtcm3Framer::Warn(std::uint64_t offset, const std::string& message) {
  if (warnings_) warnings_->AddAtOffset(name_, offset, message);
}

std::uint32_t Rtcm3Framer::RangeCrc(std::size_t b, std::size_t e) {
  if (crc_prefix_.size() < buf_.size() + 1) crc_prefix_.resize(buf_.size() + 1);
  if (crc_end_ == 0) {
    crc_prefix_[0] = 0;
    crc_end_ = 1;
  }
  for (; crc_end_ <= e; ++crc_end_) {
    crc_prefix_[crc_end_] = Crc24qExtend(crc_prefix_[crc_end_ - 1], buf_[crc_end_ - 1]);
    ++crc_bytes_;
  }
  return crc_prefix_[e] ^ Crc24qShift(crc_prefix_[b], e - b);
}

bool Rtcm3Framer::Next(Frame* frame) {
  for (;;) {
    if (!Fill(1)) return false;
    const std::uint8_t* p = buf_.data() + start_;
    if (p[0] != 0xD3) {
      nul_run_ = p[0] == 0 ? nul_run_ + 1 : 0;
      ++start_;
      ++skipped_bytes_;
      if (nul_run_ == kNulPaddingBinaryBytes) {
        nul_padding_ = true;
        Warn(buf_offset_ + start_ - nul_run_,
             std::to_string(kNulPaddingBinaryBytes) +
                 " NUL bytes outside any frame (zero-filled tail of a log that was not closed "
                 "cleanly): the rest of the stream is ignored");
        start_ = buf_.size();
        return false;
      }
      continue;
    }
    nul_run_ = 0;
    const std::uint64_t offset = buf_offset_ + start_;
    if (!Fill(3)) {
      ++truncated_frames_;
      Warn(offset, "truncated RTCM frame header");
      skipped_bytes_ += buf_.size() - start_;
      start_ = buf_.size();
      return false;
    }
    p = buf_.data() + start_;
    if ((p[1] & 0xFC) != 0) {  // reserved bits must be zero: not a frame
      ++start_;
      ++skipped_bytes_;
      continue;
    }
    const std::size_t length = (static_cast<std::size_t>(p[1] & 0x03) << 8) | p[2];
    const std::size_t total = 3 + length + 3;
    if (!Fill(total)) {
      ++truncated_frames_;
      Warn(offset, "truncated RTCM frame (" + std::to_string(buf_.size() - start_) + " of " +
                       std::to_string(total) + " bytes)");
      // Bytes after the cut preamble may still hold whole frames.
      ++start_;
      ++skipped_bytes_;
      continue;
    }
    p = buf_.data() + start_;
    const std::uint32_t crc = (static_cast<std::uint32_t>(p[3 + length]) << 16) |
                              (static_cast<std::uint32_t>(p[4 + length]) << 8) | p[5 + length];
    if (RangeCrc(start_, start_ + 3 + length) != crc) {
      ++crc_errors_;
      Warn(offset, "RTCM CRC-24Q mismatch in frame (length " + std::to_string(length) +
                       "); resynchronising");
      ++start_;
      ++skipped_bytes_;
      continue;
    }
    frame->offset = offset;
    frame->payload.assign(p + 3, p + 3 + length);
    frame->message_number = RtcmMessageNumber(frame->payload.data(), frame->payload.size());
    start_ += total;
    return true;
  }
}

Rtcm3Reader::Rtcm3Reader(const std::string& path, WarningLog* warnings)
    : Rtcm3Reader(path, warnings, Options{}) {}

Rtcm3Reader::Rtcm3Reader(const std::string& path, WarningLog* warnings, const Options& options)
    : path_(path),
      warnings_(warnings),
      options_(options),
      in_(std::make_unique<std::ifstream>(path, std::ios::binary)),
      framer_(in_.get(), path, warnings) {
  if (!*in_) throw ParseError(path, 0, "cannot open file");
  reference_ = options_.approximate_time;
  if (!reference_) FindReference();
}

Rtcm3Reader::Rtcm3Reader(std::unique_ptr<std::istream> in, std::string name, WarningLog* warnings,
                         const Options& options)
    : path_(std::move(name)),
      warnings_(warnings),
      options_(options),
      in_(std::move(in)),
      framer_(in_.get(), path_, warnings) {
  reference_ = options_.approximate_time;
  if (!reference_ && warnings_)
    warnings_->AddAtOffset(
        path_, 0,
        "a stream cannot be scanned ahead for an ephemeris: the week is unknown and "
        "MSM epochs cannot be dated (set Rtcm3Reader::Options::approximate_time)");
}

void Rtcm3Reader::FindReference() {
  std::ifstream scan(path_, std::ios::binary);
  Rtcm3Framer framer(&scan, path_, nullptr);
  Rtcm3Framer::Frame frame;
  std::optional<double> tow_before;  // GPS TOW of the last MSM before the ephemeris
  std::optional<int> week;
  while (framer.Next(&frame)) {
    if (frame.offset > options_.reference_scan_bytes) break;
    const int type = frame.message_number;
    if (IsMsm(type) && type / 10 != 108) {
      if (auto msm = DecodeMsm(frame.payload.data(), frame.payload.size(), nullptr)) {
        tow_before = MsmTowGps_s(*msm);
        if (week) break;  // first MSM after the ephemeris
      }
    } else if (!week && IsKepler(type)) {
      bool full = false;
      const auto w = EphemerisWeek(frame.payload.data(), frame.payload.size(), &full);
      if (!w) continue;
      if (full) {
        week = *w;
      } else {
        const int start = options_.gps_week_window_start;
        week = start + ((*w - start) % 1024 + 1024) % 1024;
      }
      if (tow_before) break;
    }
  }
  if (!week) {
    if (warnings_)
      warnings_->AddAtOffset(path_, 0,
                             "no ephemeris message in the first " +
                                 std::to_string(options_.reference_scan_bytes) +
                                 " bytes: the week is unknown and MSM epochs cannot be dated (set "
                                 "Rtcm3Reader::Options::approximate_time)");
    return;
  }
  reference_ = GnssTime::FromWeekTow(*week, tow_before.value_or(0.0));
}

void Rtcm3Reader::Warn(std::uint64_t offset, const std::string& message) {
  if (warnings_) warnings_->AddAtOffset(path_, offset, message);
}

std::optional<GnssTime> Rtcm3Reader::MsmTime(const MsmMessage& m) const {
  if (!reference_) return std::nullopt;
  const GnssTime& ref = *reference_;
  if (m.system != GnssSystem::kGlonass)
    return Nearest(ref, ref.Tow(), MsmTowGps_s(m), kSecondsPerWeek);
  // GLONASS: UTC(SU) + 3 h time of day (and day of week when known).
  const double leap_s = GpsUtcLeapSeconds(ref);
  const double tod_gps_s = m.epoch_ms * 1e-3 - 3.0 * 3600.0 + leap_s;
  if (m.glonass_day_of_week < 7)
    return Nearest(ref, ref.Tow(), m.glonass_day_of_week * kSecondsPerDay + tod_gps_s,
                   kSecondsPerWeek);
  return Nearest(ref, std::fmod(ref.Tow(), kSecondsPerDay), tod_gps_s, kSecondsPerDay);
}

void Rtcm3Reader::HandleMsm(const MsmMessage& m, std::uint64_t offset) {
  const auto time = MsmTime(m);
  if (!time) {
    ++dropped_epochs_;
    Warn(offset, "MSM " + std::to_string(m.message_number) + " without a reference time dropped");
    return;
  }
  if (!first_time_) first_time_ = *time;
  if (pending_ && std::abs(*time - pending_->time) > options_.epoch_tolerance_s) FinishPending();
  if (!pending_) {
    pending_.emplace();
    pending_->time = *time;
    pending_offset_ = offset;
  }
  for (const auto& s : m.sats) {
    SatId id{m.system, s.sat_id};
    if (m.system == GnssSystem::kQzss) id.prn = s.sat_id;       // J01 = PRN 193
    if (m.system == GnssSystem::kSbas) id.prn = s.sat_id + 19;  // S20 = PRN 120
    auto it = std::find_if(pending_->sats.begin(), pending_->sats.end(),
                           [&](const SatObs& o) { return o.sat == id; });
    if (it == pending_->sats.end()) {
      pending_->sats.push_back(SatObs{id, 0, {}});
      it = std::prev(pending_->sats.end());
    }
    SatObs& sat = *it;
    std::optional<int> k;
    if (m.system == GnssSystem::kGlonass) {
      if (s.extended_info >= 0 && s.extended_info <= 13) {
        k = s.extended_info - 7;
      } else if (auto g = glonass_k_.find(s.sat_id); g != glonass_k_.end()) {
        k = g->second;
      }
      sat.glonass_k = k.value_or(0);
    }
    for (const auto& c : s.cells) {
      const auto signal = MsmSignal(m.system, c.signal_id);
      if (!signal) continue;
      SignalObs o;
      o.signal = *signal;
      o.pseudorange_m = kSpeedOfLight_mps * 1e-3 * c.pseudorange_ms;
      const bool phase_ok = m.system != GnssSystem::kGlonass || k.has_value();
      const auto lambda =
          phase_ok ? Wavelength_m(m.system, signal->band, k.value_or(0)) : std::optional<double>{};
      if (lambda) {
        o.phase_cycles = kSpeedOfLight_mps * 1e-3 * c.phaserange_ms / *lambda;
        o.doppler_hz = -c.phaserange_rate_mps / *lambda;
      }
      o.snr_dbhz = c.cnr_dbhz;
      if (o.snr_dbhz == o.snr_dbhz)
        o.signal_strength =
            static_cast<std::uint8_t>(std::clamp(static_cast<int>(o.snr_dbhz / 6.0), 1, 9));
      const bool extended = m.msm_type >= 6;
      const double lock_ms = MsmLockTimeMin_ms(c.lock_indicator, extended);
      o.lock_time_s = lock_ms * 1e-3;
      if (o.HasPhase()) {
        auto [ls, inserted] = lock_.try_emplace({id, *signal}, LockState{lock_ms, *time});
        const double upper_ms = MsmLockTimeUpper_ms(c.lock_indicator, extended);
        if (inserted) {
          // First sighting: a lock that began after the log started means
          // the signal was (re)acquired while we listened.
          if (upper_ms < (*time - *first_time_) * 1e3 - 0.5) o.phase_lli |= kLliSlip;
        } else {
          const double gap_ms = (*time - ls->second.time) * 1e3;
          // Lock time went down, or cannot cover the time since the last
          // observation: tracking restarted in between.
          if (lock_ms < ls->second.lock_min_ms || upper_ms < gap_ms - 0.5) o.phase_lli |= kLliSlip;
          ls->second = LockState{lock_ms, *time};
        }
        if (c.half_cycle) o.phase_lli |= kLliHalfCycle;
      }
      if (!o.HasPseudorange() && !o.HasPhase()) continue;
      sat.signals.push_back(o);
    }
    if (sat.signals.empty()) pending_->sats.erase(it);
  }
  if (!m.multiple_message) FinishPending();
}

void Rtcm3Reader::FinishPending() {
  if (!pending_) return;
  ObsEpoch epoch = std::move(*pending_);
  pending_.reset();
  if (last_emitted_ && epoch.time <= *last_emitted_) {
    ++dropped_epochs_;
    if (warnings_)
      warnings_->AddAtOffset(
          path_, pending_offset_,
          "epoch " + epoch.time.ToString() + " not after the previous one; dropped");
    return;
  }
  std::sort(epoch.sats.begin(), epoch.sats.end(),
            [](const SatObs& a, const SatObs& b) { return a.sat < b.sat; });
  last_emitted_ = epoch.time;
  reference_ = epoch.time;
  ready_.push_back(std::move(epoch));
}

void Rtcm3Reader::HandleFrame(const Rtcm3Framer::Frame& f) {
  ++message_counts_[f.message_number];
  const int type = f.message_number;
  std::string error;
  if (IsMsm(type)) {
    if (auto msm = DecodeMsm(f.payload.data(), f.payload.size(), &error)) {
      HandleMsm(*msm, f.offset);
      return;
    }
  } else if (IsKepler(type) || type == 1020) {
    if (!reference_) return;  // cannot be dated; FindReference already warned
    if (type == 1020) {
      if (auto g =
              DecodeGlonassEphemeris(f.payload.data(), f.payload.size(), *reference_, &error)) {
        glonass_k_[g->sat.prn] = g->frequency_k;
        auto [it, inserted] = last_glonass_.try_emplace(g->sat, g->toe);
        if (inserted || it->second != g->toe) {
          it->second = g->toe;
          nav_.glonass.push_back(*g);
        }
        return;
      }
    } else if (auto e =
                   DecodeKeplerEphemeris(f.payload.data(), f.payload.size(), *reference_, &error)) {
      auto [it, inserted] =
          last_kepler_.try_emplace(KeplerKey{e->sat, e->type}, std::make_pair(e->iode, e->toe));
      if (inserted || it->second != std::make_pair(e->iode, e->toe)) {
        it->second = {e->iode, e->toe};
        nav_.kepler.push_back(*e);
      }
      return;
    }
  } else if (type == 1005 || type == 1006) {
    if (auto p = DecodeStationPosition(f.payload.data(), f.payload.size(), &error)) {
      station_ = *p;
      return;
    }
  } else {
    return;  // other messages are counted only
  }
  ++decode_errors_;
  Warn(f.offset, "message " + std::to_string(type) + ": " + error);
}

bool Rtcm3Reader::ReadUntilEpoch() {
  Rtcm3Framer::Frame frame;
  while (ready_.empty()) {
    if (eof_ || !framer_.Next(&frame)) {
      eof_ = true;
      FinishPending();
      return !ready_.empty();
    }
    HandleFrame(frame);
  }
  return true;
}

bool Rtcm3Reader::Next(ObsEpoch* epoch) {
  if (!ReadUntilEpoch()) return false;
  *epoch = std::move(ready_.front());
  ready_.pop_front();
  return true;
}

void Rtcm3Reader::DrainNavData(NavData* out) {
  out->kepler.insert(out->kepler.end(), nav_.kepler.begin(), nav_.kepler.end());
  out->glonass.insert(out->glonass.end(), nav_.glonass.begin(), nav_.glonass.end());
  nav_.kepler.clear();
  nav_.glonass.clear();
}

}  // namespace dualheading::io
