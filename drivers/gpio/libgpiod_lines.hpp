#pragma once
// GPIO lines through libgpiod 1.6 (lines looked up by name across all chips).
#include <vector>

#include "drivers/gpio/gpio_lines.hpp"

struct gpiod_line;

namespace robot::drivers::gpio {

class LibgpiodLines final : public GpioLines {
 public:
  ~LibgpiodLines() override { release_all(); }
  hal::Status request_input(const char* name, int& handle) noexcept override;
  hal::Status request_output(const char* name, bool initial, int& handle) noexcept override;
  hal::Status get(int handle, bool& level) noexcept override;
  hal::Status set(int handle, bool level) noexcept override;
  hal::Status next_event(int handle, LineEvent& ev) noexcept override;
  void release_all() noexcept override;

 private:
  gpiod_line* line(int handle) const;
  // Keeps a line whose request returned `requested` (0 = granted), or closes it.
  hal::Status keep(gpiod_line* l, int requested, int& handle) noexcept;
  std::vector<gpiod_line*> lines_;  // reserved at first use; requests happen at start-up
};

}  // namespace robot::drivers::gpio
