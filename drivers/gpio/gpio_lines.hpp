#pragma once
// GPIO lines found by name: inputs with edge events, outputs with a default level. Implemented on
// libgpiod 1.6 for the robot (libgpiod_lines) and in memory for tests and the simulator
// (emulated_lines). Non-blocking throughout.
#include <cstdint>

#include "drivers/hal/status.hpp"

namespace robot::drivers::gpio {

struct LineEvent {
  bool rising = false;
};

class GpioLines {
 public:
  virtual ~GpioLines() = default;
  // Requests a named line as an input reporting both edges; handle identifies it afterwards.
  virtual hal::Status request_input(const char* name, int& handle) noexcept = 0;
  virtual hal::Status request_output(const char* name, bool initial, int& handle) noexcept = 0;
  virtual hal::Status get(int handle, bool& level) noexcept = 0;
  virtual hal::Status set(int handle, bool level) noexcept = 0;
  // Next queued edge of an input: Ok, or NoData when none is waiting.
  virtual hal::Status next_event(int handle, LineEvent& ev) noexcept = 0;
  virtual void release_all() noexcept = 0;
};

}  // namespace robot::drivers::gpio
