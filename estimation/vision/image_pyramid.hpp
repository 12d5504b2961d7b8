#pragma once
// A Gaussian image pyramid of float images with their gradients, for pyramidal Lucas-Kanade and
// corner detection. Level 0 is the input; each further level is the previous one smoothed with the
// 5-tap binomial kernel [1 4 6 4 1]/16 and decimated by two (Burt & Adelson). The x/y gradients are
// central differences (Scharr-like 3x3 smoothing across), computed once per level so that every
// tracked point samples them instead of recomputing them per window.
// Buffers are allocated in configure(); build() never allocates.
#include <cstdint>
#include <vector>

#include "estimation/vision/image_f32.hpp"

namespace robot::vision {

class ImagePyramid {
 public:
  static constexpr int kMaxLevels = 6;
  // Levels stop early when an image would become narrower than 16 pixels.
  void configure(int width, int height, int levels);
  // An 8-bit image with `stride` bytes per row, width x height as configured.
  void build(const std::uint8_t* img, int stride) noexcept;
  int levels() const { return levels_; }
  int width() const { return levels_ > 0 ? image_[0].width : 0; }
  int height() const { return levels_ > 0 ? image_[0].height : 0; }
  const ImageF32& image(int level) const { return image_[static_cast<std::size_t>(level)]; }
  const ImageF32& grad_x(int level) const { return gx_[static_cast<std::size_t>(level)]; }
  const ImageF32& grad_y(int level) const { return gy_[static_cast<std::size_t>(level)]; }

 private:
  void downsample(const ImageF32& src, ImageF32& dst) noexcept;
  void gradients(const ImageF32& src, ImageF32& gx, ImageF32& gy) noexcept;
  int levels_ = 0;
  ImageF32 image_[kMaxLevels], gx_[kMaxLevels], gy_[kMaxLevels];
  std::vector<float> tmp_;  // horizontal pass of the downsampling
};

// Bilinear sample of an image at (x, y); the caller keeps (x, y) inside [0, w-1) x [0, h-1).
inline float bilinear(const ImageF32& im, float x, float y) noexcept {
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
  const float* r0 = im.row(y0) + x0;
  const float* r1 = r0 + im.width;
  return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
}

// The same with (x, y) clamped into the image: windows that reach over the border at coarse
// pyramid levels replicate the edge instead of being dropped.
inline float bilinear_clamped(const ImageF32& im, float x, float y) noexcept {
  x = x < 0.0F ? 0.0F : (x > static_cast<float>(im.width) - 1.001F ? static_cast<float>(im.width) - 1.001F : x);
  y = y < 0.0F ? 0.0F : (y > static_cast<float>(im.height) - 1.001F ? static_cast<float>(im.height) - 1.001F : y);
  return bilinear(im, x, y);
}

}  // namespace robot::vision
