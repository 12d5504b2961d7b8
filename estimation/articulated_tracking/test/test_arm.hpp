#pragma once
// A 3-DOF arm (base yaw, shoulder, elbow) seen side-on by a 640x480 camera 2 m away, like the
// `arm` scenario's, for the unit tests.
#include <Eigen/Geometry>
#include <cmath>

#include "estimation/articulated_tracking/arm_model.hpp"

namespace robot::articulated::test {

inline Eigen::Isometry3d camera_looking_along_x(const Eigen::Vector3d& at) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, -1, 0);  // optical x: world right (-y)
  R.col(1) = Eigen::Vector3d(0, 0, -1);  // optical y: down
  R.col(2) = Eigen::Vector3d(1, 0, 0);   // optical z: forward
  T.linear() = R;
  T.translation() = at;
  return T;
}

inline ArmModel make_test_arm(int joints = 3) {
  ArmModel m;
  m.name = "test_arm";
  m.T_world_base.translation() = Eigen::Vector3d(2.0, 0.25, -0.1);
  m.T_world_base.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  JointModel yaw;
  yaw.name = "yaw";
  yaw.axis = Eigen::Vector3d::UnitZ();
  m.joints.push_back(yaw);
  for (int j = 1; j < joints; ++j) {
    JointModel p;
    p.name = "pitch" + std::to_string(j);
    p.axis = -Eigen::Vector3d::UnitY();
    m.joints.push_back(p);
    LinkModel l;
    l.joint = j;
    l.length_m = j == 1 ? 0.4 : 0.32;
    l.width_m = j == 1 ? 0.07 : 0.06;
    l.housing_width_m = 1.25 * l.width_m;
    l.texture_offset = 100.0 * j;
    l.housing_texture_offset = 333.0 * j;
    l.albedo_scale = 0.8F + 0.15F * static_cast<float>(j - 1);
    m.links.push_back(l);
  }
  m.texture.seed = 403;
  m.texture.base_period_px = 16;
  m.texture.octaves = 4;
  m.texture.mean = 0.35;
  m.texture.contrast = 0.45;
  m.texture.speckles = 150;
  m.texture.stripes = 10;
  m.texels_per_m = 900;
  m.camera = render::CameraIntrinsics::from_hfov(640, 480, 60.0 * M_PI / 180.0);
  m.T_world_cam = camera_looking_along_x({0, 0, 0.1});
  add_default_features(m, 3);
  return m;
}

}  // namespace robot::articulated::test
