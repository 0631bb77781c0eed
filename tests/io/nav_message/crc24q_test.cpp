// Tests of io/nav_message/crc24q.h: the CRC-24Q check value, bits vs bytes,
// unaligned bit ranges and the range algebra.
#include "dualheading/io/nav_message/crc24q.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "dualheading/io/nav_message/bit_fields.h"

namespace dualheading::io {
namespace {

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

}  // namespace
}  // namespace dualheading::io
