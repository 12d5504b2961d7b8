#pragma once
// Grey textures (albedo 0..1 stored as 8 bits) with a mip chain, sampled trilinearly so that
// distant, finely textured surfaces average out instead of shimmering.
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace robot::render {

class Texture {
 public:
  Texture() = default;
  // Takes an 8-bit grey image (row-major, width*height); builds the mip chain. `repeat`: wrap
  // coordinates (tiling floors and walls) rather than clamp (posters).
  Texture(int width, int height, std::vector<std::uint8_t> pixels, bool repeat);

  int width() const { return levels_.empty() ? 0 : levels_[0].w; }
  int height() const { return levels_.empty() ? 0 : levels_[0].h; }
  bool valid() const { return !levels_.empty(); }
  int level_count() const { return static_cast<int>(levels_.size()); }

  // Albedo in [0, 1] at texel coordinates (u, v) of level 0, with footprint log2 `lod` (>= 0).
  float sample(float u, float v, float lod) const;
  // Bilinear sample of one level (u, v in that level's texels).
  float sample_level(int level, float u, float v) const;

 private:
  struct Level {
    int w = 0, h = 0;
    int wmask = -1, hmask = -1;  // w - 1 and h - 1 when they are powers of two (fast wrap), else -1
    float inv_scale = 1.0F;      // 1 / 2^level: level-0 texels to this level's texels
    std::vector<std::uint8_t> px;
  };
  std::vector<Level> levels_;
  bool repeat_ = true;
};

inline float Texture::sample_level(int level, float u, float v) const {
  const Level& L = levels_[static_cast<std::size_t>(level)];
  // Texel centres sit at integer + 0.5. The offset keeps the truncation a floor for u, v > -4096.
  const float fu = u - 0.5F + 4096.0F, fv = v - 0.5F + 4096.0F;
  const int iu = static_cast<int>(fu), iv = static_cast<int>(fv);
  const float au = fu - static_cast<float>(iu), av = fv - static_cast<float>(iv);
  int x0 = iu - 4096, y0 = iv - 4096, x1, y1;
  if (repeat_) {
    if (L.wmask >= 0) {
      x0 &= L.wmask;
      x1 = (x0 + 1) & L.wmask;
    } else {
      x0 %= L.w;
      if (x0 < 0) x0 += L.w;
      x1 = x0 + 1 == L.w ? 0 : x0 + 1;
    }
    if (L.hmask >= 0) {
      y0 &= L.hmask;
      y1 = (y0 + 1) & L.hmask;
    } else {
      y0 %= L.h;
      if (y0 < 0) y0 += L.h;
      y1 = y0 + 1 == L.h ? 0 : y0 + 1;
    }
  } else {
    x1 = std::clamp(x0 + 1, 0, L.w - 1);
    y1 = std::clamp(y0 + 1, 0, L.h - 1);
    x0 = std::clamp(x0, 0, L.w - 1);
    y0 = std::clamp(y0, 0, L.h - 1);
  }
  const std::uint8_t* r0 = L.px.data() + static_cast<std::size_t>(y0) * static_cast<std::size_t>(L.w);
  const std::uint8_t* r1 = L.px.data() + static_cast<std::size_t>(y1) * static_cast<std::size_t>(L.w);
  const float p00 = r0[x0], p10 = r0[x1], p01 = r1[x0], p11 = r1[x1];
  const float top = p00 + au * (p10 - p00);
  const float bot = p01 + au * (p11 - p01);
  return (top + av * (bot - top)) * (1.0F / 255.0F);
}

inline float Texture::sample(float u, float v, float lod) const {
  const float maxl = static_cast<float>(levels_.size() - 1);
  lod = std::clamp(lod, 0.0F, maxl);
  const int l0 = static_cast<int>(lod);
  const float f = lod - static_cast<float>(l0);
  const float s0 = levels_[static_cast<std::size_t>(l0)].inv_scale;
  // "Brilinear": blend two levels only in the middle of the transition; near a level, one bilinear
  // tap is enough and halves the cost on large, distant surfaces.
  constexpr float kBand = 0.25F;
  if (f < kBand || l0 + 1 >= static_cast<int>(levels_.size())) return sample_level(l0, u * s0, v * s0);
  if (f > 1.0F - kBand) return sample_level(l0 + 1, u * (0.5F * s0), v * (0.5F * s0));
  const float w = (f - kBand) / (1.0F - 2.0F * kBand);
  const float a = sample_level(l0, u * s0, v * s0);
  const float b = sample_level(l0 + 1, u * (0.5F * s0), v * (0.5F * s0));
  return a + w * (b - a);
}

}  // namespace robot::render
