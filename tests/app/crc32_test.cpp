#include "app/recording/crc32.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

using robot::recording::Crc32;

TEST(Crc32, CheckValueOfTheStandard) {
  EXPECT_EQ(Crc32::of("123456789", 9), 0xCBF43926u);  // the IEEE/zlib check value
  EXPECT_EQ(Crc32::of("", 0), 0u);
}

TEST(Crc32, AnySplitAndAnyLengthAgreeWithTheBytewiseDefinition) {
  std::mt19937 rng(9);
  std::vector<std::uint8_t> data(1000);
  for (auto& b : data) b = static_cast<std::uint8_t>(rng());
  for (std::size_t n : {1u, 7u, 8u, 9u, 15u, 16u, 17u, 999u, 1000u}) {
    std::uint32_t c = 0xFFFFFFFFu;  // the definition, bit by bit
    for (std::size_t i = 0; i < n; ++i) {
      c ^= data[i];
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    }
    EXPECT_EQ(Crc32::of(data.data(), n), c ^ 0xFFFFFFFFu) << n;
    Crc32 split;
    split.update(data.data(), n / 3);
    split.update(data.data() + n / 3, n - n / 3);
    EXPECT_EQ(split.value(), c ^ 0xFFFFFFFFu) << n;
  }
}
