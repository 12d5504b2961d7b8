#include "estimation/path_following/two_view_geometry.hpp"

#include <cmath>

#include <Eigen/SVD>

namespace robot::path_following {

bool triangulate(const PinholeCamera& cam, const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const Eigen::Vector2d& a,
                 const Eigen::Vector2d& b, Eigen::Vector3d& X) {
  const Eigen::Vector2d na = cam.normalise(a.x(), a.y()), nb = cam.normalise(b.x(), b.y());
  Eigen::Matrix<double, 3, 4> P1 = Eigen::Matrix<double, 3, 4>::Zero(), P2;
  P1.leftCols<3>().setIdentity();
  P2.leftCols<3>() = R;
  P2.col(3) = t;
  Eigen::Matrix4d A;
  A.row(0) = na.x() * P1.row(2) - P1.row(0);
  A.row(1) = na.y() * P1.row(2) - P1.row(1);
  A.row(2) = nb.x() * P2.row(2) - P2.row(0);
  A.row(3) = nb.y() * P2.row(2) - P2.row(1);
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d h = svd.matrixV().col(3);
  if (std::abs(h(3)) < 1e-12) return false;
  X = h.head<3>() / h(3);
  return X.allFinite();
}

void RelativePose::reserve(std::size_t n) {
  inlier.reserve(n);
  points.reserve(n);
  good.reserve(n);
  norm_a.reserve(n);
  norm_b.reserve(n);
}

void RelativePose::reset(std::size_t n) {
  ok = false;
  R.setIdentity();
  t.setZero();
  inliers = good_points = 0;
  reprojection_rms_px = 0;
  inlier.assign(n, 0);
  good.assign(n, 0);
  points.assign(n, Eigen::Vector3d::Zero());
}

void finish_two_view(const PinholeCamera& cam, std::span<const Eigen::Vector2d> a, std::span<const Eigen::Vector2d> b,
                     const RelativePoseParams& p, RelativePose& out) {
  const std::size_t n = a.size();
  out.points.assign(n, Eigen::Vector3d::Zero());
  out.good.assign(n, 0);
  out.good_points = 0;
  double ss = 0;
  int terms = 0;
  const double cos_min = std::cos(p.min_parallax_deg * M_PI / 180.0);
  const Eigen::Vector3d cb = -out.R.transpose() * out.t;  // second centre in the first frame
  for (std::size_t i = 0; i < n; ++i) {
    if (out.inlier[i] == 0) continue;
    Eigen::Vector3d X;
    if (!triangulate(cam, out.R, out.t, a[i], b[i], X)) continue;
    const Eigen::Vector3d Xb = out.R * X + out.t;
    Eigen::Vector2d qa, qb;
    if (!cam.project(X, qa) || !cam.project(Xb, qb)) continue;
    const double ea = (qa - a[i]).squaredNorm(), eb = (qb - b[i]).squaredNorm();
    if (ea > p.max_reprojection_px * p.max_reprojection_px || eb > p.max_reprojection_px * p.max_reprojection_px) continue;
    const double c = X.normalized().dot((X - cb).normalized());
    if (c > cos_min) continue;
    out.points[i] = X;
    out.good[i] = 1;
    ++out.good_points;
    ss += ea + eb;
    terms += 2;
  }
  out.reprojection_rms_px = terms > 0 ? std::sqrt(ss / terms) : 0;
  out.ok = out.good_points >= 8;
}

}  // namespace robot::path_following
