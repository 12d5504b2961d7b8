#pragma once
#include <cstdint>

#include "drivers/hal/time.hpp"
#include "drivers/hal/wheel_state.hpp"

namespace robot::hal {

// Target wheel angular rates for the drives; control turns (v, omega) into these.
struct BaseCommand {
  std::int64_t timestamp_ns = 0;
  std::uint32_t sequence = 0;
  std::uint16_t device_id = 0;
  double wheel_rate_radps[kWheelCount] = {0, 0};
  bool enable = false;  // false: drives hold zero velocity (quick stop)
  // Operator reset requests, counted: when it changes, the base clears latched faults whose cause
  // has gone. Never changed by anything but an explicit operator action.
  std::uint32_t fault_reset = 0;
};

}  // namespace robot::hal
