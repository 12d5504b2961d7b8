#include "estimation/vision/image_pyramid.hpp"

#include <algorithm>

namespace robot::vision {

void ImagePyramid::configure(int width, int height, int levels) {
  levels_ = 0;
  int w = width, h = height;
  for (int l = 0; l < std::min(levels, kMaxLevels); ++l) {
    if (w < 16 || h < 16) break;
    image_[l].resize(w, h);
    gx_[l].resize(w, h);
    gy_[l].resize(w, h);
    ++levels_;
    w = (w + 1) / 2;
    h = (h + 1) / 2;
  }
  tmp_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0.0F);
}

void ImagePyramid::build(const std::uint8_t* img, int stride) noexcept {
  if (levels_ == 0) return;
  ImageF32& l0 = image_[0];
  for (int y = 0; y < l0.height; ++y) {
    const std::uint8_t* s = img + static_cast<std::ptrdiff_t>(y) * stride;
    float* d = l0.row(y);
    for (int x = 0; x < l0.width; ++x) d[x] = static_cast<float>(s[x]);
  }
  gradients(l0, gx_[0], gy_[0]);
  for (int l = 1; l < levels_; ++l) {
    downsample(image_[l - 1], image_[l]);
    gradients(image_[l], gx_[l], gy_[l]);
  }
}

void ImagePyramid::downsample(const ImageF32& src, ImageF32& dst) noexcept {
  // Horizontal [1 4 6 4 1]/16 at every second column (replicated border), then vertical.
  const int sw = src.width, sh = src.height, dw = dst.width, dh = dst.height;
  for (int y = 0; y < sh; ++y) {
    const float* s = src.row(y);
    float* t = tmp_.data() + static_cast<std::ptrdiff_t>(y) * dw;
    for (int x = 0; x < dw; ++x) {
      const int c = 2 * x;
      const int xm2 = std::max(c - 2, 0), xm1 = std::max(c - 1, 0), xp1 = std::min(c + 1, sw - 1), xp2 = std::min(c + 2, sw - 1);
      t[x] = (s[xm2] + s[xp2] + 4.0F * (s[xm1] + s[xp1]) + 6.0F * s[std::min(c, sw - 1)]) * (1.0F / 16.0F);
    }
  }
  for (int y = 0; y < dh; ++y) {
    const int c = 2 * y;
    const float* a = tmp_.data() + static_cast<std::ptrdiff_t>(std::max(c - 2, 0)) * dw;
    const float* b = tmp_.data() + static_cast<std::ptrdiff_t>(std::max(c - 1, 0)) * dw;
    const float* m = tmp_.data() + static_cast<std::ptrdiff_t>(std::min(c, sh - 1)) * dw;
    const float* e = tmp_.data() + static_cast<std::ptrdiff_t>(std::min(c + 1, sh - 1)) * dw;
    const float* f = tmp_.data() + static_cast<std::ptrdiff_t>(std::min(c + 2, sh - 1)) * dw;
    float* d = dst.row(y);
    for (int x = 0; x < dw; ++x) d[x] = (a[x] + f[x] + 4.0F * (b[x] + e[x]) + 6.0F * m[x]) * (1.0F / 16.0F);
  }
}

void ImagePyramid::gradients(const ImageF32& src, ImageF32& gx, ImageF32& gy) noexcept {
  // Scharr's 3x3 (3 10 3) / 32 weights: better rotational symmetry than Sobel, which the LK
  // normal matrix benefits from.
  const int w = src.width, h = src.height;
  for (int y = 0; y < h; ++y) {
    const float* up = src.row(std::max(y - 1, 0));
    const float* mid = src.row(y);
    const float* dn = src.row(std::min(y + 1, h - 1));
    float* ox = gx.row(y);
    float* oy = gy.row(y);
    for (int x = 0; x < w; ++x) {
      const int xm = std::max(x - 1, 0), xp = std::min(x + 1, w - 1);
      ox[x] = (3.0F * (up[xp] - up[xm] + dn[xp] - dn[xm]) + 10.0F * (mid[xp] - mid[xm])) * (1.0F / 32.0F);
      oy[x] = (3.0F * (dn[xm] - up[xm] + dn[xp] - up[xp]) + 10.0F * (dn[x] - up[x])) * (1.0F / 32.0F);
    }
  }
}

}  // namespace robot::vision
