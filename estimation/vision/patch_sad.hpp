#pragma once
// Sum of absolute differences between two square windows of 8-bit images, the correlation measure
// of the guided matcher and of the multi-baseline depth search. The caller keeps both windows
// inside their images.
#include <cstdint>
#include <cstdlib>

namespace robot::vision {

// SAD of the (2h) x (2h) windows whose top-left corners are (ax - h, ay - h) and (bx - h, by - h).
inline int patch_sad(const std::uint8_t* a, int a_stride, int ax, int ay, const std::uint8_t* b, int b_stride, int bx,
                     int by, int h) {
  const std::uint8_t* pa = a + static_cast<std::ptrdiff_t>(ay - h) * a_stride + (ax - h);
  const std::uint8_t* pb = b + static_cast<std::ptrdiff_t>(by - h) * b_stride + (bx - h);
  int sum = 0;
  for (int y = 0; y < 2 * h; ++y, pa += a_stride, pb += b_stride)
    for (int x = 0; x < 2 * h; ++x) sum += std::abs(static_cast<int>(pa[x]) - static_cast<int>(pb[x]));
  return sum;
}

inline bool window_inside(int x, int y, int h, int width, int height) {
  return x - h >= 0 && y - h >= 0 && x + h <= width && y + h <= height;
}

}  // namespace robot::vision
