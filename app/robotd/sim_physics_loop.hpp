#pragma once
#include "app/runtime/loop_body.hpp"
#include "hal_sim/sim_world.hpp"

namespace robot::app {

// Steps the simulated world: the simulator's own loop, scheduled like any other.
class SimPhysicsLoop final : public runtime::LoopBody {
 public:
  explicit SimPhysicsLoop(sim::SimWorld& w) : world_(w) {}
  void step(hal::timestamp_ns now) noexcept override { world_.step(now); }

 private:
  sim::SimWorld& world_;
};

}  // namespace robot::app
