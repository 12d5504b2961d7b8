#pragma once
// A small textured corridor (floor, two walls, boxes) rendered by estimation/render from a camera
// 1.15 m up tilted 30 degrees down, as on the robot, for the reconstruction's tests.
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "estimation/render/procedural_texture.hpp"
#include "estimation/render/renderer.hpp"
#include "estimation/render/scene.hpp"

namespace robot::scene::test {

inline render::Scene corridor_scene() {
  render::Scene s;
  for (std::uint64_t seed : {101u, 102u, 104u}) {
    render::ProceduralTextureParams p;
    p.seed = seed;
    p.base_period_px = 96;
    p.octaves = 7;
    p.speckles = 1500;
    p.contrast = 0.3;
    s.textures.push_back(render::make_procedural_texture(p));
  }
  s.rects.push_back(render::make_wall(-2, 1.5, 20, 1.5, 0, 2.6, 1, 160));
  s.rects.push_back(render::make_wall(20, -1.5, -2, -1.5, 0, 2.6, 1, 160));
  render::add_box(s.rects, Eigen::Vector3d(4.0, 0.5, 0.15), Eigen::Vector3d(0.4, 0.4, 0.3), 0.2, 2, 400);
  render::add_box(s.rects, Eigen::Vector3d(5.5, -0.6, 0.3), Eigen::Vector3d(0.5, 0.4, 0.6), -0.3, 2, 400);
  s.rects.push_back(render::make_floor(-2, -1.5, 20, 1.5, 0, 0, 220));
  return s;
}

inline render::CameraIntrinsics corridor_intrinsics() {
  render::CameraIntrinsics k = render::CameraIntrinsics::from_hfov(640, 480, 60 * M_PI / 180);
  k.k1 = -0.12;
  k.k2 = 0.03;
  k.p1 = 0.0004;
  k.p2 = -0.0003;
  return k;
}

inline Eigen::Isometry3d corridor_base_to_optical() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.2, 0, 1.15);
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical (z forward, x right, y down) in base (x forward, z up)
  T.linear() = Eigen::AngleAxisd(30 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix() * R;
  return T;
}

inline Eigen::Isometry3d base_at(double x, double y = 0, double yaw = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 0);
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

// Renders one grey frame (noise 1.5 grey levels, as the simulator's camera) into `out`.
inline void render_grey(render::Renderer& r, const render::Scene& s, const Eigen::Isometry3d& T_world_cam,
                        std::vector<std::uint8_t>& out, std::uint64_t seed) {
  r.render(s, {}, T_world_cam);
  out.resize(static_cast<std::size_t>(r.width()) * static_cast<std::size_t>(r.height()));
  r.to_grey(out.data(), r.width(), 1.0F, 0.0F, 1.5F, seed);
}

}  // namespace robot::scene::test
