#include "control/safety_supervisor.hpp"

#include <algorithm>
#include <cmath>

namespace robot::control {

void SafetySupervisor::reset() {
  cmd_ = {};
  cmd_stamp_ = 0;
  have_cmd_ = false;
  state_ = SafetyState::CommandTimeout;
  counters_ = {};
  obstacle_stopped_ = false;
}

void SafetySupervisor::on_command(const BodyVelocity& cmd, hal::timestamp_ns stamp) {
  if (!std::isfinite(cmd.linear_mps) || !std::isfinite(cmd.angular_radps)) {
    ++counters_.rejected_non_finite;  // keep the previous command ageing towards the timeout
    return;
  }
  cmd_ = cmd;
  cmd_stamp_ = stamp;
  have_cmd_ = true;
}

SafetyOutput SafetySupervisor::step(hal::timestamp_ns now, bool estop_pressed, bool drive_fault) {
  if (estop_pressed && state_ != SafetyState::EStopLatched) {
    state_ = SafetyState::EStopLatched;
    ++counters_.estops;
  }
  if (drive_fault && state_ != SafetyState::EStopLatched && state_ != SafetyState::DriveFaultLatched) {
    state_ = SafetyState::DriveFaultLatched;
    ++counters_.drive_faults;
  }
  SafetyOutput out;
  if (state_ == SafetyState::EStopLatched || state_ == SafetyState::DriveFaultLatched) {
    out.state = state_;
    return out;
  }
  const bool stale = !have_cmd_ || (now - cmd_stamp_) > hal::from_seconds(limits_.command_timeout_s);
  if (stale) {
    if (state_ == SafetyState::Ok) ++counters_.timeouts;
    state_ = SafetyState::CommandTimeout;
    out.state = state_;
    return out;
  }
  state_ = SafetyState::Ok;
  out.state = state_;
  out.enable = true;
  out.command.linear_mps = std::clamp(cmd_.linear_mps, -limits_.max_reverse_speed_mps, limits_.max_speed_mps);
  out.command.angular_radps = std::clamp(cmd_.angular_radps, -limits_.max_yaw_rate_radps, limits_.max_yaw_rate_radps);
  out.clamped = out.command.linear_mps != cmd_.linear_mps || out.command.angular_radps != cmd_.angular_radps;
  if (out.clamped) ++counters_.clamped;
  out.obstacle = obstacle_.evaluate(now);
  if (out.command.linear_mps > 0) {
    const ObstacleAhead& r = obstacle_.last();
    if (r.found && r.healthy) counters_.obstacle_min_clearance_m = std::min(counters_.obstacle_min_clearance_m, r.clearance_m);
    if (out.command.linear_mps > out.obstacle.speed_cap_mps) {
      out.command.linear_mps = out.obstacle.speed_cap_mps;
      out.obstacle_limited = true;
      ++counters_.obstacle_limited_cycles;
      if (out.obstacle.blind) ++counters_.obstacle_blind_cycles;
    }
  }
  const bool stopped = out.obstacle_limited && out.obstacle.stopping;
  if (stopped && !obstacle_stopped_) ++counters_.obstacle_stops;
  obstacle_stopped_ = stopped;
  return out;
}

bool SafetySupervisor::request_reset(bool estop_pressed, bool drive_fault) {
  if (estop_pressed || drive_fault) return false;
  if (state_ == SafetyState::EStopLatched || state_ == SafetyState::DriveFaultLatched) {
    state_ = SafetyState::CommandTimeout;  // needs a fresh command before it drives again
    have_cmd_ = false;
  }
  return true;
}

}  // namespace robot::control
