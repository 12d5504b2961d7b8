#pragma once
// The mono camera as the reconstruction sees it: the calibrated lens (distorted pixels, what the
// detector and the windows see) and the ideal pinhole of the same focal length (undistorted pixels,
// what the filters and the epipolar geometry use), plus where it sits on the base.
#include <algorithm>
#include <cstddef>
#include <vector>

#include <Eigen/Geometry>

#include "estimation/filters/point_feature_ekf.hpp"
#include "estimation/render/camera_model.hpp"

namespace robot::scene {

struct CameraRig {
  render::CameraModel lens;
  filters::PinholeK ideal;
  Eigen::Isometry3d base_to_optical = Eigen::Isometry3d::Identity();

  void set(const render::CameraIntrinsics& k, const Eigen::Isometry3d& T_base_optical) {
    lens = render::CameraModel(k);
    ideal = {k.fx, k.fy, k.cx, k.cy};
    base_to_optical = T_base_optical;
    // The rays of the whole pixels, once: every corner FAST finds is one, and undistorting by
    // fixed-point iteration a thousand times a frame was a tenth of the step.
    rays_.assign(static_cast<std::size_t>(std::max(0, k.width)) * static_cast<std::size_t>(std::max(0, k.height)), Eigen::Vector2d::Zero());
    for (int y = 0; y < k.height; ++y)
      for (int x = 0; x < k.width; ++x) rays_[index(x, y)] = lens.ray({static_cast<double>(x), static_cast<double>(y)}).head<2>();
  }
  // Distorted pixel -> ideal pixel.
  Eigen::Vector2d ideal_from_pixel(const Eigen::Vector2d& px) const {
    const Eigen::Vector3d r = lens.ray(px);
    return {ideal.fx * r.x() + ideal.cx, ideal.fy * r.y() + ideal.cy};
  }
  // Distorted pixel -> ray (x, y, 1) in the optical frame.
  Eigen::Vector3d ray(const Eigen::Vector2d& px) const { return lens.ray(px); }
  // The same for a whole pixel (the same values, from the table).
  Eigen::Vector3d ray_at(int x, int y) const {
    if (x < 0 || y < 0 || x >= width() || y >= height()) return lens.ray({static_cast<double>(x), static_cast<double>(y)});
    const Eigen::Vector2d& r = rays_[index(x, y)];
    return {r.x(), r.y(), 1.0};
  }
  Eigen::Vector2d ideal_from_pixel_at(int x, int y) const {
    const Eigen::Vector3d r = ray_at(x, y);
    return {ideal.fx * r.x() + ideal.cx, ideal.fy * r.y() + ideal.cy};
  }
  // World point -> distorted pixel in the camera T_world_cam; false behind the camera.
  bool project(const Eigen::Vector3d& xw, const Eigen::Isometry3d& T_world_cam, Eigen::Vector2d& px) const {
    return lens.project(T_world_cam.inverse() * xw, px);
  }
  // The same with the camera's inverse given (T_cam_world = T_world_cam.inverse()), for many points
  // into one camera: the same result as project(), without inverting the pose for each.
  bool project_into(const Eigen::Vector3d& xw, const Eigen::Isometry3d& T_cam_world, Eigen::Vector2d& px) const {
    return lens.project(T_cam_world * xw, px);
  }
  int width() const { return lens.intrinsics().width; }
  int height() const { return lens.intrinsics().height; }

 private:
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * static_cast<std::size_t>(width()) + static_cast<std::size_t>(x); }
  std::vector<Eigen::Vector2d> rays_;
};

}  // namespace robot::scene
