#pragma once
// The device lifecycle every driver and every simulated twin implements:
//   configure -> activate -> (read|write)* -> deactivate
// Calls never throw; read()/write() never block (a driver is a non-blocking state machine).
#include <cstdint>
#include <span>

#include "drivers/hal/base_command.hpp"
#include "drivers/hal/counters.hpp"
#include "drivers/hal/digital_inputs.hpp"
#include "drivers/hal/imu_sample.hpp"
#include "drivers/hal/status.hpp"
#include "drivers/hal/wheel_state.hpp"

namespace robot::hal {

enum class DeviceState : std::uint8_t { Unconfigured, Configured, Active, Fault };

constexpr const char* to_string(DeviceState s) {
  switch (s) {
    case DeviceState::Unconfigured: return "unconfigured";
    case DeviceState::Configured: return "configured";
    case DeviceState::Active: return "active";
    case DeviceState::Fault: return "fault";
  }
  return "unknown";
}

class Device {
 public:
  virtual ~Device() = default;
  virtual const char* name() const noexcept = 0;
  // Allocates everything the device needs (parameters were given at construction).
  virtual Status configure() noexcept = 0;
  virtual Status activate() noexcept = 0;
  virtual Status deactivate() noexcept = 0;
  virtual DeviceState state() const noexcept = 0;
  virtual std::span<const NamedCounter> counters() const noexcept = 0;
};

// A differential-drive base: wheel velocity commands in, encoder readings out.
class BaseDevice : public Device {
 public:
  virtual Status write(const BaseCommand& cmd) noexcept = 0;
  // Ok with a new reading, NoData if nothing arrived since the last call.
  virtual Status read(WheelState& out) noexcept = 0;
};

class ImuDevice : public Device {
 public:
  virtual Status read(ImuSample& out) noexcept = 0;
};

// The safety lines: debounced inputs in, the motor-enable (power) output out.
class DigitalInputDevice : public Device {
 public:
  virtual Status read(DigitalInputs& out) noexcept = 0;
  // Switches the motors' power (the enable of the drives' power stage, or a contactor).
  virtual Status set_motor_enable(bool on) noexcept = 0;
};

}  // namespace robot::hal
