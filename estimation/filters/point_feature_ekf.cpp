#include "estimation/filters/point_feature_ekf.hpp"

#include <algorithm>

#include <Eigen/LU>

namespace robot::filters {

bool PointFeatureEkf::project(const Eigen::Vector3d& xw, const Eigen::Isometry3d& T_wc, const PinholeK& k,
                              Eigen::Vector2d& px, Eigen::Matrix<double, 2, 3>* J) {
  const Eigen::Matrix3d Rcw = T_wc.linear().transpose();
  const Eigen::Vector3d pc = Rcw * (xw - T_wc.translation());
  if (pc.z() <= 1e-3) return false;
  const double iz = 1.0 / pc.z();
  px = {k.fx * pc.x() * iz + k.cx, k.fy * pc.y() * iz + k.cy};
  if (J) {
    Eigen::Matrix<double, 2, 3> dp;
    dp << k.fx * iz, 0, -k.fx * pc.x() * iz * iz, 0, k.fy * iz, -k.fy * pc.y() * iz * iz;
    *J = dp * Rcw;
  }
  return true;
}

bool PointFeatureEkf::update(const Eigen::Vector2d& z, const Eigen::Isometry3d& T_wc, const PinholeK& k,
                             const PointEkfParams& p) {
  Eigen::Vector2d h;
  Eigen::Matrix<double, 2, 3> H;
  if (!project(x_, T_wc, k, h, &H)) return false;
  P_.diagonal().array() += p.process_sigma_m * p.process_sigma_m;
  const Eigen::Vector2d r = z - h;
  const Eigen::Matrix2d HPH = H * P_ * H.transpose();
  const double r2 = p.pixel_sigma * p.pixel_sigma;
  const Eigen::Matrix2d Si = (HPH + Eigen::Matrix2d::Identity() * r2).inverse();
  nis_ = r.dot(Si * r);
  // The gate refuses mismatches, not the frame's pose error: its noise is no less than gate_floor_px.
  const double gf2 = std::max(0.0, p.gate_floor_px * p.gate_floor_px - r2);
  const double nis_gate = gf2 > 0 ? r.dot((HPH + Eigen::Matrix2d::Identity() * (r2 + gf2)).inverse() * r) : nis_;
  if (nis_gate > p.gate_chi2) return false;
  const Eigen::Matrix<double, 3, 2> K = P_ * H.transpose() * Si;
  x_ += K * r;
  // Joseph form: keeps P symmetric positive definite over hundreds of updates in float-ish conditions.
  const Eigen::Matrix3d IKH = Eigen::Matrix3d::Identity() - K * H;
  P_ = IKH * P_ * IKH.transpose() + K * r2 * K.transpose();
  return true;
}

}  // namespace robot::filters
