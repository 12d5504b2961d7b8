#include "estimation/path_following/turn_on_spot.hpp"

#include <gtest/gtest.h>

namespace robot::path_following {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kMinYaw = 2.0 * kDeg, kVertical = 0.9;

Eigen::Matrix3d rotation(double yaw_deg, double pitch_deg, double roll_deg) {
  // Camera axes: x right, y down (the base's vertical), z forward.
  return (Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

TEST(TurnOnSpot, ATurnAboutTheVerticalWithSomeVibrationIsATurn) {
  EXPECT_TRUE(is_turn_on_spot(rotation(10, 0, 0), kMinYaw, kVertical));
  EXPECT_TRUE(is_turn_on_spot(rotation(-5, 0.8, -0.5), kMinYaw, kVertical));
  EXPECT_TRUE(is_turn_on_spot(rotation(45, 1, 1), kMinYaw, kVertical));
}

TEST(TurnOnSpot, PitchAndRollOfADrivingRobotAreNoTurn) {
  // Seed 7's teach run: 2.5 deg between two views on a bare stretch, 0.7 of it about the vertical.
  // Its whole angle is above the 2 deg a turn needs, so the old test (angle only) took it for one.
  const Eigen::Matrix3d R = rotation(0.7, 2.0, 1.3);
  EXPECT_GT(Eigen::AngleAxisd(R).angle(), kMinYaw);
  EXPECT_FALSE(is_turn_on_spot(R, kMinYaw, kVertical));
  EXPECT_FALSE(is_turn_on_spot(rotation(0, 4, 0), kMinYaw, kVertical));
}

TEST(TurnOnSpot, TooSmallATurnOrNoneIsNoTurn) {
  EXPECT_FALSE(is_turn_on_spot(rotation(1.5, 0, 0), kMinYaw, kVertical));
  EXPECT_FALSE(is_turn_on_spot(Eigen::Matrix3d::Identity(), kMinYaw, kVertical));
}

TEST(TurnOnSpot, ATiltedCameraStillSeesTheBaseTurn) {
  // A camera pitched 20 deg down: the base's vertical is 20 deg off its y axis.
  const Eigen::Matrix3d tilt = rotation(0, -20, 0);
  const Eigen::Matrix3d R = tilt.transpose() * rotation(8, 0, 0) * tilt;
  EXPECT_TRUE(is_turn_on_spot(R, kMinYaw, kVertical));
}

}  // namespace
}  // namespace robot::path_following
