#include "control/wheel_odometry.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

using robot::control::WheelOdometry;
using robot::control::WheelOdometryParams;

namespace {
WheelOdometry make(double r = 0.1, double b = 0.5) {
  WheelOdometry o;
  WheelOdometryParams p;
  p.wheel_radius_m = r;
  p.wheel_separation_m = b;
  o.configure(p);
  return o;
}
}  // namespace

TEST(WheelOdometry, StraightLineIsExact) {
  WheelOdometry o = make();
  o.update(0, 0, 0);
  for (int i = 1; i <= 100; ++i) o.update(0.1 * i, 0.1 * i, 0.01);  // 10 rad of wheel = 1 m
  EXPECT_NEAR(o.estimate().pose.x_m, 1.0, 1e-12);
  EXPECT_NEAR(o.estimate().pose.y_m, 0.0, 1e-12);
  EXPECT_NEAR(o.estimate().velocity.linear_mps, 1.0, 1e-9);
  EXPECT_TRUE(o.estimate().healthy);
}

TEST(WheelOdometry, ConstantRatesTraceTheRightCircle) {
  // Left 4 rad/s, right 6 rad/s, r = 0.1, b = 0.5: v = 0.5 m/s, w = 0.4 rad/s, radius 1.25 m.
  WheelOdometry o = make();
  const double dt = 0.001;
  const int n = static_cast<int>(std::round((std::numbers::pi / 0.4) / dt));  // half a circle
  o.update(0, 0, 0);
  for (int i = 1; i <= n; ++i) o.update(4.0 * dt * i, 6.0 * dt * i, dt);
  const double t = n * dt;
  EXPECT_NEAR(o.estimate().pose.x_m, 1.25 * std::sin(0.4 * t), 1e-6);
  EXPECT_NEAR(o.estimate().pose.y_m, 1.25 * (1 - std::cos(0.4 * t)), 1e-6);
  EXPECT_NEAR(std::abs(o.estimate().pose.yaw_rad), std::numbers::pi, 1e-3);
}

TEST(WheelOdometry, RejectsGlitchesAndNaN) {
  WheelOdometry o = make();
  o.update(0, 0, 0);
  o.update(0.1, 0.1, 0.01);
  o.update(500.0, 0.1, 0.01);  // an encoder jump no wheel can make
  EXPECT_FALSE(o.estimate().healthy);
  EXPECT_EQ(o.rejected_steps(), 1u);
  o.update(std::nan(""), 0.1, 0.01);
  EXPECT_EQ(o.rejected_steps(), 2u);
  EXPECT_TRUE(std::isfinite(o.estimate().pose.x_m));
}

TEST(WheelOdometry, CovarianceGrowsAndStaysSymmetricPositive) {
  WheelOdometry o = make();
  o.update(0, 0, 0);
  double prev_trace = 0;
  for (int i = 1; i <= 2000; ++i) {
    o.update(0.01 * i, 0.012 * i, 0.01);
    const Eigen::Matrix3d& P = o.estimate().covariance;
    ASSERT_LT((P - P.transpose()).norm(), 1e-12);
    ASSERT_GE(P.trace(), prev_trace);
    prev_trace = P.trace();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(o.estimate().covariance);
  EXPECT_GT(es.eigenvalues().minCoeff(), -1e-15);
  EXPECT_GT(prev_trace, 0.0);
}
