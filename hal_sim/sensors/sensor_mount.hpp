#pragma once
// Where a sensor sits on the robot: its link frame in base_link (REP-103, x forward, z up), and
// the camera optical frame (z forward, x right, y down) derived from it.
#include <Eigen/Geometry>

#include "hal_sim/diff_drive_model.hpp"

namespace robot::sim {

struct Mount {
  double x_m = 0, y_m = 0, z_m = 0;
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;  // pitch > 0 tilts the sensor down

  Eigen::Isometry3d base_to_link() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(x_m, y_m, z_m);
    T.linear() = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    return T;
  }
  Eigen::Isometry3d base_to_optical() const {
    Eigen::Matrix3d R;  // columns: optical x, y, z expressed in the link frame
    R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    Eigen::Isometry3d T = base_to_link();
    T.linear() = T.linear() * R;
    return T;
  }
};

inline Eigen::Isometry3d world_to_base(const BasePose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p.x_m, p.y_m, 0.0);
  T.linear() = Eigen::AngleAxisd(p.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

}  // namespace robot::sim
