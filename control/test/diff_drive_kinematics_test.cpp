#include "control/diff_drive_kinematics.hpp"

#include <gtest/gtest.h>

using robot::control::BodyVelocity;
using robot::control::DiffDriveKinematics;
using robot::control::WheelRates;

TEST(DiffDriveKinematics, RoundTripsBodyVelocity) {
  const DiffDriveKinematics k(0.1, 0.45, 12.0);
  for (double v : {-0.5, 0.0, 0.3, 0.8})
    for (double w : {-1.2, 0.0, 0.7}) {
      const BodyVelocity b = k.to_body(k.to_wheels({v, w}));
      EXPECT_NEAR(b.linear_mps, v, 1e-12);
      EXPECT_NEAR(b.angular_radps, w, 1e-12);
    }
}

TEST(DiffDriveKinematics, TurningLeftSpinsRightWheelFaster) {
  const DiffDriveKinematics k(0.1, 0.5, 12.0);
  const WheelRates r = k.to_wheels({0.0, 1.0});
  EXPECT_DOUBLE_EQ(r.left_radps, -2.5);  // -w*b/2/r
  EXPECT_DOUBLE_EQ(r.right_radps, 2.5);
}

TEST(DiffDriveKinematics, SaturationKeepsCurvature) {
  const DiffDriveKinematics k(0.1, 0.5, 5.0);
  WheelRates r = k.to_wheels({1.0, 1.0});  // 7.5 and 12.5 rad/s
  const BodyVelocity before = k.to_body(r);
  EXPECT_TRUE(k.saturate(r));
  EXPECT_NEAR(std::max(std::abs(r.left_radps), std::abs(r.right_radps)), 5.0, 1e-12);
  const BodyVelocity after = k.to_body(r);
  EXPECT_NEAR(after.angular_radps / after.linear_mps, before.angular_radps / before.linear_mps, 1e-12);
  WheelRates slow = k.to_wheels({0.1, 0.0});
  EXPECT_FALSE(k.saturate(slow));
}
