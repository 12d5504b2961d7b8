#pragma once
// Simulated e-stop and enable inputs. The scenario (or a test) presses and releases them.
#include <atomic>
#include <span>

#include "drivers/hal/counters.hpp"
#include "drivers/hal/device.hpp"
#include "drivers/hal/device_base.hpp"

namespace robot::sim {

class SimDigitalInputs final : public hal::DeviceBase<hal::DigitalInputDevice> {
 public:
  const char* name() const noexcept override { return "sim_inputs"; }
  hal::Status configure() noexcept override { return configured(); }
  std::span<const hal::NamedCounter> counters() const noexcept override { return counters_.all(); }
  hal::Status read(hal::DigitalInputs& out) noexcept override;

  hal::Status set_motor_enable(bool on) noexcept override {
    motor_.store(on, std::memory_order_relaxed);
    return hal::Status::Ok;
  }
  // The motors have power (the simulated base holds still without it, as a real one does).
  bool motor_enabled() const noexcept { return motor_.load(std::memory_order_relaxed); }

  void set_estop(bool pressed) noexcept { estop_.store(pressed, std::memory_order_relaxed); }
  void set_reset(bool pressed) noexcept { reset_.store(pressed, std::memory_order_relaxed); }
  bool reset_pressed() const noexcept { return reset_.load(std::memory_order_relaxed); }
  void set_time(hal::timestamp_ns now) noexcept { now_.store(now, std::memory_order_relaxed); }
  // The scenario's e-stop as it is now (what a twin wires onto its emulated line).
  bool estop_pressed() const noexcept { return estop_.load(std::memory_order_relaxed); }

 private:
  std::atomic<bool> estop_{false};
  std::atomic<bool> reset_{false};
  std::atomic<bool> motor_{true};  // until robotd says otherwise (tests drive the base directly)
  std::atomic<hal::timestamp_ns> now_{0};
  std::uint32_t seq_ = 0;
  bool last_estop_ = false;
  hal::CounterSet<1> counters_{{"estop_edges"}};
};

}  // namespace robot::sim
