#pragma once
// The robot's safety lines: e-stop input (both edges, level read right after the request), an
// optional enable switch, the motor-enable output (off until told otherwise, and off again on
// deactivate) and a status LED. The e-stop is debounced asymmetrically: a press counts at its
// first edge, a release only once the line has stayed released for debounce_ms, so contact
// bounce can delay driving but never delay stopping. Edges are timed when read() sees them (it
// runs every control cycle), so the release delay is debounce_ms plus at most one cycle.
#include <span>
#include <string>

#include "drivers/gpio/gpio_lines.hpp"
#include "drivers/hal/clock.hpp"
#include "drivers/hal/counters.hpp"
#include "drivers/hal/device_base.hpp"

namespace robot::drivers::gpio {

struct SafetyIoParams {
  std::string estop_line = "ESTOP";
  bool estop_pressed_level = false;  // normally-closed e-stop chain: pressed (or cut wire) reads low
  std::string enable_line;           // optional maintained enable switch; its rising edge is a reset request
  std::string reset_line;            // optional momentary reset button (active high)
  std::string motor_enable_line = "MOTOR_EN";
  std::string led_line;              // optional
  double debounce_ms = 20;
  std::uint16_t device_id = 50;
};

class SafetyIo final : public hal::DeviceBase<hal::DigitalInputDevice> {
 public:
  SafetyIo(const SafetyIoParams& p, GpioLines& lines, const hal::Clock& clock) : p_(p), lines_(lines), clock_(clock) {}
  const char* name() const noexcept override { return "safety_io"; }
  hal::Status configure() noexcept override;
  std::span<const hal::NamedCounter> counters() const noexcept override { return counters_.all(); }
  hal::Status read(hal::DigitalInputs& out) noexcept override;

  hal::Status set_motor_enable(bool on) noexcept override;
  bool motor_enabled() const { return motor_on_; }
  hal::Status set_led(bool on) noexcept;

 private:
  void on_deactivate() noexcept override;
  SafetyIoParams p_;
  GpioLines& lines_;
  const hal::Clock& clock_;
  int estop_ = -1, enable_ = -1, reset_ = -1, motor_ = -1, led_ = -1;
  bool motor_on_ = false;
  bool raw_pressed_ = true, pressed_ = true;  // until the line has been read: pressed
  hal::timestamp_ns released_since_ = 0;
  std::uint32_t seq_ = 0;
  hal::CounterSet<3> counters_{{"estop_presses", "estop_bounces", "line_errors"}};
};

}  // namespace robot::drivers::gpio
