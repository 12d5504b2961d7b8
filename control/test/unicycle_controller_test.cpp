#include "control/unicycle_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace robot::control;

namespace {
UnicycleController make(UnicycleLimits l = {}) {
  UnicycleController c;
  c.configure(UnicycleGains{}, l);
  return c;
}

void integrate(Pose2d& p, const BodyVelocity& v, double dt) {
  p.yaw_rad = wrap_angle(p.yaw_rad + v.angular_radps * dt);
  p.x_m += v.linear_mps * std::cos(p.yaw_rad) * dt;
  p.y_m += v.linear_mps * std::sin(p.yaw_rad) * dt;
}
}  // namespace

TEST(UnicycleController, ReachesGoalsAllAround) {
  for (double gx : {-3.0, 0.0, 2.0})
    for (double gy : {-2.0, 1.5}) {
      UnicycleController c = make();
      Pose2d p;
      for (int i = 0; i < 4000; ++i) integrate(p, c.go_to_goal(p, gx, gy, 0.01), 0.01);
      EXPECT_LT(distance(p.x_m, p.y_m, gx, gy), 0.02) << gx << "," << gy;
      EXPECT_NEAR(c.last().linear_mps, 0.0, 0.02);
    }
}

TEST(UnicycleController, RespectsEveryLimit) {
  UnicycleLimits l;
  l.max_speed_mps = 0.5;
  l.max_accel_mps2 = 0.4;
  l.max_decel_mps2 = 0.6;
  l.max_yaw_rate_radps = 1.0;
  l.max_yaw_accel_radps2 = 2.0;
  UnicycleController c = make(l);
  const double dt = 0.01;
  Pose2d p;
  BodyVelocity prev;
  for (int i = 0; i < 3000; ++i) {
    const BodyVelocity v = c.go_to_goal(p, 5.0, -4.0, dt);
    ASSERT_LE(v.linear_mps, l.max_speed_mps + 1e-12);
    ASSERT_GE(v.linear_mps, -1e-12);  // no reverse configured
    ASSERT_LE(std::abs(v.angular_radps), l.max_yaw_rate_radps + 1e-12);
    ASSERT_LE(std::abs(v.linear_mps - prev.linear_mps), std::max(l.max_accel_mps2, l.max_decel_mps2) * dt + 1e-12);
    ASSERT_LE(std::abs(v.angular_radps - prev.angular_radps), l.max_yaw_accel_radps2 * dt + 1e-12);
    integrate(p, v, dt);
    prev = v;
  }
}

TEST(UnicycleController, TurnsBeforeDrivingToAGoalBehind) {
  UnicycleController c = make();
  const BodyVelocity v = c.go_to_goal(Pose2d{}, -2.0, 0.1, 0.01);
  EXPECT_EQ(v.linear_mps, 0.0);
  EXPECT_GT(v.angular_radps, 0.0);
}

TEST(UnicycleController, FollowTargetHoldsTheDesiredRange) {
  UnicycleController c = make();
  BodyVelocity v;
  for (int i = 0; i < 500; ++i) v = c.follow_target(3.0, 0.0, 1.5, 0.01);
  EXPECT_GT(v.linear_mps, 0.0);
  for (int i = 0; i < 500; ++i) v = c.follow_target(1.5, 0.2, 1.5, 0.01);
  EXPECT_NEAR(v.linear_mps, 0.0, 1e-9);
  EXPECT_GT(v.angular_radps, 0.0);  // target to the left: turn left
}

TEST(UnicycleController, NonFiniteInputsGiveAStop) {
  UnicycleController c = make();
  const BodyVelocity v = c.go_to_goal(Pose2d{std::nan(""), 0, 0}, 1, 1, 0.01);
  EXPECT_EQ(v.linear_mps, 0.0);
  EXPECT_EQ(v.angular_radps, 0.0);
}

TEST(UnicycleController, ABehavioursReverseWishIsBoundedByTheReverseLimit) {
  UnicycleLimits l;
  l.max_reverse_speed_mps = 0.3;
  UnicycleController c = make(l);
  BodyVelocity v;
  for (int i = 0; i < 300; ++i) {
    v = c.track({-0.8, 0.0}, 0.01);
    ASSERT_GE(v.linear_mps, -0.3 - 1e-12);
  }
  EXPECT_NEAR(v.linear_mps, -0.3, 1e-12);
  UnicycleController none = make();  // the default robot does not back up at all
  for (int i = 0; i < 300; ++i) v = none.track({-0.8, 0.0}, 0.01);
  EXPECT_EQ(v.linear_mps, 0.0);
}
