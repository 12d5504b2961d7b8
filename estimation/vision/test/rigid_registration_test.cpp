#include "estimation/vision/rigid_registration.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace robot;

namespace {
Eigen::Isometry3d known_motion() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1.0, 0.1).normalized())).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.12, -0.05, 0.4);
  return T;
}

// A room-like cloud: points on a few planes at 1-4 m.
std::vector<Eigen::Vector3d> scene(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.5, 1.5), z(1.0, 4.0);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng) * 0.7, z(rng));
  return p;
}

double rotation_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}
}  // namespace

TEST(RigidTransformSvd, RecoversAKnownTransformExactlyWithoutNoise) {
  std::mt19937 rng(1);
  const auto src = scene(50, rng);
  const Eigen::Isometry3d T = known_motion();
  std::vector<Eigen::Vector3d> dst;
  for (const auto& p : src) dst.push_back(T * p);
  Eigen::Isometry3d est;
  ASSERT_TRUE(vision::rigid_transform_svd(src, dst, {}, est));
  EXPECT_LT((est.translation() - T.translation()).norm(), 1e-6);
  EXPECT_LT(rotation_error(est, T), 1e-6);
}

TEST(RigidTransformSvd, NoisyPointsGiveAClosePose) {
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0.0, 0.01);
  const auto src = scene(200, rng);
  const Eigen::Isometry3d T = known_motion();
  std::vector<Eigen::Vector3d> dst;
  for (const auto& p : src) dst.push_back(T * p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  Eigen::Isometry3d est;
  ASSERT_TRUE(vision::rigid_transform_svd(src, dst, {}, est));
  EXPECT_LT((est.translation() - T.translation()).norm(), 0.01);
  EXPECT_LT(rotation_error(est, T), 0.005);
}

TEST(RigidTransformSvd, CollinearPointsAreRefused) {
  std::vector<Eigen::Vector3d> src, dst;
  for (int i = 0; i < 10; ++i) {
    src.emplace_back(0.1 * i, 0.2 * i, 1.0 + 0.3 * i);
    dst.push_back(known_motion() * src.back());
  }
  Eigen::Isometry3d est;
  EXPECT_FALSE(vision::rigid_transform_svd(src, dst, {}, est));
}

TEST(RansacRigid, RejectsFortyPercentOutliers) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.005);
  std::uniform_real_distribution<double> wild(-2.0, 2.0);
  const auto src = scene(150, rng);
  const Eigen::Isometry3d T = known_motion();
  std::vector<Eigen::Vector3d> dst;
  for (std::size_t i = 0; i < src.size(); ++i) {
    if (i % 5 < 2) dst.push_back(src[i] + Eigen::Vector3d(wild(rng), wild(rng), wild(rng)));  // 40 % wrong matches
    else dst.push_back(T * src[i] + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  vision::RansacRigid ransac;
  ransac.configure(512);
  const vision::RigidRegistration r = ransac.estimate(src, dst);
  ASSERT_TRUE(r.valid()) << vision::to_string(r.status);
  EXPECT_NEAR(r.inlier_ratio, 0.6, 0.03);
  EXPECT_LT((r.transform.translation() - T.translation()).norm(), 0.005);
  EXPECT_LT(rotation_error(r.transform, T), 0.003);
  EXPECT_LT(r.rms_m, 0.015);
  for (std::uint16_t i : ransac.inlier_indices()) EXPECT_GE(i % 5, 2) << "an outlier was kept";
  // Deterministic: the same pairs, the same answer.
  const vision::RigidRegistration again = ransac.estimate(src, dst);
  EXPECT_EQ(again.inliers, r.inliers);
  EXPECT_EQ((again.transform.matrix() - r.transform.matrix()).norm(), 0.0);
}

TEST(RansacRigid, UnrelatedPairsAreInvalidNeverAConfidentMotion) {
  // Two frames with no overlap: every "match" pairs unrelated points.
  std::mt19937 rng(4);
  const auto src = scene(120, rng);
  const auto dst = scene(120, rng);
  vision::RansacRigid ransac;
  ransac.configure(512);
  const vision::RigidRegistration r = ransac.estimate(src, dst);
  EXPECT_FALSE(r.valid());
  EXPECT_TRUE(r.status == vision::RegistrationStatus::LowInlierRatio || r.status == vision::RegistrationStatus::TooFewInliers)
      << vision::to_string(r.status);
}

TEST(RansacRigid, TooFewPairsAndALineAreInvalid) {
  vision::RansacRigid ransac;
  ransac.configure(64);
  std::vector<Eigen::Vector3d> a = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}}, b = a;
  EXPECT_EQ(ransac.estimate(a, b).status, vision::RegistrationStatus::TooFewPairs);
  std::vector<Eigen::Vector3d> line, line2;
  std::mt19937 rng(5);
  std::normal_distribution<double> tiny(0.0, 0.002);
  for (int i = 0; i < 40; ++i) {
    line.emplace_back(0.05 * i + tiny(rng), tiny(rng), 2.0 + tiny(rng));
    line2.push_back(line.back() + Eigen::Vector3d(0.1, 0, 0));
  }
  EXPECT_EQ(ransac.estimate(line, line2).status, vision::RegistrationStatus::Collinear);
}
