#include "hal_sim/sim_world.hpp"

namespace robot::sim {

SimWorld::SimWorld(const SimBaseParams& base) : base_(base) {}

void SimWorld::step(hal::timestamp_ns now) noexcept {
  if (last_ns_ < 0) {
    start_ns_ = now;
    last_ns_ = now;
  }
  const double dt = hal::to_seconds(now - last_ns_);
  last_ns_ = now;

  const double t = hal::to_seconds(now - start_ns_);
  bool pressed = false;
  for (const EStopEvent& e : estop_events_) pressed |= (t >= e.at_s && t < e.at_s + e.duration_s);
  inputs_.set_estop(pressed);
  inputs_.set_time(now);

  if (dt > 0) base_.physics_step(now, dt);
  const DiffDriveTruth& bt = base_.truth();
  GroundTruth gt{now, bt.pose, bt.linear_mps, bt.angular_radps, bt.distance_m};
  for (SimSensor* s : sensors_) s->sim_step(now, gt);
  truth_out_.publish(gt);
}

}  // namespace robot::sim
