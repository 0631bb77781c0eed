// UBX framing and the RAWX-driven observation source.
#include "io/ubx_reader.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "io/byte_stream.h"

namespace dualheading::io {
namespace {

constexpr std::uint8_t kSync1 = 0xB5;
constexpr std::uint8_t kSync2 = 0x62;
constexpr std::size_t kReadChunk = 65536;

std::string Hex2(unsigned v) {
  char s[8];
  std::snprintf(s, sizeof s, "0x%02X", v & 0xFFu);
  return s;
}

}  // namespace

UbxFrameReader::UbxFrameReader(const std::string& path, WarningLog* warnings,
                               const Options& options)
    : path_(path),
      warnings_(warnings),
      options_(options),
      in_(std::make_unique<std::ifstream>(path, std::ios::binary)) {
  if (!*in_) throw ParseError(path, 0, "cannot open file");
}

UbxFrameReader::UbxFrameReader(std::unique_ptr<std::istream> in, std::string name,
                               WarningLog* warnings, const Options& options)
    : path_(std::move(name)), warnings_(warnings), options_(options), in_(std::move(in)) {}

void UbxFrameReader::Warn(const std::string& message) {
  if (warnings_) warnings_->Add(path_, 0, message);
}

bool UbxFrameReader::Ensure(std::size_t n) {
  if (end_ - pos_ >= n) return true;
  if (eof_) return false;
  if (pos_ > 0) {
    std::memmove(buf_.data(), buf_.data() + pos_, end_ - pos_);
    base_offset_ += pos_;
    end_ -= pos_;
    pos_ = 0;
  }
  const std::size_t want = std::max(n, kReadChunk);
  if (buf_.size() < want) buf_.resize(want);
  while (end_ < n && !eof_) {
    // What is there now, not a full chunk: a live stream delivers frame by frame.
    const std::size_t got =
        ReadAvailable(*in_, reinterpret_cast<char*>(buf_.data() + end_), buf_.size() - end_);
    end_ += got;
    if (got == 0) eof_ = true;
  }
  return end_ - pos_ >= n;
}

bool UbxFrameReader::Next(UbxFrame* frame) {
  for (;;) {
    // Find the sync pair; everything before it is not UBX.
    for (;;) {
      if (!Ensure(2)) {
        summary_.skipped_bytes += end_ - pos_;
        pos_ = end_;
        return false;
      }
      if (buf_[pos_] == kSync1 && buf_[pos_ + 1] == kSync2) break;
      ++pos_;
      ++summary_.skipped_bytes;
    }
    const std::uint64_t offset = Offset();
    if (!Ensure(6)) {
      ++summary_.truncated_frames;
      Warn("UBX frame at byte " + std::to_string(offset) +
           " truncated by the end of the file inside its header");
      summary_.skipped_bytes += end_ - pos_;
      pos_ = end_;
      return false;
    }
    const std::uint8_t* h = buf_.data() + pos_;
    const std::size_t length = static_cast<std::size_t>(h[4] | (h[5] << 8));
    if (length > options_.max_payload_bytes) {
      ++summary_.oversize_lengths;
      Warn("UBX frame at byte " + std::to_string(offset) + " (class " + Hex2(h[2]) + " id " +
           Hex2(h[3]) + ") announces " + std::to_string(length) +
           " payload bytes, more than any message: resynchronising");
      ++pos_;
      ++summary_.skipped_bytes;
      continue;
    }
    if (!Ensure(8 + length)) {
      ++summary_.truncated_frames;
      Warn("UBX frame at byte " + std::to_string(offset) + " (class " + Hex2(buf_[pos_ + 2]) +
           " id " + Hex2(buf_[pos_ + 3]) + ", " + std::to_string(length) +
           " payload bytes) truncated by the end of the file");
      // A frame may still start inside the cut one (false sync): rescan.
      ++pos_;
      ++summary_.skipped_bytes;
      continue;
    }
    const std::uint8_t* f = buf_.data() + pos_;
    std::uint8_t ck_a = 0, ck_b = 0;
    for (std::size_t i = 2; i < 6 + length; ++i) {
      ck_a = static_cast<std::uint8_t>(ck_a + f[i]);
      ck_b = static_cast<std::uint8_t>(ck_b + ck_a);
    }
    if (ck_a != f[6 + length] || ck_b != f[7 + length]) {
      ++summary_.checksum_failures;
      Warn("UBX frame at byte " + std::to_string(offset) + " (class " + Hex2(f[2]) + " id " +
           Hex2(f[3]) + ", " + std::to_string(length) +
           " payload bytes) has a bad checksum: resynchronising");
      ++pos_;
      ++summary_.skipped_bytes;
      continue;
    }
    frame->msg_class = f[2];
    frame->msg_id = f[3];
    frame->payload.assign(f + 6, f + 6 + length);
    frame->offset = offset;
    pos_ += 8 + length;
    ++summary_.frames;
    ++counts_[{frame->msg_class, frame->msg_id}];
    return true;
  }
}

std::size_t UbxFrameReader::Count(std::uint8_t msg_class, std::uint8_t msg_id) const {
  const auto it = counts_.find({msg_class, msg_id});
  return it == counts_.end() ? 0 : it->second;
}

UbxReader::UbxReader(const std::string& path, WarningLog* warnings, const Options& options)
    : frames_(path, warnings, options.frame),
      warnings_(warnings),
      options_(options),
      builder_(options.rawx) {}

UbxReader::UbxReader(std::unique_ptr<std::istream> in, std::string name, WarningLog* warnings,
                     const Options& options)
    : frames_(std::move(in), std::move(name), warnings, options.frame),
      warnings_(warnings),
      options_(options),
      builder_(options.rawx) {}

void UbxReader::Warn(std::uint64_t offset, const std::string& message) {
  if (warnings_)
    warnings_->Add(frames_.path(), 0,
                   "UBX frame at byte " + std::to_string(offset) + ": " + message);
}

bool UbxReader::Next(ObsEpoch* epoch) {
  while (frames_.Next(&frame_)) {
    const std::uint8_t* p = frame_.payload.data();
    const std::size_t n = frame_.payload.size();
    if (frame_.msg_class == kUbxClassRxm && frame_.msg_id == kUbxIdRxmSfrbx) {
      nav_.Add(p, n);
    } else if (frame_.msg_class == kUbxClassRxm && frame_.msg_id == kUbxIdRxmRawx) {
      std::string error;
      if (!DecodeRawx(p, n, &rawx_, &error)) {
        Warn(frame_.offset, error);
        continue;
      }
      if (last_time_ && !(rawx_.time > *last_time_)) {
        Warn(frame_.offset,
             "RXM-RAWX epoch " + rawx_.time.ToString() + " not after the previous one, skipped");
        continue;
      }
      last_time_ = rawx_.time;
      if (rawx_.leap_valid) leap_s_ = rawx_.leap_s;
      nav_.SetReferenceTime(rawx_.time);
      builder_.Build(rawx_, epoch);
      return true;
    } else if (frame_.msg_class == kUbxClassNav && frame_.msg_id == kUbxIdNavPvt) {
      UbxNavPvt pvt;
      if (!DecodeNavPvt(p, n, &pvt)) {
        Warn(frame_.offset, "NAV-PVT of unexpected length " + std::to_string(n));
        continue;
      }
      if (pvt.time == GnssTime() && last_time_)
        pvt.time = GnssTime::FromWeekTow(last_time_->Week(), 1e-3 * pvt.itow_ms);
      if (pvt_.size() >= options_.max_kept_solutions) pvt_.erase(pvt_.begin());
      pvt_.push_back(pvt);
    } else if (frame_.msg_class == kUbxClassNav && frame_.msg_id == kUbxIdNavRelPosNed) {
      UbxRelPosNed rel;
      if (!DecodeRelPosNed(p, n, &rel)) {
        Warn(frame_.offset, "NAV-RELPOSNED of unknown version/length " + std::to_string(n));
        continue;
      }
      if (last_time_) {
        rel.time = GnssTime::FromWeekTow(last_time_->Week(), 1e-3 * rel.itow_ms);
        if (rel.time - *last_time_ > 302400.0) rel.time += -604800.0;
        if (rel.time - *last_time_ < -302400.0) rel.time += 604800.0;
      }
      if (relposned_.size() >= options_.max_kept_solutions) relposned_.erase(relposned_.begin());
      relposned_.push_back(rel);
    }
  }
  return false;
}

void UbxReader::DrainNavData(NavData* out) {
  nav_.Drain(out);
  if (leap_s_ && out->leap_seconds < 0) out->leap_seconds = *leap_s_;
}

std::vector<UbxNavPvt> UbxReader::TakeNavPvt() { return std::exchange(pvt_, {}); }
std::vector<UbxRelPosNed> UbxReader::TakeRelPosNed() { return std::exchange(relposned_, {}); }

}  // namespace dualheading::io
