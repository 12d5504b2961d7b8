#pragma once
#include <cstdint>

#include "drivers/hal/time.hpp"

namespace robot::hal {

enum Wheel : std::uint8_t { kLeft = 0, kRight = 1, kWheelCount = 2 };

// Wheel encoder readings of a differential-drive base. Positions are continuous
// (unwrapped by the driver), in radians of wheel rotation after the gearbox.
struct WheelState {
  std::int64_t timestamp_ns = 0;
  std::uint32_t sequence = 0;
  std::uint16_t device_id = 0;
  double position_rad[kWheelCount] = {0, 0};
  double velocity_radps[kWheelCount] = {0, 0};
  bool fault = false;  // a drive reports a fault; commands are ignored until recovery
};

}  // namespace robot::hal
