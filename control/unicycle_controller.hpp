#pragma once
// The unicycle P-controller: v = k1 * (d - d_desired), omega = k2 * phi, then shaped by the
// speed, acceleration and yaw-rate limits. Two forms share the shaping: go-to-goal (a point in the
// odom frame) and follow-target (a range and bearing measured from the robot, e.g. a person).
#include "control/diff_drive_kinematics.hpp"
#include "control/pose2d.hpp"

namespace robot::control {

struct UnicycleGains {
  double k_distance_per_s = 0.8;  // k1
  double k_heading_per_s = 2.0;   // k2
  // Forward speed is scaled by cos(phi) (and zero beyond +-90 deg) so the robot turns towards
  // the goal before it drives, instead of circling it.
  bool slow_down_off_heading = true;
};

struct UnicycleLimits {
  double max_speed_mps = 0.8;
  double max_reverse_speed_mps = 0.0;  // 0: never backs up
  double max_accel_mps2 = 0.5;
  double max_decel_mps2 = 0.8;
  double max_yaw_rate_radps = 1.5;
  double max_yaw_accel_radps2 = 3.0;
};

class UnicycleController {
 public:
  void configure(const UnicycleGains& g, const UnicycleLimits& l) { gains_ = g; limits_ = l; reset(); }
  void reset(const BodyVelocity& current = {}) { last_ = current; }

  BodyVelocity go_to_goal(const Pose2d& pose, double goal_x_m, double goal_y_m, double dt_s);
  BodyVelocity follow_target(double range_m, double bearing_rad, double desired_range_m, double dt_s);
  // A velocity wished by a behaviour (a pipeline's steering), shaped by the same limits.
  BodyVelocity track(const BodyVelocity& wish, double dt_s) { return shape(wish, dt_s, -1.0); }
  // A commanded stop that still respects the deceleration limits.
  BodyVelocity stop(double dt_s) { return shape({0, 0}, dt_s, -1.0); }

  const BodyVelocity& last() const { return last_; }
  const UnicycleLimits& limits() const { return limits_; }

 private:
  BodyVelocity raw_command(double error_m, double phi_rad) const;
  // stopping_distance_m < 0: no stopping constraint.
  BodyVelocity shape(BodyVelocity raw, double dt_s, double stopping_distance_m);

  UnicycleGains gains_;
  UnicycleLimits limits_;
  BodyVelocity last_;
};

}  // namespace robot::control
