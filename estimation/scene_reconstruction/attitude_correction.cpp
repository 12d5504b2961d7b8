#include "estimation/scene_reconstruction/attitude_correction.hpp"
#include "estimation/scene_reconstruction/essential_matrix.hpp"

#include <cmath>

#include <Eigen/Cholesky>

namespace robot::scene {

Eigen::Isometry3d camera_pose(const Eigen::Isometry3d& T_wb, double roll, double pitch, const Eigen::Isometry3d& T_bo) {
  Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
  R.linear() = (Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX())).toRotationMatrix();
  return T_wb * R * T_bo;
}

double sampson(const Eigen::Matrix3d& E, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector3d x1(a.x(), a.y(), 1), x2(b.x(), b.y(), 1);
  const Eigen::Vector3d Ex1 = E * x1, Etx2 = E.transpose() * x2;
  const double num = x2.dot(Ex1);
  const double den = Ex1.x() * Ex1.x() + Ex1.y() * Ex1.y() + Etx2.x() * Etx2.x() + Etx2.y() * Etx2.y();
  return den > 1e-18 ? num / std::sqrt(den) : 0.0;
}


namespace {
Eigen::Vector2d project(const Eigen::Isometry3d& T_cam_world, const Eigen::Vector3d& X) {
  const Eigen::Vector3d c = T_cam_world * X;
  return {c.x() / c.z(), c.y() / c.z()};
}
}  // namespace

AttitudeResult AttitudeCorrection::estimate(const Eigen::Isometry3d& T_wc_prev, const Eigen::Isometry3d& T_wb,
                                            const Eigen::Isometry3d& T_bo, double f, std::span<const CorrespondencePair> pairs,
                                            std::span<const AnchorPoint> anchors) const {
  AttitudeResult res;
  res.pairs = static_cast<int>(pairs.size());
  res.anchors = static_cast<int>(anchors.size());
  if (res.pairs < p_.min_pairs) return res;
  // The base's travel since the last frame (the rocking turns about base_link, so the previous
  // camera less its mount is the previous base's origin). Not the camera centres' distance: a degree
  // of pitch moves the camera, 1.15 m up, by 2 cm, and driving at 0.4 m/s moves it 2.7 cm a frame.
  if ((T_wb.translation() - (T_wc_prev * T_bo.inverse()).translation()).norm() < p_.min_translation_m) return res;
  // (roll, pitch, yaw); yaw, when estimated, is the error of the odometry's heading since the last
  // frame: a wheel a per cent smaller turns the odometry by a degree a second on a straight drive,
  // and a camera tilted down would read that partly as roll.
  using V3 = Eigen::Vector3d;
  const int n_par = p_.estimate_yaw ? 3 : 2;
  auto pose = [&](const V3& a) {
    Eigen::Isometry3d Tb = T_wb;
    if (a.z() != 0) Tb.linear() = Tb.linear() * Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return camera_pose(Tb, a.x(), a.y(), T_bo);
  };
  const double s2 = p_.pixel_sigma * p_.pixel_sigma, ps2 = p_.prior_sigma_rad * p_.prior_sigma_rad;
  const double ys2 = p_.yaw_prior_sigma_rad * p_.yaw_prior_sigma_rad;
  const V3 prior_info(1.0 / ps2, 1.0 / ps2, n_par == 3 ? 1.0 / ys2 : 1.0);
  auto rms = [&](const V3& a) {
    const Eigen::Matrix3d E = essential_between(T_wc_prev, pose(a));
    double s = 0;
    for (const CorrespondencePair& c : pairs) {
      const double r = f * sampson(E, c.prev, c.cur);
      s += r * r;
    }
    return std::sqrt(s / static_cast<double>(pairs.size()));
  };
  V3 th = V3::Zero();
  res.rms_px_before = rms(th);
  constexpr double kEps = 1e-6;
  // Huber first (the residuals start at the size of the disturbance itself), then the same with the
  // pairs beyond trim_px dropped: a mismatch a dozen pixels off otherwise still leans on roll.
  for (int it = 0; it < 2 * p_.iterations; ++it) {
    const bool trimming = it >= p_.iterations;
    const Eigen::Isometry3d T0 = pose(th);
    Eigen::Isometry3d Td[3], Cd[3];
    Eigen::Matrix3d Ed[3];
    for (int k = 0; k < n_par; ++k) {
      Td[k] = pose(th + kEps * V3::Unit(k));
      Ed[k] = essential_between(T_wc_prev, Td[k]);
      Cd[k] = Td[k].inverse();
    }
    const Eigen::Matrix3d E0 = essential_between(T_wc_prev, T0);
    Eigen::Matrix3d H = prior_info.asDiagonal();
    V3 g = prior_info.cwiseProduct(th);
    for (const CorrespondencePair& c : pairs) {
      const double r = f * sampson(E0, c.prev, c.cur);
      if (trimming && std::abs(r) > p_.trim_px) continue;
      V3 J = V3::Zero();
      for (int k = 0; k < n_par; ++k) J[k] = (f * sampson(Ed[k], c.prev, c.cur) - r) / kEps;
      const double w = std::abs(r) <= p_.huber_px ? 1.0 : p_.huber_px / std::abs(r);
      H += w * J * J.transpose() / s2;
      g += w * J * r / s2;
    }
    const Eigen::Isometry3d C0 = T0.inverse();
    for (const AnchorPoint& a : anchors) {
      if ((C0 * a.world).z() < 0.1) continue;
      const Eigen::Vector2d p0 = project(C0, a.world);
      const Eigen::Vector2d r = f * (p0 - a.cur);
      const double rn = r.norm() / a.sigma_px;
      if (trimming && rn > p_.anchor_trim_sigmas) continue;
      Eigen::Matrix<double, 2, 3> J = Eigen::Matrix<double, 2, 3>::Zero();
      for (int k = 0; k < n_par; ++k) J.col(k) = f * (project(Cd[k], a.world) - p0) / kEps;
      const double w = (rn <= p_.huber_px ? 1.0 : p_.huber_px / rn) / (a.sigma_px * a.sigma_px);
      H += w * J.transpose() * J;
      g += w * J.transpose() * r;
    }
    const V3 dx = -H.ldlt().solve(g);
    th += dx;
    if (dx.norm() < 1e-7 && trimming) break;
  }
  if (!th.allFinite() || th.cwiseAbs().maxCoeff() > p_.max_correction_rad) return res;
  res.rms_px_after = rms(th);
  res.valid = true;
  res.roll_rad = th.x();
  res.pitch_rad = th.y();
  res.yaw_rad = th.z();
  return res;
}

}  // namespace robot::scene
