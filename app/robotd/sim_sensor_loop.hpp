#pragma once
// Runs one simulated sensor at its own rate: takes the newest ground truth and captures a frame or
// sample. Each sensor is its own loop, so a slow renderer never delays the base or the control loop.
#include "app/runtime/loop_body.hpp"
#include "drivers/hal/mailbox.hpp"
#include "hal_sim/sim_world.hpp"

namespace robot::app {

template <typename Sensor>
class SimSensorLoop final : public runtime::LoopBody {
 public:
  SimSensorLoop(Sensor& s, hal::Mailbox<sim::GroundTruth>& truth) : sensor_(s), truth_(truth) {}
  void step(hal::timestamp_ns now) noexcept override {
    if (truth_.read(last_)) have_truth_ = true;
    if (have_truth_) sensor_.capture(now, last_);
  }

 private:
  Sensor& sensor_;
  hal::Mailbox<sim::GroundTruth>& truth_;
  sim::GroundTruth last_{};
  bool have_truth_ = false;
};

}  // namespace robot::app
