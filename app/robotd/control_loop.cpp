#include "app/robotd/control_loop.hpp"

#include <algorithm>
#include <cmath>

namespace robot::app {

ControlLoop::ControlLoop(const RobotConfig& cfg, hal::Mailbox<hal::WheelState>& wheels_in,
                         hal::Mailbox<hal::BaseCommand>& commands_out, hal::Mailbox<ControlSnapshot>& snapshot_out,
                         hal::DigitalInputDevice* inputs, const std::atomic<std::uint32_t>* external_resets,
                         SteeringClaim* steering, ClaimedMailbox<control::ObstacleAhead>* obstacles)
    : period_s_(1.0 / cfg.control_loop.rate_hz),
      // Five base I/O periods without a reading: the feedback is stale and the robot must stop.
      wheel_timeout_ns_(5 * hal::period_from_rate_hz(cfg.base_io_loop.rate_hz)),
      wheels_in_(wheels_in),
      commands_out_(commands_out),
      snapshot_out_(snapshot_out),
      inputs_(inputs),
      external_resets_(external_resets),
      kinematics_(cfg.base.wheel_radius_m, cfg.base.wheel_separation_m, cfg.base.max_wheel_rate_radps),
      steering_(steering),
      steering_timeout_ns_(hal::from_seconds(cfg.steering_timeout_s)),
      obstacles_(obstacles),
      safety_limits_(cfg.safety) {
  odometry_.configure(cfg.odometry);
  const auto& start = cfg.sim.base.start;
  odometry_.reset({start.x_m, start.y_m, start.yaw_rad});
  mission_.configure(cfg.waypoints, cfg.mission);
  controller_.configure(cfg.gains, cfg.limits);
  safety_limits_.obstacle.enabled = false;  // until a pipeline feeds it
  safety_.configure(safety_limits_);
}

void ControlLoop::enable_obstacle_stop() {
  safety_limits_.obstacle.enabled = true;
  safety_.configure(safety_limits_);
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
    // How long the base took to stop after the e-stop, as its encoders saw it.
    if (estop_press_ns_ >= 0 && std::abs(ws.velocity_radps[hal::kLeft]) < 0.05 && std::abs(ws.velocity_radps[hal::kRight]) < 0.05) {
      estop_to_standstill_s_ = hal::to_seconds(ws.timestamp_ns - estop_press_ns_);
      estop_press_ns_ = -1;
    }
  }
  const bool stale = last_wheel_ns_ < 0 || now - last_wheel_ns_ > wheel_timeout_ns_;
  if (stale && !wheel_stale_ && last_wheel_ns_ >= 0) ++wheel_timeouts_;
  wheel_stale_ = stale;
  // A glitch holds the robot still and passes; feedback gone for a second (the bus, the drives or
  // their power lost: the drives' master then has nothing to report, not even its fault) is a
  // drive fault, latched like any other and reset by the operator once the drives answer again.
  constexpr hal::duration_ns kFeedbackLost = hal::kNsPerS;
  feedback_lost_ = last_wheel_ns_ >= 0 && now - last_wheel_ns_ > kFeedbackLost;

  bool line_request = false;
  if (inputs_) {
    hal::DigitalInputs& di = inputs_read_;
    // A failed read is treated as a pressed e-stop and a switched-off enable: the input's silence
    // is not permission to drive. Nor is it a reset: edges count only between two good readings.
    inputs_read_ok_ = inputs_->read(di) == hal::Status::Ok;
    if (inputs_read_ok_) {
      if (di.estop_pressed && !estop_) {
        estop_press_ns_ = now;
        estop_speed_mps_ = odometry_.estimate().velocity.linear_mps;
      }
      estop_ = di.estop_pressed;
      enable_switch_ = di.enable_switch;
      line_request = (di.reset_button && !last_reset_button_) || (di.enable_switch && !last_enable_switch_);
      last_reset_button_ = di.reset_button;
      last_enable_switch_ = di.enable_switch;
    } else {
      estop_ = true;
      enable_switch_ = false;
    }
  }
  handle_resets(now, line_request);

  // 2. Decide.
  const control::OdometryEstimate& od = odometry_.estimate();
  control::BodyVelocity cmd;
  if (steering_ && steering_->claimed()) {
    cmd = steer(now, stale);
    if (steering_cmd_.done && mission_done_ns_ == 0) mission_done_ns_ = now;
  } else if (!stale && mission_.step(od.pose)) {
    const control::Waypoint& g = mission_.goal();
    cmd = controller_.go_to_goal(od.pose, g.x_m, g.y_m, period_s_);
  } else {
    cmd = controller_.stop(period_s_);
    if (mission_.done() && mission_done_ns_ == 0) mission_done_ns_ = now;
  }

  // 3. Guard and actuate.
  control::ObstacleAhead obstacle;
  if (obstacles_ && obstacles_->mailbox().read(obstacle)) safety_.on_obstacle(obstacle);
  safety_.on_command(cmd, now);
  control::SafetyOutput out = safety_.step(now, estop_, wheel_fault_ || feedback_lost_);
  const bool latched = out.state == control::SafetyState::EStopLatched || out.state == control::SafetyState::DriveFaultLatched;
  drive_motor_enable(latched);
  if (stale || !enable_switch_ || !motor_enable_) {
    // No feedback, the enable switch off, or no motor power: hold still, without latching; it
    // resumes when the feedback, the switch or the power returns.
    out.enable = false;
    out.command = {};
  }
  if (!out.enable) controller_.reset();  // resume from standstill, within the acceleration limits
  else if (out.obstacle_limited) controller_.reset(out.command);  // accelerate from the speed actually driven
  control::WheelRates wheels = kinematics_.to_wheels(out.command);
  kinematics_.saturate(wheels);

