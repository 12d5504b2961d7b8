#include "control/person_follower.hpp"

#include <algorithm>
#include <cmath>

namespace robot::control {

const char* to_string(FollowMode m) {
  switch (m) {
    case FollowMode::Waiting: return "waiting";
    case FollowMode::Following: return "following";
    case FollowMode::Turning: return "turning";
    case FollowMode::Searching: return "searching";
    case FollowMode::GaveUp: return "gave_up";
  }
  return "?";
}

void PersonFollower::reset() {
  mode_ = FollowMode::Waiting;
  last_seen_ns_ = last_step_ns_ = last_obs_ns_ = -1;
  last_bearing_ = last_distance_ = turned_rad_ = target_speed_ = 0;
}

FollowCommand PersonFollower::step(std::int64_t now_ns, const FollowObservation& obs) noexcept {
  const double dt = last_step_ns_ < 0 ? 0.0 : std::clamp(1e-9 * static_cast<double>(now_ns - last_step_ns_), 0.0, 0.5);
  last_step_ns_ = now_ns;
  FollowCommand c;
  const bool fresh = obs.valid && 1e-9 * static_cast<double>(now_ns - obs.timestamp_ns) <= p_.lost_after_s;
  const bool confident = fresh && obs.confidence >= p_.min_confidence && std::isfinite(obs.distance_m) && obs.distance_m > 0;
  if (confident) {
    // The person's own speed along the line of sight: the range rate plus the robot's speed
    // (projected), once per new observation, low-passed.
    if (obs.timestamp_ns != last_obs_ns_) {
      if (last_obs_ns_ >= 0 && last_seen_ns_ == last_obs_ns_) {
        const double odt = 1e-9 * static_cast<double>(obs.timestamp_ns - last_obs_ns_);
        if (odt > 1e-3 && odt < 0.5) {
          const double v_person = (obs.distance_m - last_distance_) / odt + obs.robot_speed_mps * std::cos(obs.bearing_rad);
          const double a = std::min(1.0, odt / std::max(p_.speed_filter_s, 1e-3));
          target_speed_ += a * (std::clamp(v_person, -1.5, 2.5) - target_speed_);
        }
      }
      last_obs_ns_ = obs.timestamp_ns;
      last_seen_ns_ = obs.timestamp_ns;
      last_distance_ = obs.distance_m;
      last_bearing_ = obs.bearing_rad;
    }
    mode_ = FollowMode::Following;
    turned_rad_ = 0;
    const double err = obs.distance_m - p_.desired_distance_m;
    double v = p_.k_distance_per_s * err + p_.feed_forward * std::max(0.0, target_speed_);
    // Braking cap: the speed beyond the person's own from which the robot still stops before d_desired.
    v = std::min(v, std::max(0.0, target_speed_) + std::sqrt(2.0 * p_.braking_decel_mps2 * std::max(0.0, err)));
    // No clamp at zero: nearer than desired (and not walking away fast enough to open the gap by
    // itself) the law goes negative and the robot backs off, continuously through d_desired.
    if (obs.distance_m < p_.too_close_m) v = std::min(v, p_.k_distance_per_s * err);
    const double phi = std::abs(obs.bearing_rad) < p_.bearing_deadband_rad ? 0.0 : obs.bearing_rad;
    c.linear_mps = v;
    c.angular_radps = p_.k_bearing_per_s * phi;
    c.hold = false;
    c.mode = mode_;
    c.target_speed_mps = target_speed_;
    return c;
  }
  // Not confident: never drive towards it.
  if (mode_ == FollowMode::Waiting) return c;
  const double unseen = last_seen_ns_ < 0 ? 1e9 : 1e-9 * static_cast<double>(now_ns - last_seen_ns_);
  target_speed_ = 0;
  if (mode_ == FollowMode::Following) mode_ = unseen >= p_.lost_after_s ? FollowMode::Turning : FollowMode::Following;
  if (unseen >= p_.give_up_s) mode_ = FollowMode::GaveUp;
  c.mode = mode_;
  c.hold = false;
  c.linear_mps = 0;
  switch (mode_) {
    case FollowMode::Following:  // a short gap: stand, keep facing where the person was
      c.angular_radps = 0;
      break;
    case FollowMode::Turning: {
      const double goal = std::abs(last_bearing_) + p_.lost_sweep_margin_rad;
      const double rate = std::copysign(p_.lost_turn_rate_radps, last_bearing_ == 0 ? 1.0 : last_bearing_);
      if (turned_rad_ < goal) {
        c.angular_radps = rate;
        turned_rad_ += std::abs(rate) * dt;
      } else {
        mode_ = FollowMode::Searching;
        c.mode = mode_;
      }
      break;
    }
    case FollowMode::Searching: break;  // stand still, facing the last bearing, until seen or given up
    case FollowMode::GaveUp:
    case FollowMode::Waiting: c.hold = true; break;
  }
  return c;
}

}  // namespace robot::control
