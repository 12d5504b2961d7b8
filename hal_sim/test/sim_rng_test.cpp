#include "hal_sim/sim_rng.hpp"

#include <gtest/gtest.h>

#include <cmath>

using robot::sim::SimRng;

TEST(SimRng, SameSeedSameStreamDifferentSeedDifferent) {
  SimRng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = a.next_u64();
    ASSERT_EQ(x, b.next_u64());
    differs |= x != c.next_u64();
  }
  EXPECT_TRUE(differs);
}

TEST(SimRng, NormalHasUnitMomentsAndUniformStaysInRange) {
  SimRng r(7);
  double sum = 0, sq = 0;
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i) {
    const double x = r.normal();
    sum += x;
    sq += x * x;
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
  EXPECT_NEAR(sum / kN, 0.0, 0.01);
  EXPECT_NEAR(sq / kN, 1.0, 0.02);
}
