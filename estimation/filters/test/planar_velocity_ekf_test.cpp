#include "estimation/filters/planar_velocity_ekf.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>

using robot::filters::PlanarVelocityEkf;

namespace {
// The filter's own states positive definite; with the pose clone (an exact copy when taken, so
// the whole matrix is then only semi-definite) at least positive semi-definite.
bool symmetric_positive_definite(const PlanarVelocityEkf::Covariance& P) {
  if ((P - P.transpose()).cwiseAbs().maxCoeff() > 1e-12 * std::max(1.0, P.cwiseAbs().maxCoeff())) return false;
  constexpr int kOwn = PlanarVelocityEkf::CloneX;
  const Eigen::Matrix<double, kOwn, kOwn> own = P.topLeftCorner<kOwn, kOwn>();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, kOwn, kOwn>> es(own, Eigen::EigenvaluesOnly);
  const Eigen::SelfAdjointEigenSolver<PlanarVelocityEkf::Covariance> all(P, Eigen::EigenvaluesOnly);
  return es.eigenvalues().minCoeff() > 0 && all.eigenvalues().minCoeff() > -1e-12 * P.cwiseAbs().maxCoeff();
}
}  // namespace

TEST(PlanarVelocityEkf, CovarianceStaysSymmetricPositiveDefiniteOver10000Steps) {
  PlanarVelocityEkf f;
  f.configure({});
  f.reset(0, 0, 0, 0);
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0, 1);
  std::int64_t t = 0;
  int failures = 0;
  for (int k = 0; k < 10000; ++k) {
    t += 10'000'000;  // 100 Hz
    f.predict(0.3 * std::sin(k * 0.01) + 0.01 * n(rng), 0.2 * std::cos(k * 0.003) + 0.02 * n(rng), 0.02 * n(rng), t);
    if (k % 4 == 0) {  // camera at 25 Hz, sometimes very confident, sometimes not
      const double s = k % 400 < 200 ? 1e-3 : 0.5;
      f.observe_velocity(Eigen::Vector3d(0.3 + s * n(rng), s * n(rng), 0.1 + s * n(rng)), Eigen::Matrix3d::Identity() * s * s);
    }
    if (k % 2 == 0) f.observe_wheels(0.3 + 0.01 * n(rng), 0.1 + 0.02 * n(rng), 0.01, 0.02);
    if (k % 50 == 0) f.clone_pose();  // a keyframe, and the motion since one, like the ToF odometry
    if (k % 50 == 48)
      f.observe_relative_pose(Eigen::Vector3d(0.144 + 0.003 * n(rng), 0.003 * n(rng), 0.048 + 0.002 * n(rng)),
                              Eigen::Vector3d(1e-5, 1e-5, 4e-6).asDiagonal());
    if (!symmetric_positive_definite(f.covariance())) ++failures;
  }
  EXPECT_EQ(failures, 0);
  EXPECT_TRUE(f.state().allFinite());
}

TEST(PlanarVelocityEkf, ImuAloneIntegratesATurnAndTheCovarianceGrows) {
  PlanarVelocityEkf f;
  robot::filters::PlanarEkfParams p;
  p.gyro_bias_initial_sigma = 1e-6;
  f.configure(p);
  f.reset(0, 0, 0, 0);
  const double p0 = f.covariance()(PlanarVelocityEkf::Yaw, PlanarVelocityEkf::Yaw);
  std::int64_t t = 0;
  for (int k = 0; k < 100; ++k) f.predict(0.5, 0, 0, t += 10'000'000);  // 0.5 rad/s for 1 s
  EXPECT_NEAR(f.state()(PlanarVelocityEkf::Yaw), 0.5, 1e-9);
  EXPECT_GT(f.covariance()(PlanarVelocityEkf::Yaw, PlanarVelocityEkf::Yaw), p0);
}

TEST(PlanarVelocityEkf, WheelsAndGyroTogetherRevealTheGyroBias) {
  PlanarVelocityEkf f;
  f.configure({});
  f.reset(0, 0, 0, 0);
  std::int64_t t = 0;
  const double bias = 0.02;
  for (int k = 0; k < 3000; ++k) {  // 30 s standing still: the gyro reads its bias, the wheels zero
    f.predict(bias, 0, 0, t += 10'000'000);
    f.observe_wheels(0.0, 0.0, 0.005, 0.005);
  }
  EXPECT_NEAR(f.state()(PlanarVelocityEkf::Bias), bias, 0.002);
  EXPECT_LT(std::abs(f.state()(PlanarVelocityEkf::Yaw)), 0.01);
}

TEST(PlanarVelocityEkf, AnOutlierObservationIsGatedAndNaNIsIgnored) {
  PlanarVelocityEkf f;
  f.configure({});
  f.reset(0, 0, 0, 0);
  std::int64_t t = 0;
  for (int k = 0; k < 50; ++k) {
    f.predict(0, 0, 0, t += 10'000'000);
    f.observe_wheels(0, 0, 0.01, 0.01);
  }
  const auto before = f.state();
  EXPECT_LT(f.observe_velocity(Eigen::Vector3d(5.0, 0, 0), Eigen::Matrix3d::Identity() * 1e-4), 0.0);
  EXPECT_EQ(f.state(), before);
  f.predict(std::nan(""), 0, 0, t += 10'000'000);
  EXPECT_LT(f.observe_velocity(Eigen::Vector3d(std::nan(""), 0, 0), Eigen::Matrix3d::Identity()), 0.0);
  EXPECT_TRUE(f.state().allFinite());
}

