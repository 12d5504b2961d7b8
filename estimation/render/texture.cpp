#include "estimation/render/texture.hpp"

#include <algorithm>
#include <cmath>

namespace robot::render {

Texture::Texture(int width, int height, std::vector<std::uint8_t> pixels, bool repeat) : repeat_(repeat) {
  levels_.push_back({width, height, std::move(pixels)});
  while (levels_.back().w > 1 && levels_.back().h > 1) {
    const Level& src = levels_.back();
    Level dst;
    dst.w = src.w / 2;
    dst.h = src.h / 2;
    dst.px.resize(static_cast<std::size_t>(dst.w) * static_cast<std::size_t>(dst.h));
    for (int y = 0; y < dst.h; ++y)
      for (int x = 0; x < dst.w; ++x) {
        const auto at = [&](int xx, int yy) { return static_cast<int>(src.px[static_cast<std::size_t>(yy) * static_cast<std::size_t>(src.w) + static_cast<std::size_t>(xx)]); };
        const int s = at(2 * x, 2 * y) + at(2 * x + 1, 2 * y) + at(2 * x, 2 * y + 1) + at(2 * x + 1, 2 * y + 1);
        dst.px[static_cast<std::size_t>(y) * static_cast<std::size_t>(dst.w) + static_cast<std::size_t>(x)] = static_cast<std::uint8_t>((s + 2) / 4);
      }
    levels_.push_back(std::move(dst));
  }
}

float Texture::sample_level(int level, float u, float v) const {
  const Level& L = levels_[static_cast<std::size_t>(level)];
  // Texel centres sit at integer + 0.5.
  float fu = u - 0.5F, fv = v - 0.5F;
  const float flu = std::floor(fu), flv = std::floor(fv);
  const float au = fu - flu, av = fv - flv;
  int x0 = static_cast<int>(flu), y0 = static_cast<int>(flv);
  int x1 = x0 + 1, y1 = y0 + 1;
  if (repeat_) {
    auto wrap = [](int a, int n) { a %= n; return a < 0 ? a + n : a; };
    x0 = wrap(x0, L.w); x1 = wrap(x1, L.w); y0 = wrap(y0, L.h); y1 = wrap(y1, L.h);
  } else {
    x0 = std::clamp(x0, 0, L.w - 1); x1 = std::clamp(x1, 0, L.w - 1);
    y0 = std::clamp(y0, 0, L.h - 1); y1 = std::clamp(y1, 0, L.h - 1);
  }
  const auto px = [&](int x, int y) { return static_cast<float>(L.px[static_cast<std::size_t>(y) * static_cast<std::size_t>(L.w) + static_cast<std::size_t>(x)]); };
  const float top = px(x0, y0) + au * (px(x1, y0) - px(x0, y0));
  const float bot = px(x0, y1) + au * (px(x1, y1) - px(x0, y1));
  return (top + av * (bot - top)) * (1.0F / 255.0F);
}

float Texture::sample(float u, float v, float lod) const {
  const float maxl = static_cast<float>(levels_.size() - 1);
  lod = std::clamp(lod, 0.0F, maxl);
  const int l0 = static_cast<int>(lod);
  const float f = lod - static_cast<float>(l0);
  const float s0 = static_cast<float>(1 << l0);
  const float a = sample_level(l0, u / s0, v / s0);
  if (f < 1e-3F || l0 + 1 >= static_cast<int>(levels_.size())) return a;
  const float b = sample_level(l0 + 1, u / (2 * s0), v / (2 * s0));
  return a + f * (b - a);
}

}  // namespace robot::render
