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


AttitudeResult AttitudeCorrection::estimate(const Eigen::Isometry3d& T_wc_prev, const Eigen::Isometry3d& T_wb,
                                            const Eigen::Isometry3d& T_bo, double f, std::span<const CorrespondencePair> pairs) const {
  AttitudeResult res;
  res.pairs = static_cast<int>(pairs.size());
  if (res.pairs < p_.min_pairs) return res;
  if ((camera_pose(T_wb, 0, 0, T_bo).translation() - T_wc_prev.translation()).norm() < p_.min_translation_m) return res;
  Eigen::Vector2d th(0, 0);
  const double s2 = p_.pixel_sigma * p_.pixel_sigma, ps2 = p_.prior_sigma_rad * p_.prior_sigma_rad;
  auto rms = [&](const Eigen::Vector2d& a) {
    const Eigen::Matrix3d E = essential_between(T_wc_prev, camera_pose(T_wb, a.x(), a.y(), T_bo));
    double s = 0;
    for (const CorrespondencePair& c : pairs) {
      const double r = f * sampson(E, c.prev, c.cur);
      s += r * r;
    }
    return std::sqrt(s / static_cast<double>(pairs.size()));
  };
  res.rms_px_before = rms(th);
  constexpr double kEps = 1e-6;
  // Huber first (the residuals start at the size of the disturbance itself), then the same with the
  // pairs beyond trim_px dropped: a mismatch a dozen pixels off otherwise still leans on roll.
  for (int it = 0; it < 2 * p_.iterations; ++it) {
    const bool trimming = it >= p_.iterations;
    const Eigen::Matrix3d E0 = essential_between(T_wc_prev, camera_pose(T_wb, th.x(), th.y(), T_bo));
    const Eigen::Matrix3d Er = essential_between(T_wc_prev, camera_pose(T_wb, th.x() + kEps, th.y(), T_bo));
    const Eigen::Matrix3d Ep = essential_between(T_wc_prev, camera_pose(T_wb, th.x(), th.y() + kEps, T_bo));
    Eigen::Matrix2d H = Eigen::Matrix2d::Identity() / ps2;
    Eigen::Vector2d g = th / ps2;
    for (const CorrespondencePair& c : pairs) {
      const double r = f * sampson(E0, c.prev, c.cur);
      const Eigen::Vector2d J((f * sampson(Er, c.prev, c.cur) - r) / kEps, (f * sampson(Ep, c.prev, c.cur) - r) / kEps);
      if (trimming && std::abs(r) > p_.trim_px) continue;
      const double w = std::abs(r) <= p_.huber_px ? 1.0 : p_.huber_px / std::abs(r);
      H += w * J * J.transpose() / s2;
      g += w * J * r / s2;
    }
    const Eigen::Vector2d dx = -H.ldlt().solve(g);
    th += dx;
    if (dx.norm() < 1e-7 && trimming) break;
  }
  if (!th.allFinite() || th.cwiseAbs().maxCoeff() > p_.max_correction_rad) return res;
  res.rms_px_after = rms(th);
  res.valid = true;
  res.roll_rad = th.x();
  res.pitch_rad = th.y();
  return res;
}

}  // namespace robot::scene
