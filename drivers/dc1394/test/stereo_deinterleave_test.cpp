// The Bumblebee2's 16-bit stream split into its two images: the first byte of every word is the
// right camera's (Point Grey's order), and the flag swaps it; row padding in the source is skipped.
#include <gtest/gtest.h>

#include <vector>

#include "drivers/dc1394/stereo_deinterleave.hpp"

using robot::drivers::dc1394::deinterleave_stereo16;

TEST(StereoDeinterleave, FirstByteIsTheRightCameraAndPaddingIsSkipped) {
  const int w = 5, h = 3, stride = 2 * w + 4;  // four bytes of padding a row
  std::vector<std::uint8_t> src(static_cast<std::size_t>(stride * h), 0xEE);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      src[static_cast<std::size_t>(y * stride + 2 * x)] = static_cast<std::uint8_t>(10 * y + x);          // right
      src[static_cast<std::size_t>(y * stride + 2 * x + 1)] = static_cast<std::uint8_t>(100 + 10 * y + x);  // left
    }
  std::vector<std::uint8_t> left(static_cast<std::size_t>(w * h)), right(left.size());
  deinterleave_stereo16(src.data(), w, h, stride, /*right_first=*/true, left.data(), right.data(), w);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      EXPECT_EQ(right[static_cast<std::size_t>(y * w + x)], 10 * y + x);
      EXPECT_EQ(left[static_cast<std::size_t>(y * w + x)], 100 + 10 * y + x);
    }
  deinterleave_stereo16(src.data(), w, h, stride, /*right_first=*/false, left.data(), right.data(), w);
  EXPECT_EQ(left[7], 10 * 1 + 2);
  EXPECT_EQ(right[7], 100 + 10 * 1 + 2);
}
