#pragma once
// Pinhole camera with radial-tangential (Brown-Conrady, OpenCV "plumb_bob") distortion, the same
// parameters the calibration produces: x_d = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2).
// Pixel (0, 0) is the centre of the top-left pixel.
#include <Eigen/Core>

namespace robot::render {

struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 500, fy = 500, cx = 319.5, cy = 239.5;
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;

  bool has_distortion() const { return k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0 || k3 != 0; }
  // Intrinsics with the given horizontal field of view, square pixels, principal point at the centre.
  static CameraIntrinsics from_hfov(int width, int height, double hfov_rad);
};

class CameraModel {
 public:
  CameraModel() = default;
  explicit CameraModel(const CameraIntrinsics& k) : k_(k) {}
  const CameraIntrinsics& intrinsics() const { return k_; }

  // Normalised image coordinates -> distorted normalised coordinates.
  Eigen::Vector2d distort(const Eigen::Vector2d& xn) const;
  // Inverse of distort() by fixed-point iteration (converges for calibration-sized distortion).
  Eigen::Vector2d undistort(const Eigen::Vector2d& xd) const;
  // Camera optical frame point -> pixel. False if the point is behind the camera.
  bool project(const Eigen::Vector3d& p_cam, Eigen::Vector2d& px) const;
  // Pixel -> unit-z ray (x, y, 1) in the optical frame.
  Eigen::Vector3d ray(const Eigen::Vector2d& px) const;

 private:
  CameraIntrinsics k_;
};

}  // namespace robot::render
