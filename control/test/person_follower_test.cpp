// The person-following law: the published proportional terms, the feed-forward that removes the
// walker's lag, and the loss behaviour (stand, turn towards the last bearing, give up).
#include <gtest/gtest.h>

#include <cmath>

#include "control/person_follower.hpp"

using robot::control::FollowCommand;
using robot::control::FollowMode;
using robot::control::FollowObservation;
using robot::control::PersonFollower;
using robot::control::PersonFollowerParams;

namespace {
constexpr std::int64_t kMs = 1'000'000;
FollowObservation seen(std::int64_t t, double d, double phi, double conf = 0.9, double v_robot = 0) {
  return {t, true, d, phi, conf, v_robot};
}
}  // namespace

TEST(PersonFollower, PublishedProportionalLaw) {
  PersonFollowerParams p;
  p.feed_forward = 0;
  PersonFollower f;
  f.configure(p);
  const FollowCommand c = f.step(0, seen(0, 2.5, 0.2));
  EXPECT_FALSE(c.hold);
  EXPECT_EQ(c.mode, FollowMode::Following);
  EXPECT_NEAR(c.linear_mps, p.k_distance_per_s * 0.5, 1e-12);
  EXPECT_NEAR(c.angular_radps, p.k_bearing_per_s * 0.2, 1e-12);
  // Nearer than desired: the same law backs off (the controller's reverse limit bounds it).
  EXPECT_NEAR(f.step(80 * kMs, seen(80 * kMs, 1.5, 0.0)).linear_mps, -p.k_distance_per_s * 0.5, 1e-12);
  EXPECT_NEAR(f.step(160 * kMs, seen(160 * kMs, 1.0, 0.0)).linear_mps, -p.k_distance_per_s * 1.0, 1e-12);
}

TEST(PersonFollower, BacksOffAPersonWhoComesNearerAndNotOneItDoesNotSee) {
  // A person standing 1.4 m away (the robot overshot when they stopped dead): with the robot
  // backing at what the law asks, the range returns to the desired distance and the wish to zero.
  PersonFollower f;
  f.configure({});
  double d = 1.4, v = 0;
  for (int k = 0; k < 200; ++k) {
    const FollowCommand c = f.step(k * 80 * kMs, seen(k * 80 * kMs, d, 0.0, 0.9, v));
    v = c.linear_mps;
    if (k == 0) {
      EXPECT_LT(v, -0.3);
    }
    EXPECT_LE(v, 0.05);  // never towards someone already too near
    d -= v * 0.08;       // the person stands: the range grows by what the robot backs
  }
  EXPECT_NEAR(d, 2.0, 0.02);
  EXPECT_NEAR(v, 0.0, 0.02);
  // Someone stepping towards the robot (the range closing at 0.5 m/s near the desired distance):
  // the robot backs away instead of standing.
  PersonFollower g;
  g.configure({});
  FollowCommand c;
  d = 2.0;
  for (int k = 0; k < 10; ++k, d -= 0.5 * 0.08) c = g.step(k * 80 * kMs, seen(k * 80 * kMs, d, 0.0));
  EXPECT_LT(c.linear_mps, -0.2);
  // Unsure of the person: it does not back away either.
  c = g.step(800 * kMs, seen(800 * kMs, 1.5, 0.0, 0.3));
  EXPECT_EQ(c.linear_mps, 0.0);
}

TEST(PersonFollower, FeedForwardOfTheWalkersSpeedRemovesTheLag) {
  // The person walks away at 0.8 m/s and the robot keeps pace at 0.8 m/s at 2.3 m: the range is
  // constant, so the published law alone asks only k1 * 0.3; with the feed-forward it asks ~1.04.
  PersonFollower f;
  f.configure({});
  FollowCommand c;
  for (int k = 0; k < 40; ++k) c = f.step(k * 80 * kMs, seen(k * 80 * kMs, 2.3, 0.0, 0.9, 0.8));
  EXPECT_NEAR(c.target_speed_mps, 0.8, 0.02);
  EXPECT_NEAR(c.linear_mps, 0.8 + 0.8 * 0.3, 0.03);
}

TEST(PersonFollower, NeverDrivesTowardsATargetItIsNotConfidentAbout) {
  PersonFollower f;
  f.configure({});
  f.step(0, seen(0, 3.0, 0.3));
  const FollowCommand c = f.step(80 * kMs, seen(80 * kMs, 3.0, 0.3, 0.3));
  EXPECT_EQ(c.linear_mps, 0.0);
  EXPECT_EQ(c.angular_radps, 0.0);
  // Nothing seen yet: hold.
  PersonFollower g;
  g.configure({});
  EXPECT_TRUE(g.step(0, {}).hold);
}

TEST(PersonFollower, LostTurnsTowardsTheLastBearingThenGivesUp) {
  PersonFollowerParams p;
  PersonFollower f;
  f.configure(p);
  f.step(0, seen(0, 2.5, -0.4));  // last seen to the right
  double turned = 0;
  FollowCommand c;
  bool turned_right = false;
  std::int64_t t = 0;
  for (; t < static_cast<std::int64_t>(p.give_up_s * 1e9) - 100 * kMs; t += 10 * kMs) {
    c = f.step(t, seen(0, 2.5, -0.4));  // the same old observation: stale after lost_after_s
    if (t <= static_cast<std::int64_t>(p.lost_after_s * 1e9)) continue;  // still fresh: followed
    EXPECT_EQ(c.linear_mps, 0.0);
    turned += c.angular_radps * 0.01;
    if (c.angular_radps < 0) turned_right = true;
    EXPECT_LE(c.angular_radps, 0.0);
  }
  EXPECT_TRUE(turned_right);
  EXPECT_NEAR(turned, -(0.4 + p.lost_sweep_margin_rad), 0.02);
  EXPECT_EQ(c.mode, FollowMode::Searching);
  c = f.step(t + 200 * kMs, seen(0, 2.5, -0.4));
  EXPECT_EQ(c.mode, FollowMode::GaveUp);
  EXPECT_TRUE(c.hold);
  // Seen again: following again.
  c = f.step(t + 300 * kMs, seen(t + 300 * kMs, 2.6, 0.0));
  EXPECT_EQ(c.mode, FollowMode::Following);
  EXPECT_GT(c.linear_mps, 0.0);
}
