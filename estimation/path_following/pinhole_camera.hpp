#pragma once
// The pinhole model of a rectified (or undistorted) camera: pixels <-> normalised image coordinates.
#include <Eigen/Core>

namespace robot::path_following {

struct PinholeCamera {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;

  Eigen::Vector2d normalise(double u, double v) const { return {(u - cx) / fx, (v - cy) / fy}; }
  // Projection of a point in the camera frame (z forward); false behind the camera.
  bool project(const Eigen::Vector3d& p, Eigen::Vector2d& px) const {
    if (p.z() <= 1e-6) return false;
    px = {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
    return true;
  }
  bool inside(const Eigen::Vector2d& px, double margin) const {
    return px.x() >= margin && px.y() >= margin && px.x() < width - 1 - margin && px.y() < height - 1 - margin;
  }
  bool valid() const { return width > 0 && height > 0 && fx > 0 && fy > 0; }
};

}  // namespace robot::path_following
