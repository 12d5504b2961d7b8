#pragma once
// A float image pyramid with its gradients, for the differential tracker. Level l+1 is level l
// smoothed with the binomial [1 2 1]^2 / 16 kernel and sampled at the even pixels, so a point
// (x, y) of level l sits exactly at (x / 2, y / 2) on level l + 1 (no half-pixel shift to carry).
// Gradients are central differences (replicated borders). Every level is allocated in configure();
// build() allocates nothing.
#include <cstdint>
#include <vector>

#include "estimation/vision/image_f32.hpp"

namespace robot::path_following {

class ImagePyramid {
 public:
  static constexpr int kMaxLevels = 6;

  void configure(int width, int height, int levels);
  // An 8-bit grey image (row stride in bytes) of the configured size.
  void build(const std::uint8_t* grey, int stride) noexcept;

  int levels() const { return levels_; }
  int width(int level = 0) const { return image_[static_cast<std::size_t>(level)].width; }
  int height(int level = 0) const { return image_[static_cast<std::size_t>(level)].height; }
  const vision::ImageF32& image(int level) const { return image_[static_cast<std::size_t>(level)]; }
  const vision::ImageF32& grad_x(int level) const { return gx_[static_cast<std::size_t>(level)]; }
  const vision::ImageF32& grad_y(int level) const { return gy_[static_cast<std::size_t>(level)]; }

 private:
  void gradients(int level) noexcept;
  int levels_ = 0;
  std::vector<vision::ImageF32> image_, gx_, gy_;
  std::vector<float> tmp_;  // one level's horizontal pass
};

// Bilinear value and gradient at (x, y), which must lie in [0, w - 1) x [0, h - 1).
struct PyramidSample {
  float value, gx, gy;
};
inline PyramidSample sample_bilinear(const ImagePyramid& p, int level, float x, float y) noexcept {
  const vision::ImageF32& im = p.image(level);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float ax = x - static_cast<float>(x0), ay = y - static_cast<float>(y0);
  const float w00 = (1 - ax) * (1 - ay), w10 = ax * (1 - ay), w01 = (1 - ax) * ay, w11 = ax * ay;
  const std::size_t i = static_cast<std::size_t>(y0) * static_cast<std::size_t>(im.width) + static_cast<std::size_t>(x0);
  const std::size_t w = static_cast<std::size_t>(im.width);
  auto mix = [&](const std::vector<float>& v) { return w00 * v[i] + w10 * v[i + 1] + w01 * v[i + w] + w11 * v[i + w + 1]; };
  return {mix(im.pixels), mix(p.grad_x(level).pixels), mix(p.grad_y(level).pixels)};
}
inline float sample_value(const vision::ImageF32& im, float x, float y) noexcept {
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float ax = x - static_cast<float>(x0), ay = y - static_cast<float>(y0);
  const float* r0 = im.row(y0) + x0;
  const float* r1 = r0 + im.width;
  return (1 - ay) * ((1 - ax) * r0[0] + ax * r0[1]) + ay * ((1 - ax) * r1[0] + ax * r1[1]);
}

}  // namespace robot::path_following
