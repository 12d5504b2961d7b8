#include "drivers/aravis/grey_conversion.hpp"

namespace robot::drivers::aravis {

SourceLayout layout_from_name(std::string_view n) {
  if (n == "Mono8") return SourceLayout::Mono8;
  if (n == "Mono16") return SourceLayout::Mono16;
  if (n == "BayerRG8") return SourceLayout::BayerRG8;
  if (n == "BayerGR8") return SourceLayout::BayerGR8;
  if (n == "BayerGB8") return SourceLayout::BayerGB8;
  if (n == "BayerBG8") return SourceLayout::BayerBG8;
  return SourceLayout::Unknown;
}

void bayer8_to_grey(const std::uint8_t* src, int width, int height, int src_stride, std::uint8_t* dst,
                    int dst_stride) noexcept {
  if (width < 2 || height < 2) return;
  for (int y = 0; y < height; ++y) {
    const int y0 = y < height - 1 ? y : y - 1;
    const std::uint8_t* a = src + static_cast<std::ptrdiff_t>(y0) * src_stride;
    const std::uint8_t* b = a + src_stride;
    std::uint8_t* out = dst + static_cast<std::ptrdiff_t>(y) * dst_stride;
    for (int x = 0; x < width; ++x) {
      const int x0 = x < width - 1 ? x : x - 1;
      const unsigned sum = a[x0] + a[x0 + 1] + b[x0] + b[x0 + 1];
      out[x] = static_cast<std::uint8_t>((sum + 2) / 4);
    }
  }
}

}  // namespace robot::drivers::aravis
