#include "estimation/render/camera_model.hpp"

#include <cmath>

namespace robot::render {

CameraIntrinsics CameraIntrinsics::from_hfov(int width, int height, double hfov_rad) {
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = k.fy = 0.5 * width / std::tan(0.5 * hfov_rad);
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  return k;
}

Eigen::Vector2d CameraModel::distort(const Eigen::Vector2d& xn) const {
  const double x = xn.x(), y = xn.y();
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k_.k1 + r2 * (k_.k2 + r2 * k_.k3));
  return {x * radial + 2 * k_.p1 * x * y + k_.p2 * (r2 + 2 * x * x),
          y * radial + k_.p1 * (r2 + 2 * y * y) + 2 * k_.p2 * x * y};
}

Eigen::Vector2d CameraModel::undistort(const Eigen::Vector2d& xd) const {
  if (!k_.has_distortion()) return xd;
  Eigen::Vector2d x = xd;
  for (int i = 0; i < 30; ++i) {
    const Eigen::Vector2d err = distort(x) - xd;
    x -= err;
    if (err.squaredNorm() < 1e-24) break;
  }
  return x;
}

bool CameraModel::project(const Eigen::Vector3d& p, Eigen::Vector2d& px) const {
  if (p.z() <= 1e-9) return false;
  const Eigen::Vector2d xd = distort({p.x() / p.z(), p.y() / p.z()});
  px = {k_.fx * xd.x() + k_.cx, k_.fy * xd.y() + k_.cy};
  return true;
}

Eigen::Vector3d CameraModel::ray(const Eigen::Vector2d& px) const {
  const Eigen::Vector2d xn = undistort({(px.x() - k_.cx) / k_.fx, (px.y() - k_.cy) / k_.fy});
  return {xn.x(), xn.y(), 1.0};
}

}  // namespace robot::render
