#pragma once
// Dead reckoning from wheel encoder positions, with a covariance that grows with the distance each
// wheel rolls (the usual proportional-slip model: var = k * |ds| per wheel).
#include <Eigen/Core>

#include "control/diff_drive_kinematics.hpp"
#include "control/pose2d.hpp"

namespace robot::control {

struct WheelOdometryParams {
  double wheel_radius_m = 0.1;
  double wheel_separation_m = 0.5;
  double slip_variance_per_m = 1e-4;  // m^2 of wheel travel error per m rolled
  double max_wheel_step_rad = 10.0;   // a larger jump between readings is rejected as a glitch
};

struct OdometryEstimate {
  Pose2d pose;
  BodyVelocity velocity;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // of (x, y, yaw)
  double distance_m = 0;                                  // path length travelled
  bool healthy = false;                                   // false until two readings or after a glitch
};

class WheelOdometry {
 public:
  void configure(const WheelOdometryParams& p) { params_ = p; reset(); }
  void reset(const Pose2d& start = {});
  // Feeds one encoder reading (unwrapped wheel angles) taken dt_s after the previous one.
  const OdometryEstimate& update(double left_rad, double right_rad, double dt_s);
  const OdometryEstimate& estimate() const { return est_; }
  unsigned rejected_steps() const { return rejected_; }

 private:
  WheelOdometryParams params_;
  OdometryEstimate est_;
  double last_left_ = 0;
  double last_right_ = 0;
  bool have_last_ = false;
  unsigned rejected_ = 0;
};

}  // namespace robot::control