  hal::BaseCommand bc;
  bc.timestamp_ns = now;
  bc.sequence = ++seq_;
  bc.wheel_rate_radps[hal::kLeft] = out.enable ? wheels.left_radps : 0.0;
  bc.wheel_rate_radps[hal::kRight] = out.enable ? wheels.right_radps : 0.0;
  bc.enable = out.enable;
  bc.fault_reset = fault_reset_seq_;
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
  snap.mission_done = steering_ && steering_->claimed() ? steering_cmd_.done : mission_.done();
  snap.steering_fresh = steering_fresh_;
  snap.steering_timeouts = steering_timeouts_;
  snap.steering_rejected = steering_rejected_;
  snap.mission_done_ns = mission_done_ns_;
  snap.wheel_feedback_timeouts = wheel_timeouts_;
  snap.odometry_rejected_steps = odometry_.rejected_steps();
  snap.resets_requested = resets_requested_;
  snap.resets_accepted = resets_accepted_;
  snap.resets_refused = resets_refused_;
  snap.last_reset_refusal = last_refusal_;
  snap.external_resets_done = external_done_;
  snap.motor_enable = motor_enable_;
  snap.motor_enable_drops = motor_enable_drops_;
  snap.enable_switch = enable_switch_;
  snap.estop_to_standstill_s = estop_to_standstill_s_;
  snap.estop_speed_mps = estop_speed_mps_;
  snap.inputs_present = inputs_ != nullptr;
  snap.inputs_read_ok = inputs_read_ok_;
  snap.inputs = inputs_read_;
  snapshot_out_.publish(snap);
  if (feed_) feed_->try_push(snap);
}

control::BodyVelocity ControlLoop::steer(hal::timestamp_ns now, bool stale) noexcept {
  const bool got = steering_->mailbox().read(steering_cmd_);
  const SteeringCommand& sc = steering_cmd_;
  // A command stamped in the future is as untrustworthy as an old one (a clock mix-up upstream).
  const bool fresh = sc.timestamp_ns > 0 && now - sc.timestamp_ns <= steering_timeout_ns_ && sc.timestamp_ns <= now + steering_timeout_ns_;
  if (steering_fresh_ && !fresh) ++steering_timeouts_;
  steering_fresh_ = fresh;
  const bool finite = std::isfinite(sc.linear_mps) && std::isfinite(sc.angular_radps);
  if (got && !finite) ++steering_rejected_;
  if (stale || !fresh || sc.hold || !finite) return controller_.stop(period_s_);
  return controller_.track({sc.linear_mps, sc.angular_radps}, period_s_);
}

void ControlLoop::handle_resets(hal::timestamp_ns now, bool line_request) noexcept {
  // A request is an edge, never a level: holding the button (or a stuck line) asks once.
  bool requested = line_request;
  if (external_resets_) {
    const std::uint32_t n = external_resets_->load(std::memory_order_acquire);
    if (n != external_seen_) {
      external_seen_ = n;
      external_pending_ = n;
      requested = true;
    }
  }
  if (requested && estop_) {
    // The e-stop first, then the reset: a request made while it is pressed is refused at once, not
    // kept waiting for a release that would then restart the robot with no deliberate act.
    ++resets_requested_;
    ++resets_refused_;
    last_refusal_ = "estop_pressed";
    reset_pending_ = false;
    external_done_ = external_pending_;
    return;
  }
  if (requested) {
    ++resets_requested_;
    ++fault_reset_seq_;  // the drives clear their latch if its cause has gone
    reset_pending_ = true;
    reset_deadline_ = now + hal::kNsPerS;
  }
  if (!reset_pending_) return;
  // The drives' answer takes a base I/O cycle or two to come back in the wheel state: keep asking
  // the supervisor until both agree or the second is over.
  if (safety_.request_reset(estop_, wheel_fault_ || feedback_lost_)) {
    ++resets_accepted_;
    last_refusal_ = "";
  } else if (now >= reset_deadline_) {
    ++resets_refused_;
    last_refusal_ = estop_ ? "estop_pressed" : (feedback_lost_ ? "no_wheel_feedback" : "drive_fault");
  } else {
    return;
  }
  reset_pending_ = false;
  external_done_ = external_pending_;
}

void ControlLoop::drive_motor_enable(bool latched) noexcept {
  const bool want = !estop_ && !latched && enable_switch_;
  if (motor_enable_known_ && want == motor_enable_) return;
  if (!inputs_) {
    motor_enable_ = want;
    motor_enable_known_ = true;
    return;
  }
  // Written on a change only (a line write is a system call); retried next cycle if it failed.
  if (inputs_->set_motor_enable(want) != hal::Status::Ok) {
    motor_enable_known_ = false;
    if (!want) motor_enable_ = false;  // count the drop as done: the loop holds the base still anyway
    return;
  }
  if (motor_enable_ && !want) ++motor_enable_drops_;
  motor_enable_ = want;
  motor_enable_known_ = true;
}

}  // namespace robot::app
