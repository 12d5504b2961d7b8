#include "drivers/hal/spsc_queue.hpp"

#include <gtest/gtest.h>

#include <thread>

using robot::hal::SpscQueue;

TEST(SpscQueue, FillsToCapacityThenRefuses) {
  SpscQueue<int, 4> q;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.try_push(i));
  EXPECT_FALSE(q.try_push(99));
  EXPECT_EQ(q.rejected(), 1u);
  int v = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(q.try_pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(q.try_pop(v));
}

TEST(SpscQueue, TwoThreadsPassEveryItemInOrder) {
  SpscQueue<std::uint64_t, 64> q;
  constexpr std::uint64_t kN = 200000;
  std::thread producer([&] {
    for (std::uint64_t i = 1; i <= kN; ++i)
      while (!q.try_push(i)) std::this_thread::yield();
  });
  std::uint64_t expect = 1, v = 0;
  while (expect <= kN) {
    if (q.try_pop(v)) {
      ASSERT_EQ(v, expect);
      ++expect;
    }
  }
  producer.join();
  EXPECT_EQ(q.size_approx(), 0u);
}
