#include "app/runtime/lockstep_executor.hpp"

#include <gtest/gtest.h>

#include <vector>

using namespace robot;

namespace {
struct Trace : runtime::LoopBody {
  Trace(char id, std::vector<std::pair<char, hal::timestamp_ns>>& log) : id_(id), log_(log) {}
  void step(hal::timestamp_ns now) noexcept override { log_.emplace_back(id_, now); }
  char id_;
  std::vector<std::pair<char, hal::timestamp_ns>>& log_;
};

std::vector<std::pair<char, hal::timestamp_ns>> run(double a_hz, double b_hz, double seconds) {
  std::vector<std::pair<char, hal::timestamp_ns>> log;
  log.reserve(1000);
  Trace a('a', log), b('b', log);
  runtime::LoopConfig ca, cb;
  ca.rate_hz = a_hz;
  cb.rate_hz = b_hz;
  runtime::LoopRunner ra(a, ca), rb(b, cb);
  hal::SimClock clock;
  runtime::LockstepExecutor ex(clock);
  ex.add(ra);
  ex.add(rb);
  std::atomic<bool> stop{false};
  ex.run_until(hal::from_seconds(seconds), stop);
  return log;
}
}  // namespace

TEST(LockstepExecutor, RunsEachLoopAtItsRateInRegistrationOrder) {
  const auto log = run(100, 25, 0.1);
  int na = 0, nb = 0;
  for (const auto& [id, t] : log) (id == 'a' ? na : nb)++;
  EXPECT_EQ(na, 11);  // t = 0, 10, ..., 100 ms inclusive
  EXPECT_EQ(nb, 3);   // t = 0, 40, 80 ms
  ASSERT_GE(log.size(), 2u);
  EXPECT_EQ(log[0].first, 'a');  // same instant: the loop added first runs first
  EXPECT_EQ(log[1].first, 'b');
  for (std::size_t i = 1; i < log.size(); ++i) ASSERT_GE(log[i].second, log[i - 1].second);
}

TEST(LockstepExecutor, SameSetupSameSchedule) {
  EXPECT_EQ(run(333, 70, 2.0), run(333, 70, 2.0));
}

TEST(LockstepExecutor, StatsShowZeroLatenessAndNominalRate) {
  struct Nop : runtime::LoopBody {
    void step(hal::timestamp_ns) noexcept override {}
  } nop;
  runtime::LoopConfig c;
  c.rate_hz = 200;
  runtime::LoopRunner r(nop, c);
  hal::SimClock clock;
  runtime::LockstepExecutor ex(clock);
  ex.add(r);
  std::atomic<bool> stop{false};
  ex.run_until(hal::from_seconds(1.0), stop);
  EXPECT_EQ(r.stats().cycles, 201u);
  EXPECT_DOUBLE_EQ(r.stats().lateness.max_us(), 0.0);
  EXPECT_NEAR(r.stats().measured_rate_hz(200), 200.0, 1e-9);
  EXPECT_EQ(clock.now(), hal::from_seconds(1.0));
}

TEST(LockstepExecutor, StopsWhenAsked) {
  struct Stopper : runtime::LoopBody {
    std::atomic<bool>* flag;
    int n = 0;
    void step(hal::timestamp_ns) noexcept override {
      if (++n == 5) flag->store(true);
    }
  } s;
  std::atomic<bool> stop{false};
  s.flag = &stop;
  runtime::LoopConfig c;
  runtime::LoopRunner r(s, c);
  hal::SimClock clock;
  runtime::LockstepExecutor ex(clock);
  ex.add(r);
  ex.run_until(hal::from_seconds(100.0), stop);
  EXPECT_EQ(s.n, 5);
}
