#pragma once
// Whether a rotation of the camera between two views without parallax is the base turning on the
// spot. The base turns about its vertical axis, which is the level forward camera's y (down in
// the image). A rotation mostly about another axis is the camera pitching and rolling on a robot
// that drove on through a view without parallax (a bare stretch, only far points): taught as a
// turn, the repeat run turned on the spot there, away from the route, and lost its view.
#include <cmath>

#include <Eigen/Geometry>

namespace robot::path_following {

// min_yaw_rad: the turn about the vertical that counts; min_axis_vertical: |y| of the rotation
// axis (0.9 admits a camera tilted up to 25 deg).
inline bool is_turn_on_spot(const Eigen::Matrix3d& R, double min_yaw_rad, double min_axis_vertical) {
  const Eigen::AngleAxisd aa(R);
  if (!(aa.angle() > 0)) return false;
  const double axis_y = aa.axis().y();
  return std::abs(aa.angle() * axis_y) >= min_yaw_rad && std::abs(axis_y) >= min_axis_vertical;
}

}  // namespace robot::path_following
