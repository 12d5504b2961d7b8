#include "estimation/vision/gaussian_blur.hpp"

#include <algorithm>
#include <cmath>

namespace robot::vision {

void GaussianBlur::configure(double sigma, int max_w, int max_h) {
  sigma_ = sigma;
  const int r = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
  kernel_.assign(static_cast<std::size_t>(2 * r + 1), 0.0F);
  double sum = 0;
  for (int i = -r; i <= r; ++i) sum += std::exp(-0.5 * i * i / (sigma * sigma));
  for (int i = -r; i <= r; ++i) kernel_[static_cast<std::size_t>(i + r)] = static_cast<float>(std::exp(-0.5 * i * i / (sigma * sigma)) / sum);
  tmp_.resize(max_w, max_h);
  row_.assign(static_cast<std::size_t>(max_w + 2 * r), 0.0F);
}

void GaussianBlur::apply(const ImageF32& src, ImageF32& dst) noexcept {
  const int w = src.width, h = src.height;
  const int r = static_cast<int>(kernel_.size() / 2);
  const float* k = kernel_.data() + r;
  // Horizontal pass into tmp_ (same row stride as src). Each row is first copied into a padded
  // line with its edge pixels replicated, so that the inner loop runs along x without branches
  // (and vectorises).
  float* pad = row_.data();
  for (int y = 0; y < h; ++y) {
    const float* s = src.row(y);
    for (int x = -r; x < w + r; ++x) pad[x + r] = s[std::clamp(x, 0, w - 1)];
    float* t = tmp_.pixels.data() + static_cast<std::ptrdiff_t>(y) * w;
    for (int x = 0; x < w; ++x) t[x] = 0;
    for (int i = -r; i <= r; ++i) {
      const float ki = k[i];
      const float* p = pad + r + i;
      for (int x = 0; x < w; ++x) t[x] += ki * p[x];
    }
  }
  // Vertical pass, row by row so the inner loop runs along contiguous memory.
  for (int y = 0; y < h; ++y) {
    float* d = dst.row(y);
    for (int x = 0; x < w; ++x) d[x] = 0;
    for (int i = -r; i <= r; ++i) {
      const float* t = tmp_.pixels.data() + static_cast<std::ptrdiff_t>(std::clamp(y + i, 0, h - 1)) * w;
      const float ki = k[i];
      for (int x = 0; x < w; ++x) d[x] += ki * t[x];
    }
  }
}

}  // namespace robot::vision
