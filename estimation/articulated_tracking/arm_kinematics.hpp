#pragma once
// Forward kinematics of an ArmModel and the analytic Jacobians of its feature points, in the
// world and through the camera: a revolute joint j moves a point P by omega_j x (P - o_j) per
// radian (axis omega_j through the joint's origin o_j), a link's length moves every frame after it
// along the link's x axis (and the features measured from the link's end). No allocation.
#include <Eigen/Geometry>
#include <array>

#include "estimation/articulated_tracking/arm_model.hpp"

namespace robot::articulated {

using JointJacobian = Eigen::Matrix<double, 3, kMaxJoints>;
using LengthJacobian = Eigen::Matrix<double, 3, kMaxLinks>;
using PixelJointJacobian = Eigen::Matrix<double, 2, kMaxJoints>;
using PixelLengthJacobian = Eigen::Matrix<double, 2, kMaxLinks>;

class ArmKinematics {
 public:
  // Keeps a pointer to the model (which must outlive this).
  void configure(const ArmModel& model);
  // Poses every joint frame at joint angles q (joint_count values) and link lengths (link_count).
  void update(const double* q, const double* lengths);

  const Eigen::Isometry3d& joint_frame(int j) const { return frames_[static_cast<std::size_t>(j)]; }
  double length(int link) const { return lengths_[static_cast<std::size_t>(link)]; }
  // The feature's position in its link frame and in the world.
  Eigen::Vector3d feature_local(int f) const;
  Eigen::Vector3d feature_world(int f) const;
  // The outward normal of the feature's face, in the world.
  Eigen::Vector3d feature_normal_world(int f) const;
  // d feature_world / d q (columns past joint_count are zero) and d / d link length.
  void feature_jacobian(int f, JointJacobian& dq, LengthJacobian& dl) const;
  // The feature in the camera's ideal pinhole image (no distortion): false if behind the camera.
  // With jacobians, also d pixel / d q and d pixel / d lengths.
  bool project_feature(int f, Eigen::Vector2d& px, PixelJointJacobian* dq = nullptr, PixelLengthJacobian* dl = nullptr) const;

 private:
  const ArmModel* m_ = nullptr;
  Eigen::Isometry3d T_cam_world_ = Eigen::Isometry3d::Identity();
  std::array<Eigen::Isometry3d, kMaxJoints> frames_{};
  std::array<double, kMaxLinks> lengths_{};
  std::array<int, kMaxJoints> link_of_joint_{};  // -1: the joint carries no link
};

}  // namespace robot::articulated
