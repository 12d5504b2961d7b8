// The image-based steering law: signs, the feed-forward term, the lateral term, slowing and
// turning on the spot in turns, holding.
#include <gtest/gtest.h>

#include <cmath>

#include "control/image_based_steering.hpp"

namespace robot::control {
namespace {

TEST(ImageBasedSteering, TurnsTowardsTheNextKeyImage) {
  ImageSteeringParams p;
  ImageSteeringInput in;
  in.localised = true;
  in.fx_px = 200;
  in.centroid_error_px = 20;  // the features sit right of where the key image has them: turn right
  const ImageSteeringCommand c = image_based_steering(p, in);
  EXPECT_FALSE(c.hold);
  EXPECT_NEAR(c.steering_rad, -p.a * std::atan(0.1), 1e-12);
  EXPECT_LT(c.angular_radps, 0);
  in.centroid_error_px = -20;
  EXPECT_GT(image_based_steering(p, in).angular_radps, 0);
  in.centroid_error_px = 0;
  const ImageSteeringCommand straight = image_based_steering(p, in);
  EXPECT_EQ(straight.angular_radps, 0);
  EXPECT_EQ(straight.linear_mps, p.cruise_speed_mps);
}

TEST(ImageBasedSteering, FeedForwardOfATurnAndSlowerInIt) {
  ImageSteeringParams p;
  ImageSteeringInput in;
  in.localised = true;
  in.fx_px = 200;
  in.feed_forward_radps = 0.3;  // the taught path turns left at 0.3 rad/s at this progress rate
  in.turn_ahead_rad = 0.4;
  const ImageSteeringCommand c = image_based_steering(p, in);
  EXPECT_NEAR(c.angular_radps, p.b * 0.3, 1e-12);  // the feed-forward alone gives the taught yaw rate
  EXPECT_NEAR(c.steering_rad, p.b * 0.3 / p.yaw_rate_per_rad, 1e-12);
  EXPECT_TRUE(c.in_turn);
  EXPECT_EQ(c.linear_mps, p.turn_speed_mps);
  in.turn_ahead_rad = 0.5 * p.turn_threshold_rad;  // a gentle bend is driven at cruise speed
  EXPECT_EQ(image_based_steering(p, in).linear_mps, p.cruise_speed_mps);
  p.b = 0;
  EXPECT_EQ(image_based_steering(p, in).angular_radps, 0);
}

TEST(ImageBasedSteering, SteersBackTowardsTheTaughtLineAndTurnsOnTheSpotWhereItWasTaught) {
  ImageSteeringParams p;
  ImageSteeringInput in;
  in.localised = true;
  in.fx_px = 200;
  in.lateral_over_lookahead = 0.2;  // right of the taught line: turn left
  const ImageSteeringCommand c = image_based_steering(p, in);
  EXPECT_NEAR(c.angular_radps, p.yaw_rate_per_rad * p.c * std::atan(0.2), 1e-12);
  EXPECT_GT(c.angular_radps, 0);
  in.lateral_over_lookahead = -0.2;
  EXPECT_LT(image_based_steering(p, in).angular_radps, 0);
  p.c = 0;
  EXPECT_EQ(image_based_steering(p, in).angular_radps, 0);
  in.lateral_over_lookahead = 0;
  in.turn_on_spot = -1;  // the taught path turned right on the spot here
  const ImageSteeringCommand spot = image_based_steering(p, in);
  EXPECT_EQ(spot.linear_mps, 0);
  EXPECT_NEAR(spot.angular_radps, -p.spot_turn_radps, 1e-12);
  EXPECT_TRUE(spot.in_turn);
}

TEST(ImageBasedSteering, HoldsWhenNotLocalisedAndIsDoneAtTheGoal) {
  ImageSteeringParams p;
  ImageSteeringInput in;
  in.fx_px = 200;
  in.centroid_error_px = 10;
  ImageSteeringCommand c = image_based_steering(p, in);
  EXPECT_TRUE(c.hold);
  EXPECT_EQ(c.linear_mps, 0);
  in.localised = true;
  in.goal_reached = true;
  c = image_based_steering(p, in);
  EXPECT_TRUE(c.hold);
  EXPECT_TRUE(c.done);
  in.goal_reached = false;
  in.centroid_error_px = 1e6;  // clamped to the yaw-rate limit
  c = image_based_steering(p, in);
  EXPECT_NEAR(c.angular_radps, -p.max_yaw_rate_radps, 1e-12);
}

}  // namespace
}  // namespace robot::control