namespace {
// A base that drives 0.3 m/s straight for 3 s, then turns at 1 rad/s for 1.5 s while creeping on
// (0.05 m/s; speed changes at 0.5 m/s^2),
// four times; an exact gyro; wheels that, on their nominal geometry, over-state turns by 6 % (wider
// track, skid) and read a straight drive as a 0.025 rad/m curve (radius difference). Returns the
// final heading error.
double drive_with_wheel_errors(PlanarVelocityEkf& f, double gyro_bias) {
  f.reset(0, 0, 0, 0);
  std::int64_t t = 0;
  double yaw = 0;
  for (int i = 0; i < 100; ++i) {  // 1 s standing still: the gyro bias shows
    f.predict(gyro_bias, 0, 0, t += 10'000'000);
    f.observe_wheels(0, 0, 0.005, 0.01);
  }
  double v = 0;
  for (int lap = 0; lap < 4; ++lap) {
    for (int k = 0; k < 450; ++k) {
      const bool turning = k >= 300;
      const double w = turning ? 1.0 : 0.0;
      const double dv = std::clamp((turning ? 0.05 : 0.3) - v, -0.005, 0.005);  // 0.5 m/s^2
      v += dv;
      yaw += w * 0.01;
      f.predict(w + gyro_bias, dv / 0.01, v * w, t += 10'000'000);
      f.observe_wheels(v, 1.06 * w - 0.025 * v, 0.005, 0.01);
    }
  }
  return std::remainder(f.state()(PlanarVelocityEkf::Yaw) - yaw, 2 * M_PI);
}
}  // namespace

TEST(PlanarVelocityEkf, WheelErrorStatesLearnTheTurnScaleAndTheCurvatureAgainstTheGyro) {
  PlanarVelocityEkf f;
  f.configure({});
  const double yaw_error = drive_with_wheel_errors(f, 0.002);
  EXPECT_NEAR(f.state()(PlanarVelocityEkf::WheelYawScale), 0.06, 0.01);
  EXPECT_NEAR(f.state()(PlanarVelocityEkf::WheelCurvature), -0.025, 0.005);
  EXPECT_NEAR(f.state()(PlanarVelocityEkf::Bias), 0.002, 0.001);
  // Without the states (priors of zero) the wheels' yaw rate drags the heading off the gyro's.
  robot::filters::PlanarEkfParams p;
  p.wheel_yaw_scale_initial_sigma = p.wheel_yaw_scale_walk = 0;
  p.wheel_curvature_initial_sigma = p.wheel_curvature_walk = 0;
  PlanarVelocityEkf g;
  g.configure(p);
  const double yaw_error_without = drive_with_wheel_errors(g, 0.002);
  EXPECT_LT(std::abs(yaw_error), 0.01);  // 0.6 deg after 6.3 rad of turning and 3.6 m
  EXPECT_GT(std::abs(yaw_error_without), 3 * std::abs(yaw_error));
}

TEST(PlanarVelocityEkf, TheMotionSinceAClonedPoseIsObservedAgainstIt) {
  PlanarVelocityEkf f;
  robot::filters::PlanarEkfParams p;
  p.gyro_bias_initial_sigma = 1e-6;
  f.configure(p);
  f.reset(1.0, 2.0, 0.5, 0);
  f.clone_pose();
  std::int64_t t = 0;
  for (int k = 0; k < 100; ++k) f.predict(0.1, 0, 0, t += 10'000'000);  // the gyro says 0.1 rad in 1 s
  const double var_before = f.covariance()(PlanarVelocityEkf::Yaw, PlanarVelocityEkf::Yaw);
  // The camera: 0.2 m forward and 0.05 rad since the clone, sharply.
  EXPECT_GE(f.observe_relative_pose(Eigen::Vector3d(0.2, 0, 0.05), Eigen::Vector3d(1e-6, 1e-6, 1e-8).asDiagonal(), 1e9), 0.0);
  EXPECT_NEAR(f.state()(PlanarVelocityEkf::Yaw), 0.55, 1e-3);
  EXPECT_NEAR(f.state()(PlanarVelocityEkf::Px), 1.0 + 0.2 * std::cos(0.5), 2e-3);
  EXPECT_NEAR(f.state()(PlanarVelocityEkf::Py), 2.0 + 0.2 * std::sin(0.5), 2e-3);
  // Down to what the clone itself is known to (the reset's 1e-6 rad^2), from the gyro's 2.2e-6.
  EXPECT_LT(f.covariance()(PlanarVelocityEkf::Yaw, PlanarVelocityEkf::Yaw), 0.5 * var_before);
  EXPECT_LT(f.covariance()(PlanarVelocityEkf::Yaw, PlanarVelocityEkf::Yaw),
            f.covariance()(PlanarVelocityEkf::CloneYaw, PlanarVelocityEkf::CloneYaw) + 1e-8);
  EXPECT_NEAR(f.state()(PlanarVelocityEkf::CloneYaw), 0.5, 1e-3);  // the clone was known well
}
