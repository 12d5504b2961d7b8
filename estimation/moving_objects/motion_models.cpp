#include "estimation/moving_objects/motion_models.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

namespace robot::moving_objects {

const char* to_string(MotionModel m) {
  switch (m) {
    case MotionModel::Euclidean: return "euclidean";
    case MotionModel::Affine: return "affine";
    case MotionModel::Perspective: return "perspective";
  }
  return "?";
}

namespace {

// Centroid and the scale that brings the mean distance to sqrt(2).
struct Normaliser {
  double cx = 0, cy = 0, s = 1;
  Eigen::Matrix3d T() const {
    Eigen::Matrix3d t;
    t << s, 0, -s * cx, 0, s, -s * cy, 0, 0, 1;
    return t;
  }
};

Normaliser normaliser(std::span<const Point2f> p, std::span<const std::int32_t> idx) {
  Normaliser n;
  for (std::int32_t i : idx) {
    n.cx += p[static_cast<std::size_t>(i)].x;
    n.cy += p[static_cast<std::size_t>(i)].y;
  }
  n.cx /= static_cast<double>(idx.size());
  n.cy /= static_cast<double>(idx.size());
  double d = 0;
  for (std::int32_t i : idx) d += std::hypot(p[static_cast<std::size_t>(i)].x - n.cx, p[static_cast<std::size_t>(i)].y - n.cy);
  d /= static_cast<double>(idx.size());
  n.s = d > 1e-9 ? std::sqrt(2.0) / d : 0.0;
  return n;
}

bool fit_perspective(std::span<const Point2f> a, std::span<const Point2f> b, std::span<const std::int32_t> idx, Eigen::Matrix3d& H) {
  const Normaliser na = normaliser(a, idx), nb = normaliser(b, idx);
  if (na.s == 0.0 || nb.s == 0.0) return false;
  Eigen::Matrix<double, 9, 9> M = Eigen::Matrix<double, 9, 9>::Zero();
  Eigen::Matrix<double, 9, 1> r1, r2;
  for (std::int32_t i : idx) {
    const double x = (a[static_cast<std::size_t>(i)].x - na.cx) * na.s, y = (a[static_cast<std::size_t>(i)].y - na.cy) * na.s;
    const double u = (b[static_cast<std::size_t>(i)].x - nb.cx) * nb.s, v = (b[static_cast<std::size_t>(i)].y - nb.cy) * nb.s;
    r1 << -x, -y, -1, 0, 0, 0, u * x, u * y, u;
    r2 << 0, 0, 0, -x, -y, -1, v * x, v * y, v;
    M.selfadjointView<Eigen::Lower>().rankUpdate(r1);
    M.selfadjointView<Eigen::Lower>().rankUpdate(r2);
  }
  M = M.selfadjointView<Eigen::Lower>();
  const Eigen::JacobiSVD<Eigen::Matrix<double, 9, 9>> svd(M, Eigen::ComputeFullV);
  const Eigen::Matrix<double, 9, 1> h = svd.matrixV().col(8);
  // Four points leave a one-dimensional null space; a second near-zero singular value means a
  // degenerate (collinear) configuration.
  const auto& sv = svd.singularValues();
  if (!(sv(7) > 1e-12 * sv(0))) return false;
  Eigen::Matrix3d Hn;
  Hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  const Eigen::Matrix3d Hd = nb.T().inverse() * Hn * na.T();
  if (std::abs(Hd(2, 2)) < 1e-12 || !Hd.allFinite()) return false;
  H = Hd / Hd(2, 2);
  return true;
}

bool fit_affine(std::span<const Point2f> a, std::span<const Point2f> b, std::span<const std::int32_t> idx, Eigen::Matrix3d& H) {
  const Normaliser na = normaliser(a, idx);
  if (na.s == 0.0) return false;
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  Eigen::Vector3d ru = Eigen::Vector3d::Zero(), rv = Eigen::Vector3d::Zero();
  for (std::int32_t i : idx) {
    const Eigen::Vector3d p((a[static_cast<std::size_t>(i)].x - na.cx) * na.s, (a[static_cast<std::size_t>(i)].y - na.cy) * na.s, 1.0);
    N += p * p.transpose();
    ru += p * b[static_cast<std::size_t>(i)].x;
    rv += p * b[static_cast<std::size_t>(i)].y;
  }
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(N);
  if (ldlt.info() != Eigen::Success || std::abs(N.determinant()) < 1e-9) return false;
  const Eigen::Vector3d u = ldlt.solve(ru), v = ldlt.solve(rv);
  Eigen::Matrix3d Hn;
  Hn << u(0), u(1), u(2), v(0), v(1), v(2), 0, 0, 1;
  H = Hn * na.T();
  return H.allFinite();
}

bool fit_euclidean(std::span<const Point2f> a, std::span<const Point2f> b, std::span<const std::int32_t> idx, Eigen::Matrix3d& H) {
  double ax = 0, ay = 0, bx = 0, by = 0;
  for (std::int32_t i : idx) {
    ax += a[static_cast<std::size_t>(i)].x;
    ay += a[static_cast<std::size_t>(i)].y;
    bx += b[static_cast<std::size_t>(i)].x;
    by += b[static_cast<std::size_t>(i)].y;
  }
  const double n = static_cast<double>(idx.size());
  ax /= n, ay /= n, bx /= n, by /= n;
  double sc = 0, ss = 0;  // the rotation maximising sum b'.(R a') (Procrustes in 2D)
  for (std::int32_t i : idx) {
    const double x = a[static_cast<std::size_t>(i)].x - ax, y = a[static_cast<std::size_t>(i)].y - ay;
    const double u = b[static_cast<std::size_t>(i)].x - bx, v = b[static_cast<std::size_t>(i)].y - by;
    sc += x * u + y * v;
    ss += x * v - y * u;
  }
  if (std::abs(sc) + std::abs(ss) < 1e-12) return false;
  const double th = std::atan2(ss, sc), c = std::cos(th), s = std::sin(th);
  H << c, -s, bx - (c * ax - s * ay), s, c, by - (s * ax + c * ay), 0, 0, 1;
  return true;
}

}  // namespace

bool fit_motion(MotionModel model, std::span<const Point2f> a, std::span<const Point2f> b, std::span<const std::int32_t> idx,
                Eigen::Matrix3d& H) noexcept {
  if (static_cast<int>(idx.size()) < minimal_sample(model)) return false;
  switch (model) {
    case MotionModel::Perspective: return fit_perspective(a, b, idx, H);
    case MotionModel::Affine: return fit_affine(a, b, idx, H);
    case MotionModel::Euclidean: return fit_euclidean(a, b, idx, H);
  }
  return false;
}

double mean_transfer_difference(const Eigen::Matrix3d& H1, const Eigen::Matrix3d& H2, int width, int height, int step) noexcept {
  double sum = 0;
  int n = 0;
  for (int y = step / 2; y < height; y += step)
    for (int x = step / 2; x < width; x += step) {
      const Eigen::Vector3d p(x, y, 1), q1 = H1 * p, q2 = H2 * p;
      sum += (q1.hnormalized() - q2.hnormalized()).norm();
      ++n;
    }
  return n > 0 ? sum / n : 0.0;
}

}  // namespace robot::moving_objects
