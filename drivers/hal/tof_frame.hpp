#pragma once
#include <cstdint>

#include "drivers/hal/image_frame.hpp"

namespace robot::hal {

// One time-of-flight frame: radial depth along each pixel's ray converted to z depth in metres
// (Float32, NaN where invalid), amplitude (Mono16, sensor units), and a per-pixel confidence.
struct TofFrame {
  std::int64_t timestamp_ns = 0;
  std::uint32_t sequence = 0;
  std::uint16_t device_id = 0;
  ImageView depth_m;
  ImageView amplitude;
  double modulation_frequency_hz = 20e6;  // sets the wrap-around distance c / (2 f)
  float integration_time_ms = 0.0F;
};

}  // namespace robot::hal
