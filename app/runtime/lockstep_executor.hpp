#pragma once
// Runs loop bodies on the simulated clock, as fast as the CPU allows. At each step the clock jumps
// to the earliest pending deadline and every loop due then runs, in the order the loops were added,
// so the same inputs give the same interleaving and bit-identical results. Lateness is 0 by definition.
#include <atomic>
#include <cstddef>
#include <vector>

#include "app/runtime/loop_runner.hpp"
#include "drivers/hal/clock.hpp"

namespace robot::runtime {

class LockstepExecutor {
 public:
  explicit LockstepExecutor(hal::SimClock& clock) : clock_(clock) {}
  void add(LoopRunner& runner);  // start-up only (allocates)
  // Runs until sim time passes `end` (inclusive) or `stop` becomes true; returns the last sim time.
  hal::timestamp_ns run_until(hal::timestamp_ns end, const std::atomic<bool>& stop);

 private:
  struct Entry {
    LoopRunner* runner;
    std::uint64_t next_cycle;  // deadlines are start + k * period: integer ns, no drift
  };
  hal::SimClock& clock_;
  hal::timestamp_ns start_ = 0;
  bool started_ = false;
  std::vector<Entry> entries_;
};

}  // namespace robot::runtime
