#include "drivers/dc1394/stereo_deinterleave.hpp"

namespace robot::drivers::dc1394 {

void deinterleave_stereo16(const std::uint8_t* src, int width, int height, int src_stride, bool right_first,
                           std::uint8_t* left, std::uint8_t* right, int dst_stride) noexcept {
  std::uint8_t* first = right_first ? right : left;
  std::uint8_t* second = right_first ? left : right;
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* s = src + static_cast<std::ptrdiff_t>(y) * src_stride;
    std::uint8_t* a = first + static_cast<std::ptrdiff_t>(y) * dst_stride;
    std::uint8_t* b = second + static_cast<std::ptrdiff_t>(y) * dst_stride;
    for (int x = 0; x < width; ++x) {
      a[x] = s[2 * x];
      b[x] = s[2 * x + 1];
    }
  }
}

}  // namespace robot::drivers::dc1394
