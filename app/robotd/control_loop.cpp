#include "app/robotd/control_loop.hpp"

#include <algorithm>
#include <cmath>

namespace robot::app {

ControlLoop::ControlLoop(const RobotConfig& cfg, hal::Mailbox<hal::WheelState>& wheels_in,
                         hal::Mailbox<hal::BaseCommand>& commands_out, hal::Mailbox<ControlSnapshot>& snapshot_out,
                         hal::DigitalInputDevice* inputs)
    : period_s_(1.0 / cfg.control_loop.rate_hz),
      // Five base I/O periods without a reading: the feedback is stale and the robot must stop.
      wheel_timeout_ns_(5 * hal::period_from_rate_hz(cfg.base_io_loop.rate_hz)),
      wheels_in_(wheels_in),
      commands_out_(commands_out),
      snapshot_out_(snapshot_out),
      inputs_(inputs),
      kinematics_(cfg.base.wheel_radius_m, cfg.base.wheel_separation_m, cfg.base.max_wheel_rate_radps) {
  odometry_.configure(cfg.odometry);
  const auto& start = cfg.sim.base.start;
  odometry_.reset({start.x_m, start.y_m, start.yaw_rad});
  mission_.configure(cfg.waypoints, cfg.mission);
  controller_.configure(cfg.gains, cfg.limits);
  safety_.configure(cfg.safety);
}

void ControlLoop::step(hal::timestamp_ns now) noexcept {
  ++cycle_;
  // 1. Feedback.
  hal::WheelState ws;
  if (wheels_in_.read(ws) && ws.timestamp_ns != last_wheel_ns_) {
    const double dt = last_wheel_ns_ < 0 ? 0.0 : hal::to_seconds(ws.timestamp_ns - last_wheel_ns_);
    odometry_.update(ws.position_rad[hal::kLeft], ws.position_rad[hal::kRight], dt);
    wheel_fault_ = ws.fault;
    last_wheel_ns_ = ws.timestamp_ns;
  }
  const bool stale = last_wheel_ns_ < 0 || now - last_wheel_ns_ > wheel_timeout_ns_;
  if (stale && !wheel_stale_ && last_wheel_ns_ >= 0) ++wheel_timeouts_;
  wheel_stale_ = stale;

  if (inputs_) {
    hal::DigitalInputs di;
    // A failed read is treated as a pressed e-stop: the input's silence is not permission to drive.
    estop_ = inputs_->read(di) == hal::Status::Ok ? di.estop_pressed : true;
  }

  // 2. Decide.
  const control::OdometryEstimate& od = odometry_.estimate();
  control::BodyVelocity cmd;
  if (!stale && mission_.step(od.pose)) {
    const control::Waypoint& g = mission_.goal();
    cmd = controller_.go_to_goal(od.pose, g.x_m, g.y_m, period_s_);
  } else {
    cmd = controller_.stop(period_s_);
    if (mission_.done() && mission_done_ns_ == 0) mission_done_ns_ = now;
  }

  // 3. Guard and actuate.
  safety_.on_command(cmd, now);
  control::SafetyOutput out = safety_.step(now, estop_, wheel_fault_);
  if (stale) {  // no feedback: hold still, but do not latch; it resumes when readings return
    out.enable = false;
    out.command = {};
  }
  if (!out.enable) controller_.reset();  // resume from standstill, within the acceleration limits
  control::WheelRates wheels = kinematics_.to_wheels(out.command);
  kinematics_.saturate(wheels);

  hal::BaseCommand bc;
  bc.timestamp_ns = now;
  bc.sequence = ++seq_;
  bc.wheel_rate_radps[hal::kLeft] = out.enable ? wheels.left_radps : 0.0;
  bc.wheel_rate_radps[hal::kRight] = out.enable ? wheels.right_radps : 0.0;
  bc.enable = out.enable;
  commands_out_.publish(bc);

  ControlSnapshot snap;
  snap.timestamp_ns = now;
  snap.cycle = cycle_;
  snap.odom_pose = od.pose;
  snap.odom_linear_mps = od.velocity.linear_mps;
  snap.odom_angular_radps = od.velocity.angular_radps;
  snap.odom_distance_m = od.distance_m;
  const double a = od.covariance(0, 0), b = od.covariance(0, 1), d = od.covariance(1, 1);
  snap.odom_position_sigma_m = std::sqrt(std::max(0.0, 0.5 * (a + d) + std::sqrt(0.25 * (a - d) * (a - d) + b * b)));
  snap.odom_healthy = od.healthy && !stale;
  snap.commanded_linear_mps = out.command.linear_mps;
  snap.commanded_angular_radps = out.command.angular_radps;
  snap.safety_state = out.state;
  snap.safety = safety_.counters();
  snap.waypoint_index = static_cast<std::uint32_t>(mission_.reached());
  snap.waypoints_total = static_cast<std::uint32_t>(mission_.size());
  snap.mission_done = mission_.done();
  snap.mission_done_ns = mission_done_ns_;
  snap.wheel_feedback_timeouts = wheel_timeouts_;
  snap.odometry_rejected_steps = odometry_.rejected_steps();
  snapshot_out_.publish(snap);
  if (feed_) feed_->try_push(snap);
}

}  // namespace robot::app
