#pragma once
// The textured corridor the teach-and-repeat test and benchmark render their frames in: three
// procedural textures, walls 4 m apart, a floor, and (for the test) two boxes beside the path; the
// forward camera 0.65 m up, level.
#include <cstdint>

#include <Eigen/Geometry>

#include "estimation/render/procedural_texture.hpp"
#include "estimation/render/scene.hpp"

namespace robot::path_following::test {

inline render::Scene rendered_corridor(bool with_boxes) {
  render::Scene s;
  for (std::uint64_t seed : {201u, 202u, 203u}) {
    render::ProceduralTextureParams p;
    p.seed = seed;
    p.base_period_px = 96;
    p.octaves = 7;
    p.speckles = 1500;
    p.contrast = 0.3;
    s.textures.push_back(render::make_procedural_texture(p));
  }
  s.rects.push_back(render::make_wall(-2, 2.0, 30, 2.0, 0, 3.0, 1, 120));
  s.rects.push_back(render::make_wall(30, -2.0, -2, -2.0, 0, 3.0, 2, 120));
  s.rects.push_back(render::make_wall(30, 2.0, 30, -2.0, 0, 3.0, 0, 120));
  if (with_boxes) {
    render::add_box(s.rects, Eigen::Vector3d(8.0, 1.2, 0.4), Eigen::Vector3d(0.6, 0.6, 0.8), 0.2, 0, 300);
    render::add_box(s.rects, Eigen::Vector3d(12.0, -1.3, 0.5), Eigen::Vector3d(0.6, 0.5, 1.0), -0.3, 1, 300);
  }
  s.rects.push_back(render::make_floor(-2, -2, 30, 2, 0, 0, 150));
  return s;
}

// The forward camera 0.65 m up, level, at (x, y) with heading yaw.
inline Eigen::Isometry3d corridor_camera_at(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 0.65);
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R;
  return T;
}

}  // namespace robot::path_following::test
