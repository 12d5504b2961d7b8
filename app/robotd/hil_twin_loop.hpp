#pragma once
#include "app/runtime/loop_body.hpp"
#include "hal_sim/twins/hil_twins.hpp"

namespace robot::app {

// Steps the hardware-in-the-loop twins after the world: the simulator's side of the wires.
class HilTwinLoop final : public runtime::LoopBody {
 public:
  explicit HilTwinLoop(sim::HilTwins& t) : twins_(t) {}
  void step(hal::timestamp_ns now) noexcept override { twins_.step(now); }

 private:
  sim::HilTwins& twins_;
};

}  // namespace robot::app
