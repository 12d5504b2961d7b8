#pragma once
// A ToF amplitude image (Mono16) made fit for a feature detector. Amplitude is albedo x incidence
// / d^2 x integration time: its logarithm turns the reflectance pattern into the same additive
// contrast near and far, and mapping the log range between the 1st and 99th percentiles (from a
// histogram) onto [0, 1] removes the integration time. (Measured on rendered rooms: twice the SIFT
// features of a linear or square-root scaling.) Allocation-free after configure().
#include <cstdint>
#include <vector>

#include "drivers/hal/image_frame.hpp"
#include "estimation/vision/image_f32.hpp"

namespace robot::vision {

class AmplitudeNormaliser {
 public:
  void configure(int width, int height, double low_percentile = 0.01, double high_percentile = 0.99);
  // False if the view is not a Mono16 image of the configured size.
  bool apply(const hal::ImageView& amplitude, ImageF32& out) noexcept;
  double last_scale() const { return scale_; }  // the high percentile's amplitude
  double last_floor() const { return floor_; }  // the low percentile's amplitude

 private:
  int width_ = 0, height_ = 0;
  double low_ = 0.01, high_ = 0.99;
  std::vector<std::uint32_t> hist_;  // 4096 bins of 16 amplitude units
  double scale_ = 0, floor_ = 0;
};

}  // namespace robot::vision
