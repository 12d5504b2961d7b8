#include "control/unicycle_controller.hpp"

#include <algorithm>
#include <cmath>

namespace robot::control {

namespace {
double step_towards(double from, double to, double max_up, double max_down) {
  // max_up bounds increases of |v| (acceleration), max_down bounds decreases (braking).
  const double delta = to - from;
  const bool speeding_up = std::abs(to) > std::abs(from) && (to * from >= 0);
  const double lim = speeding_up ? max_up : max_down;
  return from + std::clamp(delta, -lim, lim);
}
}  // namespace

BodyVelocity UnicycleController::raw_command(double error_m, double phi_rad) const {
  BodyVelocity cmd{gains_.k_distance_per_s * error_m, gains_.k_heading_per_s * phi_rad};
  if (gains_.slow_down_off_heading) cmd.linear_mps *= std::max(0.0, std::cos(phi_rad));
  return cmd;
}

BodyVelocity UnicycleController::go_to_goal(const Pose2d& pose, double goal_x_m, double goal_y_m, double dt_s) {
  const double d = distance(pose.x_m, pose.y_m, goal_x_m, goal_y_m);
  const double phi = wrap_angle(std::atan2(goal_y_m - pose.y_m, goal_x_m - pose.x_m) - pose.yaw_rad);
  return shape(raw_command(d, phi), dt_s, d);
}

BodyVelocity UnicycleController::follow_target(double range_m, double bearing_rad, double desired_range_m,
                                               double dt_s) {
  const double phi = wrap_angle(bearing_rad);
  const double stop = range_m > desired_range_m ? range_m - desired_range_m : 0.0;
  return shape(raw_command(range_m - desired_range_m, phi), dt_s, stop);
}

BodyVelocity UnicycleController::shape(BodyVelocity raw, double dt_s, double stopping_distance_m) {
  const UnicycleLimits& L = limits_;
  double v = std::clamp(raw.linear_mps, -L.max_reverse_speed_mps, L.max_speed_mps);
  if (stopping_distance_m >= 0 && v > 0) v = std::min(v, std::sqrt(2.0 * L.max_decel_mps2 * stopping_distance_m));
  double w = std::clamp(raw.angular_radps, -L.max_yaw_rate_radps, L.max_yaw_rate_radps);
  if (!std::isfinite(v) || !std::isfinite(w)) v = w = 0.0;  // never pass a NaN to the drives
  if (dt_s > 0) {
    v = step_towards(last_.linear_mps, v, L.max_accel_mps2 * dt_s, L.max_decel_mps2 * dt_s);
    w = step_towards(last_.angular_radps, w, L.max_yaw_accel_radps2 * dt_s, L.max_yaw_accel_radps2 * dt_s);
  }
  last_ = {v, w};
  return last_;
}

}  // namespace robot::control
