#pragma once
// Pixel layouts the Aravis driver accepts, and their conversion into the pool's grey image.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace robot::drivers::aravis {

enum class SourceLayout : std::uint8_t { Mono8, Mono16, BayerRG8, BayerGR8, BayerGB8, BayerBG8, Unknown };

SourceLayout layout_from_name(std::string_view pfnc_name);
constexpr bool is_bayer(SourceLayout l) {
  return l == SourceLayout::BayerRG8 || l == SourceLayout::BayerGR8 || l == SourceLayout::BayerGB8 ||
         l == SourceLayout::BayerBG8;
}
constexpr std::size_t source_bytes_per_pixel(SourceLayout l) { return l == SourceLayout::Mono16 ? 2 : 1; }

// Grey from an 8-bit Bayer mosaic at full resolution: every 2x2 window of a Bayer pattern holds one
// red, two green and one blue sample, whatever the layout, so (R + 2G + B) / 4 over the window
// anchored at each pixel is a luminance without knowing which corner is which. The last row and
// column reuse their neighbour's window. No allocation.
void bayer8_to_grey(const std::uint8_t* src, int width, int height, int src_stride, std::uint8_t* dst,
                    int dst_stride) noexcept;

// Frames between two GigE Vision block ids. GEV 1.x ids are 16 bits and wrap from 65535 to 1 (0 is
// never sent); 64-bit ids (GEV 2 extended ids) do not wrap. 0 when the id did not move forward.
constexpr std::uint64_t block_id_delta(std::uint64_t prev, std::uint64_t next) {
  if (next > prev) return next - prev;
  if (prev <= 0xFFFF && next <= 0xFFFF && next != 0 && prev - next > 0x8000) return (0xFFFF - prev) + next;
  return 0;
}

}  // namespace robot::drivers::aravis
