#include "estimation/articulated_tracking/arm_kinematics.hpp"

namespace robot::articulated {

void ArmKinematics::configure(const ArmModel& model) {
  m_ = &model;
  T_cam_world_ = model.T_world_cam.inverse();
  link_of_joint_.fill(-1);
  for (int l = 0; l < model.link_count(); ++l) link_of_joint_[static_cast<std::size_t>(model.links[static_cast<std::size_t>(l)].joint)] = l;
  for (int l = 0; l < model.link_count(); ++l) lengths_[static_cast<std::size_t>(l)] = model.links[static_cast<std::size_t>(l)].length_m;
}

void ArmKinematics::update(const double* q, const double* lengths) {
  const ArmModel& m = *m_;
  for (int l = 0; l < m.link_count(); ++l) lengths_[static_cast<std::size_t>(l)] = lengths[l];
  Eigen::Isometry3d T = m.T_world_base;
  double carried = 0;
  for (int j = 0; j < m.joint_count(); ++j) {
    const JointModel& jm = m.joints[static_cast<std::size_t>(j)];
    T.translation() += T.linear() * (jm.offset_m + Eigen::Vector3d(carried, 0, 0));
    T.linear() = T.linear() * jm.fixed_rotation * Eigen::AngleAxisd(q[j], jm.axis).toRotationMatrix();
    frames_[static_cast<std::size_t>(j)] = T;
    const int l = link_of_joint_[static_cast<std::size_t>(j)];
    carried = l >= 0 ? lengths_[static_cast<std::size_t>(l)] : 0.0;
  }
}

Eigen::Vector3d ArmKinematics::feature_local(int f) const {
  const FeatureModel& fm = m_->features[static_cast<std::size_t>(f)];
  const double x = fm.from_end ? lengths_[static_cast<std::size_t>(fm.link)] - fm.along_m : fm.along_m;
  return {x, fm.lateral_m.x(), fm.lateral_m.y()};
}

Eigen::Vector3d ArmKinematics::feature_world(int f) const {
  const FeatureModel& fm = m_->features[static_cast<std::size_t>(f)];
  return frames_[static_cast<std::size_t>(m_->links[static_cast<std::size_t>(fm.link)].joint)] * feature_local(f);
}

Eigen::Vector3d ArmKinematics::feature_normal_world(int f) const {
  const FeatureModel& fm = m_->features[static_cast<std::size_t>(f)];
  return frames_[static_cast<std::size_t>(m_->links[static_cast<std::size_t>(fm.link)].joint)].linear() * fm.normal;
}

void ArmKinematics::feature_jacobian(int f, JointJacobian& dq, LengthJacobian& dl) const {
  const ArmModel& m = *m_;
  const FeatureModel& fm = m.features[static_cast<std::size_t>(f)];
  const int k = m.links[static_cast<std::size_t>(fm.link)].joint;
  const Eigen::Vector3d P = feature_world(f);
  dq.setZero();
  dl.setZero();
  for (int j = 0; j <= k; ++j) {
    const Eigen::Isometry3d& F = frames_[static_cast<std::size_t>(j)];
    const Eigen::Vector3d omega = F.linear() * m.joints[static_cast<std::size_t>(j)].axis;
    dq.col(j) = omega.cross(P - F.translation());
  }
  // A link carried by an earlier joint shifts every later frame along its own x axis.
  for (int j = 0; j < k; ++j) {
    const int l = link_of_joint_[static_cast<std::size_t>(j)];
    if (l >= 0) dl.col(l) = frames_[static_cast<std::size_t>(j)].linear().col(0);
  }
  if (fm.from_end) dl.col(fm.link) = frames_[static_cast<std::size_t>(k)].linear().col(0);
}

bool ArmKinematics::project_feature(int f, Eigen::Vector2d& px, PixelJointJacobian* dq, PixelLengthJacobian* dl) const {
  const Eigen::Vector3d pc = T_cam_world_ * feature_world(f);
  if (pc.z() <= 1e-6) return false;
  const render::CameraIntrinsics& k = m_->camera;
  const double iz = 1.0 / pc.z();
  px = {k.fx * pc.x() * iz + k.cx, k.fy * pc.y() * iz + k.cy};
  if (dq || dl) {
    Eigen::Matrix<double, 2, 3> Jp;
    Jp << k.fx * iz, 0, -k.fx * pc.x() * iz * iz, 0, k.fy * iz, -k.fy * pc.y() * iz * iz;
    const Eigen::Matrix<double, 2, 3> J = Jp * T_cam_world_.linear();
    JointJacobian wq;
    LengthJacobian wl;
    feature_jacobian(f, wq, wl);
    if (dq) dq->noalias() = J * wq;
    if (dl) dl->noalias() = J * wl;
  }
  return true;
}

}  // namespace robot::articulated
