#include "control/wheel_odometry.hpp"

#include <cmath>

namespace robot::control {

void WheelOdometry::reset(const Pose2d& start) {
  est_ = OdometryEstimate{};
  est_.pose = start;
  have_last_ = false;
  rejected_ = 0;
}

const OdometryEstimate& WheelOdometry::update(double left_rad, double right_rad, double dt_s) {
  if (!have_last_) {
    last_left_ = left_rad;
    last_right_ = right_rad;
    have_last_ = true;
    return est_;
  }
  const double dl_rad = left_rad - last_left_;
  const double dr_rad = right_rad - last_right_;
  last_left_ = left_rad;
  last_right_ = right_rad;
  if (!std::isfinite(dl_rad) || !std::isfinite(dr_rad) || std::abs(dl_rad) > params_.max_wheel_step_rad ||
      std::abs(dr_rad) > params_.max_wheel_step_rad) {
    ++rejected_;
    est_.healthy = false;
    return est_;
  }
  const double r = params_.wheel_radius_m;
  const double b = params_.wheel_separation_m;
  const double dsl = dl_rad * r;
  const double dsr = dr_rad * r;
  const double ds = 0.5 * (dsl + dsr);
  const double dth = (dsr - dsl) / b;

  // Midpoint integration: exact for the straight case and second-order accurate on arcs.
  const double th_mid = est_.pose.yaw_rad + 0.5 * dth;
  const double c = std::cos(th_mid);
  const double s = std::sin(th_mid);

  Eigen::Matrix3d F;
  F << 1, 0, -ds * s, 0, 1, ds * c, 0, 0, 1;
  Eigen::Matrix<double, 3, 2> G;  // d(pose)/d(dsl, dsr)
  G << 0.5 * c + ds * s / (2 * b), 0.5 * c - ds * s / (2 * b), 0.5 * s - ds * c / (2 * b),
      0.5 * s + ds * c / (2 * b), -1.0 / b, 1.0 / b;
  Eigen::Matrix2d Q = Eigen::Matrix2d::Zero();
  Q(0, 0) = params_.slip_variance_per_m * std::abs(dsl);
  Q(1, 1) = params_.slip_variance_per_m * std::abs(dsr);
  est_.covariance = F * est_.covariance * F.transpose() + G * Q * G.transpose();

  est_.pose.x_m += ds * c;
  est_.pose.y_m += ds * s;
  est_.pose.yaw_rad = wrap_angle(est_.pose.yaw_rad + dth);
  est_.distance_m += std::abs(ds);
  if (dt_s > 0) est_.velocity = {ds / dt_s, dth / dt_s};
  est_.healthy = true;
  return est_;
}

}  // namespace robot::control
