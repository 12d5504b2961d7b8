#include "hal_sim/sim_digital_inputs.hpp"

namespace robot::sim {

hal::Status SimDigitalInputs::read(hal::DigitalInputs& out) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  out.timestamp_ns = now_.load(std::memory_order_relaxed);
  out.sequence = ++seq_;
  out.estop_pressed = estop_.load(std::memory_order_relaxed);
  out.enable_switch = true;
  out.reset_button = reset_.load(std::memory_order_relaxed);
  if (out.estop_pressed != last_estop_) counters_.increment(0);
  last_estop_ = out.estop_pressed;
  return hal::Status::Ok;
}

}  // namespace robot::sim
