#include "estimation/render/camera_model.hpp"

#include <gtest/gtest.h>

using namespace robot::render;

namespace {
CameraIntrinsics distorted() {
  CameraIntrinsics k = CameraIntrinsics::from_hfov(640, 480, 1.0);
  k.k1 = -0.28;
  k.k2 = 0.09;
  k.p1 = 0.0012;
  k.p2 = -0.0008;
  k.k3 = -0.01;
  return k;
}
}  // namespace

TEST(CameraModel, ProjectsLikeTheAnalyticFormula) {
  const CameraIntrinsics k = distorted();
  const CameraModel cam(k);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.3, -0.2, 2.0), Eigen::Vector3d(-1.1, 0.7, 3.5), Eigen::Vector3d(0, 0, 1)}) {
    const double x = p.x() / p.z(), y = p.y() / p.z(), r2 = x * x + y * y;
    const double radial = 1 + k.k1 * r2 + k.k2 * r2 * r2 + k.k3 * r2 * r2 * r2;
    const double xd = x * radial + 2 * k.p1 * x * y + k.p2 * (r2 + 2 * x * x);
    const double yd = y * radial + k.p1 * (r2 + 2 * y * y) + 2 * k.p2 * x * y;
    Eigen::Vector2d px;
    ASSERT_TRUE(cam.project(p, px));
    EXPECT_NEAR(px.x(), k.fx * xd + k.cx, 1e-9);
    EXPECT_NEAR(px.y(), k.fy * yd + k.cy, 1e-9);
  }
  Eigen::Vector2d px;
  EXPECT_FALSE(cam.project({0, 0, -1}, px));
}

TEST(CameraModel, RayInvertsProjection) {
  const CameraModel cam(distorted());
  for (double u : {5.0, 100.0, 319.5, 600.0, 634.0})
    for (double v : {3.0, 240.0, 470.0}) {
      const Eigen::Vector3d r = cam.ray({u, v});
      Eigen::Vector2d back;
      ASSERT_TRUE(cam.project(2.5 * r, back));
      EXPECT_NEAR(back.x(), u, 1e-6);
      EXPECT_NEAR(back.y(), v, 1e-6);
    }
}

TEST(CameraModel, FieldOfViewSetsFocalLength) {
  const CameraIntrinsics k = CameraIntrinsics::from_hfov(320, 240, 70.0 * M_PI / 180.0);
  EXPECT_NEAR(k.fx, 160.0 / std::tan(35.0 * M_PI / 180.0), 1e-9);
  EXPECT_DOUBLE_EQ(k.cx, 159.5);
}
