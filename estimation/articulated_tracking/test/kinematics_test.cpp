// The analytic Jacobians of the feature projections against central differences, and the
// kinematics against the boxes the renderer draws.
#include <gtest/gtest.h>

#include <random>

#include "estimation/articulated_tracking/arm_kinematics.hpp"
#include "estimation/articulated_tracking/test/test_arm.hpp"

namespace robot::articulated {
namespace {

void check_jacobians(const ArmModel& m, std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-1.0, 1.0), len(0.2, 0.5);
  ArmKinematics kin;
  kin.configure(m);
  for (int trial = 0; trial < 20; ++trial) {
    double q[kMaxJoints] = {}, L[kMaxLinks] = {};
    for (int j = 0; j < m.joint_count(); ++j) q[j] = angle(rng);
    for (int l = 0; l < m.link_count(); ++l) L[l] = len(rng);
    kin.update(q, L);
    for (int f = 0; f < m.feature_count(); ++f) {
      Eigen::Vector2d px;
      PixelJointJacobian dq;
      PixelLengthJacobian dl;
      ASSERT_TRUE(kin.project_feature(f, px, &dq, &dl));
      const double h = 1e-6;
      for (int j = 0; j < m.joint_count(); ++j) {
        double qp[kMaxJoints], qm[kMaxJoints];
        std::copy(q, q + kMaxJoints, qp);
        std::copy(q, q + kMaxJoints, qm);
        qp[j] += h;
        qm[j] -= h;
        Eigen::Vector2d a, b;
        kin.update(qp, L);
        kin.project_feature(f, a);
        kin.update(qm, L);
        kin.project_feature(f, b);
        const Eigen::Vector2d numeric = (a - b) / (2 * h);
        EXPECT_NEAR((numeric - dq.col(j)).norm(), 0.0, 1e-4 * (1.0 + numeric.norm())) << "feature " << f << " joint " << j;
      }
      for (int l = 0; l < m.link_count(); ++l) {
        double Lp[kMaxLinks], Lm[kMaxLinks];
        std::copy(L, L + kMaxLinks, Lp);
        std::copy(L, L + kMaxLinks, Lm);
        Lp[l] += h;
        Lm[l] -= h;
        Eigen::Vector2d a, b;
        kin.update(q, Lp);
        kin.project_feature(f, a);
        kin.update(q, Lm);
        kin.project_feature(f, b);
        const Eigen::Vector2d numeric = (a - b) / (2 * h);
        EXPECT_NEAR((numeric - dl.col(l)).norm(), 0.0, 1e-4 * (1.0 + numeric.norm())) << "feature " << f << " link " << l;
      }
      kin.update(q, L);
    }
  }
}

TEST(ArmKinematics, AnalyticJacobiansMatchNumericOnes) {
  std::mt19937 rng(7);
  check_jacobians(test::make_test_arm(3), rng);
}

TEST(ArmKinematics, AnalyticJacobiansMatchNumericOnesForSkewAxesAndOffsets) {
  std::mt19937 rng(11);
  ArmModel m = test::make_test_arm(3);
  m.joints[1].axis = Eigen::Vector3d(0.3, -1, 0.2).normalized();
  m.joints[2].axis = Eigen::Vector3d(-0.2, 0.1, 1).normalized();
  m.joints[1].offset_m = Eigen::Vector3d(0.02, 0.01, 0.05);
  m.joints[2].offset_m = Eigen::Vector3d(0.0, -0.03, 0.01);
  check_jacobians(m, rng);
}

// A chain given by standard Denavit-Hartenberg parameters: the model's frames are the product of
// Rz(q + theta) Tz(d) Tx(a) Rx(alpha), and its Jacobians still match numeric ones.
TEST(ArmKinematics, DenavitHartenbergChainMatchesTheDhProduct) {
  struct Dh {
    double a, d, alpha, theta;
  };
  const Dh dh[3] = {{0.0, 0.1, M_PI / 2, 0.2}, {0.35, 0.0, 0.0, -0.3}, {0.3, 0.02, -M_PI / 2, 0.1}};
  ArmModel m = test::make_test_arm(3);
  m.joints.clear();
  for (int i = 0; i < 3; ++i) {
    const Dh prev = i > 0 ? dh[i - 1] : Dh{0, 0, 0, 0};
    JointModel j = joint_from_dh(prev.d, prev.alpha, dh[i].theta);
    if (i == 1) j.offset_m.x() += prev.a;  // joint 0 carries no link: its a is an offset
    m.joints.push_back(j);
  }
  m.links[0].length_m = dh[1].a;  // carried by joint 1
  m.links[1].length_m = dh[2].a;  // carried by joint 2
  ArmKinematics kin;
  kin.configure(m);
  const double q[3] = {0.4, -0.7, 1.1};
  const double L[2] = {dh[1].a, dh[2].a};
  kin.update(q, L);
  Eigen::Isometry3d T = m.T_world_base;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR((kin.joint_frame(i).matrix() - (T * Eigen::AngleAxisd(q[i] + dh[i].theta, Eigen::Vector3d::UnitZ())).matrix()).norm(), 0.0, 1e-12) << i;
    T = T * Eigen::AngleAxisd(q[i] + dh[i].theta, Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(dh[i].a, 0, dh[i].d) *
        Eigen::AngleAxisd(dh[i].alpha, Eigen::Vector3d::UnitX());
  }
  std::mt19937 rng(5);
  check_jacobians(m, rng);
}

TEST(ArmKinematics, LinkLengthMovesOnlyLaterFramesAndDistalFeatures) {
  const ArmModel m = test::make_test_arm(3);
  ArmKinematics kin;
  kin.configure(m);
  const double q[3] = {0.2, 0.5, -0.7};
  const double L[2] = {0.4, 0.32};
  kin.update(q, L);
  JointJacobian dq;
  LengthJacobian dl;
  for (int f = 0; f < m.feature_count(); ++f) {
    kin.feature_jacobian(f, dq, dl);
    const FeatureModel& fm = m.features[static_cast<std::size_t>(f)];
    // A proximal feature of link 0 does not move with any length; a distal one moves with its own.
    if (fm.link == 0) {
      EXPECT_NEAR(dl.col(1).norm(), 0.0, 1e-12);
      EXPECT_NEAR(dl.col(0).norm(), fm.from_end ? 1.0 : 0.0, 1e-12);
      EXPECT_NEAR(dq.col(2).norm(), 0.0, 1e-12);  // the elbow does not move the upper arm
    } else {
      EXPECT_NEAR(dl.col(0).norm(), 1.0, 1e-12);
    }
  }
  // The elbow frame sits at the end of the upper arm.
  const Eigen::Vector3d elbow = kin.joint_frame(1) * Eigen::Vector3d(L[0], 0, 0);
  EXPECT_NEAR((kin.joint_frame(2).translation() - elbow).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace robot::articulated
