#pragma once
// GPIO lines in memory, with the same semantics as the kernel's: named lines, a request makes a
// line busy, inputs queue their edges, outputs hold their level. Tests and the simulator drive
// the inputs (set_input) and look at the outputs (output_level).
#include <string>
#include <vector>

#include "drivers/gpio/gpio_lines.hpp"

namespace robot::drivers::gpio {

class EmulatedLines final : public GpioLines {
 public:
  // Declares a line that exists on the emulated chip (start-up only).
  void add_line(const std::string& name, bool level = false);
  // Drives an input line; an edge is queued when the level changes.
  void set_input(const std::string& name, bool level);
  bool output_level(const std::string& name) const;

  hal::Status request_input(const char* name, int& handle) noexcept override;
  hal::Status request_output(const char* name, bool initial, int& handle) noexcept override;
  hal::Status get(int handle, bool& level) noexcept override;
  hal::Status set(int handle, bool level) noexcept override;
  hal::Status next_event(int handle, LineEvent& ev) noexcept override;
  void release_all() noexcept override;

 private:
  struct Line {
    std::string name;
    bool level = false;
    bool requested = false, output = false;
    std::vector<bool> edges;  // rising?
    std::size_t next_edge = 0;
  };
  Line* find(const std::string& name);
  std::vector<Line> lines_;
};

}  // namespace robot::drivers::gpio
