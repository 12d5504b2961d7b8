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
  bool reset = false;
  for (const ResetEvent& e : reset_events_) reset |= (t >= e.at_s && t < e.at_s + 0.2);
  inputs_.set_reset(reset);
  inputs_.set_time(now);
  base_.set_motor_power(inputs_.motor_enabled());

  if (dt > 0) base_.physics_step(now, dt);
  const DiffDriveTruth& bt = base_.truth();
  GroundTruth gt;
  gt.timestamp_ns = now;
  gt.pose = bt.pose;
  gt.linear_mps = bt.linear_mps;
  gt.angular_radps = bt.angular_radps;
  gt.distance_m = bt.distance_m;
  // Accelerations from the wheels' (smooth, motor-lagged) motion: the slip model's step-to-step
  // noise is not a physical acceleration an IMU would feel.
  const auto& mp = base_.params_model();
  const double v_wheel = 0.5 * mp.wheel_radius_m * (bt.wheel_rate_radps[0] + bt.wheel_rate_radps[1]);
  const double w_wheel = mp.wheel_radius_m * (bt.wheel_rate_radps[1] - bt.wheel_rate_radps[0]) / mp.wheel_separation_m;
  if (dt > 0) {
    gt.linear_accel_mps2 = (v_wheel - last_v_) / dt;
    gt.angular_accel_radps2 = (w_wheel - last_w_) / dt;
  }
  last_v_ = v_wheel;
  last_w_ = w_wheel;
  for (SimSensor* s : sensors_) s->sim_step(now, gt);
  truth_out_.publish(gt);
  for (auto& m : subscribers_) m.publish(gt);
}

}  // namespace robot::sim
