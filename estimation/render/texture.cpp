#include "estimation/render/texture.hpp"

#include <algorithm>
#include <cmath>

namespace robot::render {

Texture::Texture(int width, int height, std::vector<std::uint8_t> pixels, bool repeat) : repeat_(repeat) {
  Level base;
  base.w = width;
  base.h = height;
  base.px = std::move(pixels);
  levels_.push_back(std::move(base));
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
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    Level& L = levels_[l];
    L.wmask = (L.w & (L.w - 1)) == 0 ? L.w - 1 : -1;
    L.hmask = (L.h & (L.h - 1)) == 0 ? L.h - 1 : -1;
    L.inv_scale = 1.0F / static_cast<float>(1u << l);
  }
}

}  // namespace robot::render
