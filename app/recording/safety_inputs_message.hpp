#pragma once
// robotd_msgs/msg/SafetyInputs: the e-stop, enable switch and reset button as the control loop read
// them, recorded whenever one of them (or whether the read succeeded) changes, so a replay feeds
// the control loop the same inputs at the same cycles.
#include <cstdint>
#include <vector>

#include "app/recording/ros_messages.hpp"
#include "drivers/hal/digital_inputs.hpp"

namespace robot::recording {

extern const RosSchema kSafetyInputsSchema;

struct SafetyInputsReading {
  std::int64_t stamp_ns = 0;  // the control cycle that read them (robot monotonic clock)
  bool read_ok = false;       // false: the read failed (the loop treats that as a pressed e-stop)
  hal::DigitalInputs inputs;
};

void encode_safety_inputs(std::vector<std::uint8_t>& out, const SafetyInputsReading& r);
bool decode_safety_inputs(const std::uint8_t* data, std::size_t n, SafetyInputsReading& r);

}  // namespace robot::recording
