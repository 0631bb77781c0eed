// Tests of io/nav_message/bit_fields.h: random-access fields both ways, the
// sequential reader and writer, exact powers of two.
#include "dualheading/io/nav_message/bit_fields.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace dualheading::io {
namespace {

TEST(BitFields, SetThenGetUnsignedSignedAndSignMagnitude) {
  std::uint8_t b[16] = {};
  SetBits(b, 3, 12, 0xABC);
  SetBits(b, 15, 7, -5);
  SetSignMagnitudeBits(b, 22, 5, -9);
  SetBits(b, 27, 36, 0x123456789LL);
  EXPECT_EQ(GetBits(b, 3, 12), 0xABCu);
  EXPECT_EQ(GetSignedBits(b, 15, 7), -5);
  EXPECT_EQ(GetBits(b, 15, 7), 128u - 5u);  // two's complement of 7 bits
  EXPECT_EQ(GetSignMagnitudeBits(b, 22, 5), -9);
  EXPECT_EQ(GetBits(b, 22, 5), 0x10u | 9u);
  EXPECT_EQ(GetBits(b, 27, 36), 0x123456789ULL);
  EXPECT_EQ(GetBits(b, 0, 3), 0u);  // untouched neighbours
  SetBits(b, 3, 12, 0);             // clears only its own bits
  EXPECT_EQ(GetBits(b, 3, 12), 0u);
  EXPECT_EQ(GetSignedBits(b, 15, 7), -5);
  EXPECT_EQ(GetSignedBits(b, 0, 64), static_cast<std::int64_t>(GetBits(b, 0, 64)));
}

TEST(BitFields, ReaderAndWriterAreInverse) {
  BitWriter w;
  w.U(0xABC, 12);
  w.S(-5, 7);
  w.SM(-9, 5);
  w.SM(9, 5);
  w.U(0x123456789ULL, 36);
  w.S(-1, 64);
  EXPECT_EQ(w.position_bits(), 129u);
  BitReader r(w.bytes().data(), w.bytes().size());
  EXPECT_EQ(r.U(12), 0xABCu);
  EXPECT_EQ(r.S(7), -5);
  EXPECT_EQ(r.SM(5), -9);
  EXPECT_EQ(r.SM(5), 9);
  EXPECT_EQ(r.U(36), 0x123456789ULL);
  EXPECT_EQ(r.S(64), -1);
  EXPECT_FALSE(r.overrun());
  EXPECT_EQ(r.U(32), 0u);  // past the end: zero, and said once
  EXPECT_TRUE(r.overrun());
  // The random-access reader sees the same fields.
  EXPECT_EQ(GetBits(w.bytes().data(), 0, 12), 0xABCu);
  EXPECT_EQ(GetSignedBits(w.bytes().data(), 12, 7), -5);
  EXPECT_EQ(GetSignMagnitudeBits(w.bytes().data(), 19, 5), -9);
}

// A run of spare bits longer than 64 (RTCM 1020's tail) is written as zeros
// after the value's own bits; the undefined >= 64 shift it once did was
// caught by UBSan in CI.
TEST(BitFields, WriterPadsFieldsWiderThan64BitsWithZeros) {
  BitWriter w;
  w.U(0xFF, 8);
  w.U(5, 107);
  w.U(1, 1);
  EXPECT_EQ(w.position_bits(), 116u);
  BitReader r(w.bytes().data(), w.bytes().size());
  EXPECT_EQ(r.U(8), 0xFFu);
  EXPECT_EQ(r.U(43), 0u);  // the 43 bits above the value's 64
  EXPECT_EQ(r.U(64), 5u);
  EXPECT_EQ(r.U(1), 1u);
  EXPECT_FALSE(r.overrun());
}

TEST(BitFields, Pow2IsExact) {
  EXPECT_EQ(Pow2(-31), 1.0 / 2147483648.0);
  EXPECT_EQ(Pow2(0), 1.0);
  EXPECT_EQ(Pow2(10), 1024.0);
  EXPECT_EQ(Pow2(-66) * Pow2(66), 1.0);
}

}  // namespace
}  // namespace dualheading::io
