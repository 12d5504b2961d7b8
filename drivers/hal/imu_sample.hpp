#pragma once
#include <cstdint>

#include "drivers/hal/time.hpp"

namespace robot::hal {

// One inertial measurement in imu_link (REP-103: x forward, y left, z up).
struct ImuSample {
  std::int64_t timestamp_ns = 0;
  std::uint32_t sequence = 0;
  std::uint16_t device_id = 0;
  double rate_of_turn_radps[3] = {0, 0, 0};
  double acceleration_mps2[3] = {0, 0, 0};  // specific force, includes gravity
  double orientation_xyzw[4] = {0, 0, 0, 1};
  bool has_orientation = false;
  bool saturated = false;  // any axis at the sensor's range limit
};

}  // namespace robot::hal
