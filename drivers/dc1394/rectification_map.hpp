#pragma once
// Rectification of one raw camera of a stereo pair into the common rectified pinhole: for every
// rectified pixel, where it comes from in the raw image (the rectified ray turned back by the
// rectifying rotation, projected and distorted with the raw camera's model: OpenCV's
// initUndistortRectifyMap), computed once at configure and applied per frame as a bilinear
// lookup in fixed point (no allocation, no floating point per pixel).
#include <cstdint>
#include <memory>

#include "drivers/dc1394/dc1394_params.hpp"

namespace robot::drivers::dc1394 {

class RectificationMap {
 public:
  // Allocates the map; false when the sizes or the calibration make no sense.
  bool build(const RawCameraCalibration& raw, int raw_width, int raw_height, const RectifiedCamera& rect);
  // Where rectified pixel (u, v) comes from in the raw image (pixel centres at integers); false
  // when its ray points behind the raw camera.
  static bool source_of(const RawCameraCalibration& raw, const RectifiedCamera& rect, double u, double v, double& x,
                        double& y) noexcept;
  // Resamples raw (raw_width x raw_height, raw_stride bytes a row) into dst (the rectified size,
  // dst_stride). Rectified pixels that see outside the raw image are 0.
  void apply(const std::uint8_t* raw, int raw_stride, std::uint8_t* dst, int dst_stride) const noexcept;

  int width() const noexcept { return rect_.width; }
  int height() const noexcept { return rect_.height; }

 private:
  struct Tap {
    std::int16_t x0 = -1, y0 = -1;  // the top-left raw pixel of the 2x2 taps; -1: outside the raw image
    std::uint8_t fx = 0, fy = 0;    // the fractions towards x0 + 1 and y0 + 1, in 1/256
  };
  RectifiedCamera rect_;
  int raw_width_ = 0, raw_height_ = 0;
  std::unique_ptr<Tap[]> taps_;
};

}  // namespace robot::drivers::dc1394
