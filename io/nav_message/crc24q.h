// CRC-24Q (generator 0x1864CFB, initial value 0, no final xor): the check of
// RTCM 3 transport frames (over preamble, length and payload bytes) and of
// Galileo I/NAV pages (over a bit range), with the algebra for O(1) checks of
// any byte range of a stream.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace dualheading::io {

inline constexpr std::uint32_t kCrc24qPolynomial = 0x1864CFBu;
// Longest range Crc24qShift handles: an RTCM 3 frame (3 + 1023 + 3 bytes).
inline constexpr std::size_t kCrc24qMaxShiftBytes = 1029;

namespace crc24q_detail {

struct Tables {
  std::array<std::uint32_t, 256> byte{};                           // per leading byte
  std::array<std::uint32_t, kCrc24qMaxShiftBytes + 1> x_pow_8n{};  // x^(8n) mod G
  Tables() {
    for (std::uint32_t b = 0; b < 256; ++b) {
      std::uint32_t crc = b << 16;
      for (int k = 0; k < 8; ++k) {
        crc <<= 1;
        if (crc & 0x1000000u) crc ^= kCrc24qPolynomial;
      }
      byte[b] = crc & 0xFFFFFFu;
    }
    std::uint32_t p = 1;
    for (std::size_t n = 0; n <= kCrc24qMaxShiftBytes; ++n) {
      x_pow_8n[n] = p;
      for (int k = 0; k < 8; ++k) {
        p <<= 1;
        if (p & 0x1000000u) p ^= kCrc24qPolynomial;
      }
    }
  }
};

inline const Tables& Get() {
  static const Tables tables;
  return tables;
}

}  // namespace crc24q_detail

// The running CRC after one more byte (start from 0).
inline std::uint32_t Crc24qExtend(std::uint32_t crc, std::uint8_t byte) {
  return ((crc << 8) ^ crc24q_detail::Get().byte[((crc >> 16) ^ byte) & 0xFFu]) & 0xFFFFFFu;
}

// CRC-24Q of `size` bytes.
inline std::uint32_t Crc24q(const std::uint8_t* data, std::size_t size) {
  std::uint32_t crc = 0;
  for (std::size_t i = 0; i < size; ++i) crc = Crc24qExtend(crc, data[i]);
  return crc;
}

// CRC-24Q of `len` bits starting at bit `pos` of a big-endian bit buffer
// (Galileo I/NAV: the CRC covers 196 bits that are not byte aligned).
inline std::uint32_t Crc24qBits(const std::uint8_t* bits, int pos, int len) {
  std::uint32_t crc = 0;
  for (int i = pos; i < pos + len; ++i) {
    const std::uint32_t bit = (bits[i / 8] >> (7 - i % 8)) & 1u;
    const std::uint32_t top = ((crc >> 23) & 1u) ^ bit;
    crc = (crc << 1) & 0xFFFFFFu;
    if (top) crc ^= kCrc24qPolynomial & 0xFFFFFFu;
  }
  return crc;
}

// With running values P[k] = CRC of the first k bytes, the CRC of bytes
// [s, e) is P[e] ^ Crc24qShift(P[s], e - s), since the CRC is linear with zero
// start and no final xor. Crc24qShift(crc, n) is crc * x^(8n) mod the
// generator, n <= kCrc24qMaxShiftBytes.
inline std::uint32_t Crc24qShift(std::uint32_t crc, std::size_t bytes) {
  // Carry-less product of two polynomials of degree < 24, reduced mod G.
  const std::uint64_t b = crc24q_detail::Get().x_pow_8n[bytes];
  std::uint64_t r = 0;
  for (int i = 0; i < 24; ++i)
    if ((crc >> i) & 1u) r ^= b << i;
  for (int i = 46; i >= 24; --i)
    if ((r >> i) & 1u) r ^= static_cast<std::uint64_t>(kCrc24qPolynomial) << (i - 24);
  return static_cast<std::uint32_t>(r);
}

}  // namespace dualheading::io
