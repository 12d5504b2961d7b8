#pragma once
// The essential matrix between two camera poses known from the odometry (world <- camera): x2' E x1
// = 0 for the normalised rays of one point seen from camera 1 and camera 2.
#include <Eigen/Geometry>

namespace robot::scene {

inline Eigen::Matrix3d essential_between(const Eigen::Isometry3d& T_wc1, const Eigen::Isometry3d& T_wc2) {
  const Eigen::Isometry3d T21 = T_wc2.inverse() * T_wc1;
  const Eigen::Vector3d t = T21.translation();
  Eigen::Matrix3d tx;
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  return tx * T21.linear();
}

}  // namespace robot::scene
