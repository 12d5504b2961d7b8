#include "estimation/filters/planar_velocity_ekf.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

using robot::filters::PlanarVelocityEkf;

namespace {
bool symmetric_positive_definite(const PlanarVelocityEkf::Covariance& P) {
  if ((P - P.transpose()).cwiseAbs().maxCoeff() > 1e-12 * std::max(1.0, P.cwiseAbs().maxCoeff())) return false;
  const Eigen::SelfAdjointEigenSolver<PlanarVelocityEkf::Covariance> es(P, Eigen::EigenvaluesOnly);
  return es.eigenvalues().minCoeff() > 0;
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
