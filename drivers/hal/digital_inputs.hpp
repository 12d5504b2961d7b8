#pragma once
#include <cstdint>

#include "drivers/hal/time.hpp"

namespace robot::hal {

// Safety-relevant digital inputs, already debounced by the driver.
struct DigitalInputs {
  std::int64_t timestamp_ns = 0;
  std::uint32_t sequence = 0;
  std::uint16_t device_id = 0;
  bool estop_pressed = false;
  bool enable_switch = true;   // a maintained enable (key) switch; low: the robot may not drive
  bool reset_button = false;   // a momentary operator reset button, as it is now
};

}  // namespace robot::hal
