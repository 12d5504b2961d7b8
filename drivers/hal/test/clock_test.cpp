#include "drivers/hal/clock.hpp"

#include <gtest/gtest.h>

using namespace robot::hal;

TEST(SimClock, NeverMovesBackwards) {
  SimClock c(100);
  EXPECT_TRUE(c.advance_to(200));
  EXPECT_FALSE(c.advance_to(150));
  EXPECT_EQ(c.now(), 200);
  EXPECT_TRUE(c.advance_to(200));
}

TEST(MonotonicClock, IsNonDecreasing) {
  MonotonicClock c;
  timestamp_ns prev = c.now();
  for (int i = 0; i < 1000; ++i) {
    const timestamp_ns t = c.now();
    ASSERT_GE(t, prev);
    prev = t;
  }
  EXPECT_GT(prev, 0);
}

TEST(Time, ConvertsRatesAndSeconds) {
  EXPECT_EQ(period_from_rate_hz(100.0), 10 * kNsPerMs);
  EXPECT_EQ(from_seconds(1.5), 1'500'000'000);
  EXPECT_DOUBLE_EQ(to_seconds(250 * kNsPerMs), 0.25);
}
