#include "app/runtime/bare_loop.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <thread>

#include "app/runtime/monotonic_sleep.hpp"
#include "app/runtime/realtime_executor.hpp"

using namespace robot;

// Bookkeeping only, never timing: the machines are shared and noisy.
TEST(BareLoop, CountsEveryDeadlineUntilTheEnd) {
  auto r = std::make_unique<runtime::BareLoopResult>();
  const hal::timestamp_ns start = runtime::monotonic_now() + hal::kNsPerMs;
  runtime::run_bare_loop({1000, 0, -1}, start, start + 20 * hal::kNsPerMs, *r);
  EXPECT_TRUE(r->setup_ok) << r->message;
  EXPECT_EQ(r->lateness.count(), r->cycles);
  // 20 deadlines, fewer only by the periods skipped when the machine stalled.
  EXPECT_EQ(r->cycles + r->skipped_periods, 20u);
}

TEST(BareLoop, AWakeUpPeriodsLateSkipsTheMissedDeadlinesAsTheExecutorDoes) {
  auto r = std::make_unique<runtime::BareLoopResult>();
  const hal::timestamp_ns now = runtime::monotonic_now();
  // The first deadline lies 10.5 periods in the past: one late wake-up, ten periods skipped.
  runtime::run_bare_loop({100, 0, -1}, now - 105 * hal::kNsPerMs, now + 25 * hal::kNsPerMs, *r);
  EXPECT_GE(r->skipped_periods, 10u);
  EXPECT_GE(r->lateness.max_us(), 100'000.0);
  EXPECT_EQ(r->lateness.count(), r->cycles);
}

TEST(BareLoop, AWakeUpPastTheEndSkipsOnlyTheDeadlinesBeforeIt) {
  auto r = std::make_unique<runtime::BareLoopResult>();
  const hal::timestamp_ns now = runtime::monotonic_now();
  // Three deadlines (100 Hz) all in the past, the end 25 ms ago: one wake-up, late by far more than
  // the three periods, and only the two deadlines after the first were skipped.
  runtime::run_bare_loop({100, 0, -1}, now - 55 * hal::kNsPerMs, now - 25 * hal::kNsPerMs, *r);
  EXPECT_EQ(r->cycles, 1u);
  EXPECT_EQ(r->skipped_periods, 2u);
}

TEST(BareLoop, ARefusedCpuIsReportedNotFatal) {
  auto r = std::make_unique<runtime::BareLoopResult>();
  const hal::timestamp_ns start = runtime::monotonic_now();
  runtime::run_bare_loop({1000, 0, 100000}, start, start + 2 * hal::kNsPerMs, *r);
  EXPECT_FALSE(r->setup_ok);
  EXPECT_NE(std::string(r->message).find("CPU affinity refused"), std::string::npos) << r->message;
  EXPECT_GT(r->cycles, 0u);
}

TEST(RealtimeExecutor, ALoopsPhaseShiftsItsDeadlines) {
  struct First : runtime::LoopBody {
    std::atomic<hal::timestamp_ns> at{0};
    void step(hal::timestamp_ns now) noexcept override {
      hal::timestamp_ns zero = 0;
      at.compare_exchange_strong(zero, now);
    }
  } a, b;
  runtime::LoopConfig ca, cb;
  ca.name = "a";
  cb.name = "b";
  ca.rate_hz = cb.rate_hz = 50;
  cb.phase_ns = 7 * hal::kNsPerMs;
  runtime::LoopRunner ra(a, ca), rb(b, cb);
  runtime::RealtimeExecutor ex;
  ex.add(ra);
  ex.add(rb);
  std::atomic<bool> stop{false};
  const hal::timestamp_ns start = runtime::monotonic_now() + 5 * hal::kNsPerMs;
  ex.start(start, stop);
  while (rb.heartbeat() == 0 || ra.heartbeat() == 0) std::this_thread::yield();
  stop = true;
  ex.join();
  // step() is given the deadline, not the wake-up time: exact whatever the machine does (a stall
  // may skip whole periods, never shift the phase).
  const hal::duration_ns period = 20 * hal::kNsPerMs;
  EXPECT_EQ((a.at.load() - start) % period, 0);
  EXPECT_EQ((b.at.load() - start - 7 * hal::kNsPerMs) % period, 0);
  EXPECT_GE(b.at.load(), start + 7 * hal::kNsPerMs);
}
