#include "app/runtime/lateness_histogram.hpp"

#include <gtest/gtest.h>

using robot::runtime::LatenessHistogram;

TEST(LatenessHistogram, EmptyAndAllZero) {
  LatenessHistogram h;
  EXPECT_EQ(h.percentile_us(0.99), 0.0);
  for (int i = 0; i < 100; ++i) h.record(0);
  EXPECT_EQ(h.percentile_us(0.5), 0.0);
  EXPECT_EQ(h.percentile_us(0.999), 0.0);
  EXPECT_EQ(h.max_us(), 0.0);
}

TEST(LatenessHistogram, PercentilesAtMicrosecondResolution) {
  LatenessHistogram h;
  for (int us = 1; us <= 1000; ++us) h.record(us * 1000 + 300);  // 1.3 us ... 1000.3 us
  EXPECT_NEAR(h.percentile_us(0.50), 501, 1.0);
  EXPECT_NEAR(h.percentile_us(0.99), 991, 1.0);
  EXPECT_NEAR(h.max_us(), 1000.3, 1e-9);
  EXPECT_LE(h.percentile_us(1.0), h.max_us());
  EXPECT_EQ(h.count(), 1000u);
}

TEST(LatenessHistogram, OverflowKeepsTheExactMaximum) {
  LatenessHistogram h;
  h.record(5'000'000'000);  // five seconds late
  h.record(-10);            // early counts as on time
  EXPECT_DOUBLE_EQ(h.max_us(), 5e6);
  EXPECT_DOUBLE_EQ(h.percentile_us(1.0), 5e6);
  EXPECT_EQ(h.percentile_us(0.5), 1.0);  // upper edge of the [0, 1) us bin
}
