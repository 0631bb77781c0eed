// Tests of the navigation-message codec (io/nav_message/): bit fields both
// ways, CRC-24Q over bytes and over unaligned bits, and the URA / SISA tables
// checked against IS-GPS-200 20.3.3.3.1.3 and the Galileo OS SIS ICD 5.1.12.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "io/nav_message/accuracy.h"
#include "io/nav_message/bit_fields.h"
#include "io/nav_message/crc24q.h"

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

TEST(BitFields, Pow2IsExact) {
  EXPECT_EQ(Pow2(-31), 1.0 / 2147483648.0);
  EXPECT_EQ(Pow2(0), 1.0);
  EXPECT_EQ(Pow2(10), 1024.0);
  EXPECT_EQ(Pow2(-66) * Pow2(66), 1.0);
}

TEST(Crc24q, CheckValueAndBitsEqualBytes) {
  const std::string check = "123456789";
  const auto* p = reinterpret_cast<const std::uint8_t*>(check.data());
  EXPECT_EQ(Crc24q(p, check.size()), 0xCDE703u);  // CRC-24/LTE-A (= 24Q) check value
  EXPECT_EQ(Crc24qBits(p, 0, 8 * static_cast<int>(check.size())), 0xCDE703u);
  // Unaligned: the same bits shifted by 3 in a new buffer.
  std::vector<std::uint8_t> shifted(check.size() + 1, 0);
  for (int i = 0; i < 8 * static_cast<int>(check.size()); ++i)
    SetBits(shifted.data(), 3 + i, 1, static_cast<std::int64_t>(GetBits(p, i, 1)));
  EXPECT_EQ(Crc24qBits(shifted.data(), 3, 8 * static_cast<int>(check.size())), 0xCDE703u);
  std::mt19937 rng(3);
  std::vector<std::uint8_t> data(300);
  for (auto& b : data) b = static_cast<std::uint8_t>(rng());
  EXPECT_EQ(Crc24q(data.data(), data.size()), Crc24qBits(data.data(), 0, 8 * 300));
  // Range algebra: CRC of [s, e) from two running values.
  std::vector<std::uint32_t> prefix(data.size() + 1, 0);
  for (std::size_t k = 0; k < data.size(); ++k) prefix[k + 1] = Crc24qExtend(prefix[k], data[k]);
  EXPECT_EQ(prefix[250] ^ Crc24qShift(prefix[17], 233), Crc24q(data.data() + 17, 233));
}

// IS-GPS-200 20.3.3.3.1.3: nominal URA X = 2^(1 + N/2) for N <= 6 and
// 2^(N - 2) for 6 <= N < 15; RINEX writes 2.8, 5.7, 11.3 (one decimal).
TEST(GpsUra, NominalValuesOfTheIcdAndRinex) {
  for (int n = 0; n <= 6; ++n)
    EXPECT_NEAR(GpsUraMetres(n), std::round(10.0 * std::pow(2.0, 1.0 + n / 2.0)) / 10.0, 1e-12)
        << n;
  for (int n = 6; n < 15; ++n) EXPECT_EQ(GpsUraMetres(n), std::pow(2.0, n - 2)) << n;
  EXPECT_EQ(GpsUraMetres(15), 8192.0);  // no accuracy prediction
  for (int n = 0; n <= 15; ++n) EXPECT_EQ(GpsUraIndex(GpsUraMetres(n)), n) << n;
  EXPECT_EQ(GpsUraMetres(-3), 2.0);  // clamped
  EXPECT_EQ(GpsUraMetres(99), 8192.0);
}

// The RTCM decoder had its own table of the ICD's range upper bounds (2.4,
// 3.4, 4.85, ... m), the UBX decoder and writer the nominal values above.
// Same broadcast, different metres: index 0 from RTCM read 2.4 m, which the
// UBX writer re-encoded as index 1. The nominal values are right: they are
// what RINEX navigation files and the UBX path carry.
TEST(GpsUra, UpperBoundsWouldShiftTheIndexTheNominalValuesDoNot) {
  EXPECT_EQ(GpsUraIndex(2.4), 1);  // the old RTCM value of index 0
  EXPECT_EQ(GpsUraIndex(2.0), 0);
  EXPECT_EQ(GpsUraIndex(2.8), 1);
  EXPECT_EQ(GpsUraIndex(4096.0), 14);
  EXPECT_EQ(GpsUraIndex(5000.0), 15);
  // Bug fixed: a negative accuracy (unknown) encoded as the best index 0.
  EXPECT_EQ(GpsUraIndex(-1.0), 15);
  EXPECT_EQ(GpsUraIndex(std::nan("")), 15);
}

// OS SIS ICD 5.1.12: 0-49 1 cm steps, 50-74 2 cm from 0.5 m, 75-99 4 cm from
// 1 m, 100-125 16 cm from 2 m; 126-254 spare, 255 no accuracy prediction.
TEST(GalileoSisa, IcdTableBothWays) {
  EXPECT_EQ(GalileoSisaMetres(0), 0.0);
  EXPECT_NEAR(GalileoSisaMetres(49), 0.49, 1e-12);
  EXPECT_NEAR(GalileoSisaMetres(50), 0.50, 1e-12);
  EXPECT_NEAR(GalileoSisaMetres(74), 0.98, 1e-12);
  EXPECT_NEAR(GalileoSisaMetres(75), 1.00, 1e-12);
  EXPECT_NEAR(GalileoSisaMetres(99), 1.96, 1e-12);
  EXPECT_NEAR(GalileoSisaMetres(100), 2.00, 1e-12);
  EXPECT_NEAR(GalileoSisaMetres(107), 3.12, 1e-12);
  EXPECT_NEAR(GalileoSisaMetres(125), 6.00, 1e-12);
  EXPECT_EQ(GalileoSisaMetres(126), -1.0);
  EXPECT_EQ(GalileoSisaMetres(255), -1.0);
  for (int n = 0; n <= 125; ++n) EXPECT_EQ(GalileoSisaIndex(GalileoSisaMetres(n)), n) << n;
  EXPECT_EQ(GalileoSisaIndex(-1.0), 255);
  EXPECT_EQ(GalileoSisaIndex(6.5), 255);
  // Bug fixed: the UBX writer sent the largest SISA, 6.0 m (index 125), as 255.
  EXPECT_EQ(GalileoSisaIndex(6.0), 125);
}

}  // namespace
}  // namespace dualheading::io
