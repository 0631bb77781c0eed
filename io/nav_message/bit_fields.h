// Big-endian bit fields of navigation messages (bit 0 = MSB of byte 0), as
// GPS LNAV, Galileo I/NAV, BeiDou D1/D2, GLONASS strings and RTCM 3 pack
// them: random access (GetBits/SetBits), a sequential BitReader with one
// overrun check, a growing BitWriter, and Pow2 for the 2^n scale factors.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dualheading::io {

// 2^n, exact: the scale factors of the ICDs' fields (e.g. Pow2(-31)).
inline double Pow2(int n) { return std::ldexp(1.0, n); }

// Unsigned field of `len` <= 64 bits starting at bit `pos`.
inline std::uint64_t GetBits(const std::uint8_t* b, int pos, int len) {
  std::uint64_t v = 0;
  for (int i = pos; i < pos + len; ++i) v = (v << 1) | ((b[i / 8] >> (7 - i % 8)) & 1u);
  return v;
}

// Two's-complement field of 1 <= `len` <= 64 bits.
inline std::int64_t GetSignedBits(const std::uint8_t* b, int pos, int len) {
  const std::uint64_t u = GetBits(b, pos, len);
  if (len < 64 && (u >> (len - 1)) & 1u)
    return static_cast<std::int64_t>(u) - static_cast<std::int64_t>(std::uint64_t{1} << len);
  return static_cast<std::int64_t>(u);
}

// Sign-magnitude field (GLONASS): the first bit is the sign.
inline std::int64_t GetSignMagnitudeBits(const std::uint8_t* b, int pos, int len) {
  const std::uint64_t u = GetBits(b, pos, len);
  const auto magnitude = static_cast<std::int64_t>(u & ((std::uint64_t{1} << (len - 1)) - 1));
  return (u >> (len - 1)) & 1u ? -magnitude : magnitude;
}

// Writes the low `len` bits of `value` (two's complement for negative values)
// at bit `pos`; the other bits of the buffer are kept.
inline void SetBits(std::uint8_t* b, int pos, int len, std::int64_t value) {
  const auto v = static_cast<std::uint64_t>(value);
  for (int i = 0; i < len; ++i) {
    const int k = pos + i;
    const auto mask = static_cast<std::uint8_t>(0x80u >> (k % 8));
    if ((v >> (len - 1 - i)) & 1u)
      b[k / 8] |= mask;
    else
      b[k / 8] &= static_cast<std::uint8_t>(~mask);
  }
}

// Sign bit, then |value| in `len` - 1 bits (GLONASS).
inline void SetSignMagnitudeBits(std::uint8_t* b, int pos, int len, std::int64_t value) {
  SetBits(b, pos, 1, value < 0 ? 1 : 0);
  SetBits(b, pos + 1, len - 1, value < 0 ? -value : value);
}

// Reads unsigned, two's-complement and sign-magnitude integers of up to 64
// bits in sequence. Reading past the end sets overrun() and yields zeros, so
// a decoder checks once at the end instead of per field.
class BitReader {
 public:
  BitReader(const std::uint8_t* data, std::size_t size_bytes)
      : data_(data), size_bits_(size_bytes * 8) {}
  std::uint64_t U(int bits) {
    const std::size_t pos = pos_;
    pos_ += static_cast<std::size_t>(bits);
    if (pos_ > size_bits_) return 0;
    return GetBits(data_, static_cast<int>(pos), bits);
  }
  std::int64_t S(int bits) {  // two's complement
    const std::uint64_t u = U(bits);
    if (bits < 64 && (u >> (bits - 1)) & 1u)
      return static_cast<std::int64_t>(u) - static_cast<std::int64_t>(std::uint64_t{1} << bits);
    return static_cast<std::int64_t>(u);
  }
  std::int64_t SM(int bits) {  // sign-magnitude (GLONASS fields): MSB is the sign
    const std::uint64_t u = U(bits);
    const auto magnitude = static_cast<std::int64_t>(u & ((std::uint64_t{1} << (bits - 1)) - 1));
    return (u >> (bits - 1)) & 1u ? -magnitude : magnitude;
  }
  void Skip(int bits) { pos_ += static_cast<std::size_t>(bits); }
  std::size_t position_bits() const { return pos_; }
  bool overrun() const { return pos_ > size_bits_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_bits_;
  std::size_t pos_ = 0;
};

// The inverse of BitReader: appends fields MSB first, growing the buffer.
class BitWriter {
 public:
  // `bits` may exceed 64 (a run of spare or unused fields): the bits above
  // the value's 64 are zeros (shifting a 64-bit value by >= 64 is undefined).
  void U(std::uint64_t value, int bits) {
    for (int i = bits - 1; i >= 0; --i) {
      if (pos_ / 8 >= bytes_.size()) bytes_.push_back(0);
      if (i < 64 && (value >> i) & 1u)
        bytes_[pos_ / 8] |= static_cast<std::uint8_t>(0x80u >> (pos_ % 8));
      ++pos_;
    }
  }
  void S(std::int64_t value, int bits) {
    const std::uint64_t mask = bits < 64 ? (std::uint64_t{1} << bits) - 1 : ~std::uint64_t{0};
    U(static_cast<std::uint64_t>(value) & mask, bits);
  }
  void SM(std::int64_t value, int bits) {
    U((value < 0 ? std::uint64_t{1} << (bits - 1) : 0) |
          static_cast<std::uint64_t>(value < 0 ? -value : value),
      bits);
  }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  std::size_t position_bits() const { return pos_; }

 private:
  std::vector<std::uint8_t> bytes_;
  std::size_t pos_ = 0;
};

}  // namespace dualheading::io
