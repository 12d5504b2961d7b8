#pragma once
// Separable Gaussian blur with replicated borders, into preallocated images.
#include <vector>

#include "estimation/vision/image_f32.hpp"

namespace robot::vision {

class GaussianBlur {
 public:
  // A kernel for sigma (radius ceil(3 sigma)) and scratch for images up to max_w x max_h.
  void configure(double sigma, int max_w, int max_h);
  // dst must be sized like src (and not be src).
  void apply(const ImageF32& src, ImageF32& dst) noexcept;
  double sigma() const { return sigma_; }

 private:
  double sigma_ = 0;
  std::vector<float> kernel_;  // 2 r + 1 taps
  ImageF32 tmp_;
  std::vector<float> row_;  // one padded input row
};

}  // namespace robot::vision
