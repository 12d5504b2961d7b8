#include "drivers/aravis/grey_conversion.hpp"

#include <gtest/gtest.h>

#include <vector>

using namespace robot::drivers::aravis;

TEST(AravisGrey, BayerWindowIsRPlusTwoGPlusBOverFour) {
  // RGGB mosaic of a flat colour R=200, G=100, B=40: grey (200 + 2*100 + 40) / 4 = 110 everywhere.
  const int w = 6, h = 4;
  std::vector<std::uint8_t> src(w * h), dst(w * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) src[y * w + x] = (y % 2 == 0) ? (x % 2 == 0 ? 200 : 100) : (x % 2 == 0 ? 100 : 40);
  bayer8_to_grey(src.data(), w, h, w, dst.data(), w);
  for (std::uint8_t v : dst) EXPECT_EQ(v, 110);
}

TEST(AravisGrey, BayerFollowsAnEdge) {
  const int w = 8, h = 2;
  std::vector<std::uint8_t> src(w * h), dst(w * h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) src[y * w + x] = x < 4 ? 0 : 255;
  bayer8_to_grey(src.data(), w, h, w, dst.data(), w);
  EXPECT_EQ(dst[0], 0);
  EXPECT_EQ(dst[3], 128);  // the window straddles the edge
  EXPECT_EQ(dst[7], 255);  // last column reuses its neighbour's window
}

TEST(AravisGrey, LayoutNames) {
  EXPECT_EQ(layout_from_name("Mono8"), SourceLayout::Mono8);
  EXPECT_EQ(layout_from_name("BayerGB8"), SourceLayout::BayerGB8);
  EXPECT_EQ(layout_from_name("RGB8"), SourceLayout::Unknown);
  EXPECT_EQ(source_bytes_per_pixel(SourceLayout::Mono16), 2u);
}

TEST(AravisGrey, BlockIdsWrapAtSixteenBitsSkippingZero) {
  EXPECT_EQ(block_id_delta(10, 11), 1u);
  EXPECT_EQ(block_id_delta(10, 13), 3u);
  EXPECT_EQ(block_id_delta(65535, 1), 1u);
  EXPECT_EQ(block_id_delta(65534, 2), 3u);
  EXPECT_EQ(block_id_delta(11, 10), 0u);        // back: not a step
  EXPECT_EQ(block_id_delta(70000, 10), 0u);     // 64-bit ids do not wrap
}
