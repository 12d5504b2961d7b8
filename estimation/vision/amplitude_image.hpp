#pragma once
// A ToF amplitude image (Mono16) made fit for a feature detector: its scale follows the
// integration time and the scene's distance, so it is divided by its own 99th percentile (found by
// a histogram) after a square root that compresses the 1/d^2 fall-off; the result lies in [0, 1]
// and does not change when the integration time does. Allocation-free after configure().
#include <cstdint>
#include <vector>

#include "drivers/hal/image_frame.hpp"
#include "estimation/vision/image_f32.hpp"

namespace robot::vision {

class AmplitudeNormaliser {
 public:
  void configure(int width, int height, double percentile = 0.99);
  // False if the view is not a Mono16 image of the configured size.
  bool apply(const hal::ImageView& amplitude, ImageF32& out) noexcept;
  double last_scale() const { return scale_; }  // the percentile's amplitude

 private:
  int width_ = 0, height_ = 0;
  double percentile_ = 0.99;
  std::vector<std::uint32_t> hist_;  // 4096 bins of 16 amplitude units
  double scale_ = 0;
};

}  // namespace robot::vision
