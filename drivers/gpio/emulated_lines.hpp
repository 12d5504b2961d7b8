#pragma once
// GPIO lines in memory, with the same semantics as the kernel's: named lines, a request makes a
// line busy, inputs queue their edges, outputs hold their level. Tests and the simulator drive
// the inputs (set_input) and look at the outputs (output_level). Lines are declared at start-up;
// afterwards one thread may drive the inputs while another (the robot's control loop) reads
// them: levels are atomics and edges go through a lock-free single-producer queue, as edges
// cross from an interrupt to a reader in the kernel.
#include <atomic>
#include <deque>
#include <string>

#include "drivers/gpio/gpio_lines.hpp"
#include "drivers/hal/spsc_queue.hpp"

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
    std::atomic<bool> level{false};
    std::atomic<bool> requested{false}, output{false};
    hal::SpscQueue<bool, 1024> edges;  // rising?
  };
  Line* find(const std::string& name);
  const Line* find(const std::string& name) const;
  Line* at(int handle);
  int index_of(const Line& l) const;
  std::deque<Line> lines_;  // deque: lines never move once declared
};

}  // namespace robot::drivers::gpio
