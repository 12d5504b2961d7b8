#include "estimation/path_following/eight_point_pose.hpp"

#include <cmath>
#include <cstdint>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace robot::path_following {

namespace {

using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec9 = Eigen::Matrix<double, 9, 1>;

Vec9 row(const Eigen::Vector2d& x1, const Eigen::Vector2d& x2) {
  Vec9 r;
  r << x2.x() * x1.x(), x2.x() * x1.y(), x2.x(), x2.y() * x1.x(), x2.y() * x1.y(), x2.y(), x1.x(), x1.y(), 1;
  return r;
}

// E from the normal equations of the epipolar constraint x2' E x1 = 0, projected onto the
// essential manifold (singular values 1, 1, 0).
Eigen::Matrix3d fit(const Mat9& AtA) {
  const Eigen::SelfAdjointEigenSolver<Mat9> es(AtA);
  const Vec9 e = es.eigenvectors().col(0);
  Eigen::Matrix3d E;
  E << e(0), e(1), e(2), e(3), e(4), e(5), e(6), e(7), e(8);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * Eigen::Vector3d(1, 1, 0).asDiagonal() * svd.matrixV().transpose();
}

double sampson2(const Eigen::Matrix3d& E, const Eigen::Vector2d& x1, const Eigen::Vector2d& x2) {
  const Eigen::Vector3d p1(x1.x(), x1.y(), 1), p2(x2.x(), x2.y(), 1);
  const Eigen::Vector3d Ex1 = E * p1, Etx2 = E.transpose() * p2;
  const double num = p2.dot(Ex1);
  const double den = Ex1.x() * Ex1.x() + Ex1.y() * Ex1.y() + Etx2.x() * Etx2.x() + Etx2.y() * Etx2.y();
  return den > 1e-30 ? num * num / den : 1e30;
}

std::uint64_t next(std::uint64_t& s) {  // xorshift64*
  s ^= s >> 12;
  s ^= s << 25;
  s ^= s >> 27;
  return s * 2685821657736338717ULL;
}

}  // namespace

void estimate_relative_pose_8pt(const PinholeCamera& cam, std::span<const Eigen::Vector2d> a, std::span<const Eigen::Vector2d> b,
                                const RelativePoseParams& p, RelativePose& out) {
  const std::size_t n = a.size();
  out.reset(n);
  if (n < 8 || b.size() != n) return;
  std::vector<Eigen::Vector2d>& na = out.norm_a;
  std::vector<Eigen::Vector2d>& nb = out.norm_b;
  na.resize(n);
  nb.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    na[i] = cam.normalise(a[i].x(), a[i].y());
    nb[i] = cam.normalise(b[i].x(), b[i].y());
  }
  const double f = 0.5 * (cam.fx + cam.fy);
  const double thr2 = (p.inlier_threshold_px / f) * (p.inlier_threshold_px / f);
  std::uint64_t seed = 0x9E3779B97F4A7C15ULL;
  Eigen::Matrix3d best = Eigen::Matrix3d::Zero();
  std::size_t best_n = 0;
  int iterations = p.max_iterations;
  for (int it = 0; it < iterations; ++it) {
    std::size_t pick[8];
    for (int k = 0; k < 8; ++k) {
      bool again = true;
      while (again) {
        pick[k] = static_cast<std::size_t>(next(seed) % n);
        again = false;
        for (int j = 0; j < k; ++j) again = again || pick[j] == pick[k];
      }
    }
    Mat9 AtA = Mat9::Zero();
    for (std::size_t k : pick) {
      const Vec9 r = row(na[k], nb[k]);
      AtA.noalias() += r * r.transpose();
    }
    const Eigen::Matrix3d E = fit(AtA);
    std::size_t cnt = 0;
    for (std::size_t i = 0; i < n; ++i) cnt += sampson2(E, na[i], nb[i]) < thr2 ? 1 : 0;
    if (cnt > best_n) {
      best_n = cnt;
      best = E;
      // Adaptive number of samples for the confidence asked.
      const double w = static_cast<double>(cnt) / static_cast<double>(n);
      const double denom = std::log(1 - std::pow(w, 8));
      if (denom < 0) {
        const double needed = std::ceil(std::log(1 - p.confidence) / denom) + 1;  // may be huge: clamp before the cast
        iterations = needed < p.max_iterations ? static_cast<int>(needed) : p.max_iterations;
      }
    }
  }
  if (best_n < 8) return;
  // Re-fit on the inliers, twice (the inlier set settles).
  for (int pass = 0; pass < 2; ++pass) {
    Mat9 AtA = Mat9::Zero();
    std::size_t cnt = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (sampson2(best, na[i], nb[i]) < thr2) {
        const Vec9 r = row(na[i], nb[i]);
        AtA.noalias() += r * r.transpose();
        ++cnt;
      }
    if (cnt < 8) break;
    best = fit(AtA);
  }
  for (std::size_t i = 0; i < n; ++i)
    if (sampson2(best, na[i], nb[i]) < thr2) {
      out.inlier[i] = 1;
      ++out.inliers;
    }
  // The four decompositions; the one with the most triangulated inliers in front of both cameras.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(best, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU(), V = svd.matrixV();
  if (U.determinant() < 0) U = -U;
  if (V.determinant() < 0) V = -V;
  Eigen::Matrix3d W;
  W << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Eigen::Matrix3d Rs[2] = {U * W * V.transpose(), U * W.transpose() * V.transpose()};
  const Eigen::Vector3d ts[2] = {U.col(2), -U.col(2)};
  int best_front = -1;
  for (const Eigen::Matrix3d& R : Rs)
    for (const Eigen::Vector3d& t : ts) {
      int front = 0, tried = 0;
      for (std::size_t i = 0; i < n && tried < 60; ++i) {
        if (!out.inlier[i]) continue;
        ++tried;
        Eigen::Vector3d X;
        if (triangulate(cam, R, t, a[i], b[i], X) && X.z() > 0 && (R * X + t).z() > 0) ++front;
      }
      if (front > best_front) {
        best_front = front;
        out.R = R;
        out.t = t.normalized();
      }
    }
  finish_two_view(cam, a, b, p, out);
}

}  // namespace robot::path_following
