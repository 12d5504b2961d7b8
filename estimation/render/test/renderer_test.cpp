#include "estimation/render/renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace robot::render;

namespace {
Scene one_texture_scene(std::uint8_t value) {
  Scene s;
  s.textures.emplace_back(4, 4, std::vector<std::uint8_t>(16, value), true);
  s.background_albedo = 0.0F;
  return s;
}

// Camera at the origin looking along +x (world), optical frame z forward, x right, y down.
Eigen::Isometry3d camera_looking_along_x() {
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // columns: optical x, y, z in world
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  return T;
}

// Centroid of albedo above half of the maximum.
Eigen::Vector2d centroid(const Renderer& r) {
  double sx = 0, sy = 0, sw = 0;
  for (int y = 0; y < r.height(); ++y)
    for (int x = 0; x < r.width(); ++x) {
      const double a = r.albedo()[static_cast<std::size_t>(y * r.width() + x)];
      sx += a * x;
      sy += a * y;
      sw += a;
    }
  return {sx / sw, sy / sw};
}

void centroid_matches_projection(const CameraIntrinsics& k) {
  Scene s = one_texture_scene(255);
  // A 6 cm square facing the camera, 2 m ahead and off-centre.
  TexturedRect sq;
  sq.origin = {2.0, 0.33, 0.21};
  sq.axis_u = -Eigen::Vector3d::UnitY();
  sq.axis_v = -Eigen::Vector3d::UnitZ();
  sq.size_u_m = sq.size_v_m = 0.06;
  s.rects.push_back(sq);
  Renderer r;
  r.configure(k);
  r.render(s, {}, camera_looking_along_x());
  const Eigen::Vector3d centre_w = sq.origin + 0.03 * sq.axis_u + 0.03 * sq.axis_v;
  const Eigen::Vector3d centre_c = camera_looking_along_x().inverse() * centre_w;
  Eigen::Vector2d px;
  ASSERT_TRUE(r.camera().project(centre_c, px));
  const Eigen::Vector2d c = centroid(r);
  EXPECT_NEAR(c.x(), px.x(), 0.1);
  EXPECT_NEAR(c.y(), px.y(), 0.1);
}
}  // namespace

TEST(Renderer, SquareLandsWhereThePinholeProjects) {
  centroid_matches_projection(CameraIntrinsics::from_hfov(640, 480, 1.0));
}

TEST(Renderer, SquareLandsWhereTheDistortedModelProjects) {
  CameraIntrinsics k = CameraIntrinsics::from_hfov(640, 480, 1.0);
  k.k1 = -0.25;
  k.k2 = 0.07;
  k.p1 = 0.001;
  centroid_matches_projection(k);
}

TEST(Renderer, DepthIsTheZOfTheNearestSurface) {
  Scene s = one_texture_scene(128);
  s.rects.push_back(make_wall(3.0, 5.0, 3.0, -5.0, -3.0, 3.0, 0, 10));  // a wall 3 m ahead
  s.rects.push_back(make_wall(5.0, 5.0, 5.0, -5.0, -3.0, 3.0, 0, 10));  // hidden behind it
  Renderer r;
  r.configure(CameraIntrinsics::from_hfov(64, 48, 1.0));
  r.render(s, {}, camera_looking_along_x());
  for (float z : r.depth_z_m()) ASSERT_NEAR(z, 3.0F, 1e-4F);
  EXPECT_NEAR(r.cos_incidence()[24 * 64 + 32], 1.0F, 1e-3F);
  // Shading leaves a face seen head-on at 0.6..1 of its albedo.
  EXPECT_GT(r.albedo()[0], 0.5F * 0.6F - 0.01F);
}

TEST(Renderer, ClipsSurfacesThatPassBehindTheCamera) {
  Scene s = one_texture_scene(200);
  TexturedRect floor;
  floor.origin = {-10, -10, -0.5};
  floor.size_u_m = floor.size_v_m = 20;  // under and behind the camera
  s.rects.push_back(floor);
  Renderer r;
  r.configure(CameraIntrinsics::from_hfov(80, 60, 1.2));
  r.render(s, {}, camera_looking_along_x());
  // Lower half sees the floor, at z = 0.5 / tan(angle below the horizon).
  const float z = r.depth_z_m()[59 * 80 + 40];
  EXPECT_TRUE(std::isfinite(z));
  EXPECT_GT(z, 0.5F);
  EXPECT_FALSE(std::isfinite(r.depth_z_m()[0]));  // sky above
}

TEST(Renderer, GreyOutputAppliesGainOffsetAndSeededNoise) {
  Scene s = one_texture_scene(100);
  s.rects.push_back(make_wall(2.0, 5.0, 2.0, -5.0, -3.0, 3.0, 0, 10));
  Renderer r;
  r.configure(CameraIntrinsics::from_hfov(64, 48, 1.0));
  r.render(s, {}, camera_looking_along_x());
  std::vector<std::uint8_t> a(64 * 48), b(64 * 48), c(64 * 48), clean(64 * 48);
  r.to_grey(clean.data(), 64, 1.0F, 0.0F, 0.0F, 1);
  r.to_grey(a.data(), 64, 1.0F, 0.0F, 3.0F, 7);
  r.to_grey(b.data(), 64, 1.0F, 0.0F, 3.0F, 7);
  r.to_grey(c.data(), 64, 1.0F, 0.0F, 3.0F, 8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double var = 0;
  for (std::size_t i = 0; i < a.size(); ++i) var += (a[i] - clean[i]) * (a[i] - clean[i]);
  EXPECT_NEAR(std::sqrt(var / a.size()), 3.0, 0.4);
  std::vector<std::uint8_t> dim(64 * 48);
  r.to_grey(dim.data(), 64, 0.5F, 10.0F, 0.0F, 1);
  EXPECT_NEAR(dim[100], 0.5 * clean[100] + 10, 1.0);
}
