#include "app/runtime/realtime_executor.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "drivers/hal/clock.hpp"

using namespace robot;

// Functional only: counts and bookkeeping, never timing (these machines are shared and noisy).
TEST(RealtimeExecutor, RunsLoopsOnThreadsAndStops) {
  struct Count : runtime::LoopBody {
    std::atomic<int> n{0};
    hal::timestamp_ns last = 0;
    bool monotonic = true;
    void step(hal::timestamp_ns now) noexcept override {
      monotonic &= now > last;
      last = now;
      ++n;
    }
  } a, b;
  runtime::LoopConfig ca, cb;
  ca.name = "a";
  ca.rate_hz = 500;
  cb.name = "b";
  cb.rate_hz = 100;
  runtime::LoopRunner ra(a, ca), rb(b, cb);
  runtime::RealtimeExecutor ex;
  ex.add(ra);
  ex.add(rb);
  std::atomic<bool> stop{false};
  hal::MonotonicClock clock;
  ex.start(clock.now(), stop);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  stop = true;
  ex.join();
  EXPECT_GT(a.n.load(), 5);
  EXPECT_GT(b.n.load(), 1);
  EXPECT_TRUE(a.monotonic);
  EXPECT_EQ(ra.stats().cycles, static_cast<std::uint64_t>(a.n.load()));
  EXPECT_EQ(ra.stats().lateness.count(), ra.stats().cycles);
  EXPECT_EQ(ra.heartbeat(), ra.stats().cycles);
}
