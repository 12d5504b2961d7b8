// Teleoperation claims the steering like a pipeline, and of several operators the first steers
// until it has been silent for the steering timeout.
#include "app/robotd/teleop_input.hpp"

#include <gtest/gtest.h>

namespace robot::app {
namespace {

constexpr hal::duration_ns kTimeout = 500'000'000;

TEST(TeleopInput, CannotShareTheSteeringWithAPipelineThatSteers) {
  SteeringClaim steering;
  ASSERT_NE(steering.claim("person_following"), nullptr);
  hal::SimClock clock;
  TeleopInput t;
  EXPECT_EQ(t.claim(steering, clock, kTimeout), "person_following");
  EXPECT_FALSE(t.command(0.3, 0.0, 1));
}

TEST(TeleopInput, TheFirstOperatorSteersUntilSilentForTheTimeout) {
  SteeringClaim steering;
  hal::SimClock clock(1'000'000'000);
  TeleopInput t;
  ASSERT_EQ(t.claim(steering, clock, kTimeout), "");
  EXPECT_EQ(steering.owner(), "teleop");
  EXPECT_TRUE(t.command(0.3, 0.1, 1));
  SteeringCommand c;
  ASSERT_TRUE(steering.mailbox().read(c));
  EXPECT_EQ(c.linear_mps, 0.3);
  EXPECT_FALSE(c.hold);
  EXPECT_EQ(c.timestamp_ns, 1'000'000'000);
  // A second operator is refused while the first keeps talking...
  clock.advance_to(1'200'000'000);
  EXPECT_FALSE(t.command(-1.0, 0.0, 2));
  EXPECT_FALSE(steering.mailbox().read(c));  // nothing new published
  clock.advance_to(1'400'000'000);
  EXPECT_TRUE(t.command(0.2, 0.0, 1));
  clock.advance_to(1'800'000'000);
  EXPECT_FALSE(t.command(-1.0, 0.0, 2));  // 0.4 s since the first one's last command
  // ... and takes over once the first has been silent for longer than the timeout.
  clock.advance_to(1'950'000'000);
  EXPECT_TRUE(t.command(-0.5, 0.0, 2));
  ASSERT_TRUE(steering.mailbox().read(c));
  EXPECT_EQ(c.linear_mps, -0.5);
  EXPECT_EQ(t.received(), 3u);
  EXPECT_EQ(t.refused(), 2u);
  EXPECT_EQ(t.operators(), 2u);
}

}  // namespace
}  // namespace robot::app
