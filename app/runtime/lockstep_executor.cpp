#include "app/runtime/lockstep_executor.hpp"

#include <limits>

namespace robot::runtime {

void LockstepExecutor::add(LoopRunner& runner) { entries_.push_back({&runner, 0}); }

hal::timestamp_ns LockstepExecutor::run_until(hal::timestamp_ns end, const std::atomic<bool>& stop) {
  if (!started_) {
    start_ = clock_.now();
    started_ = true;
  }
  while (!stop.load(std::memory_order_relaxed)) {
    hal::timestamp_ns next = std::numeric_limits<hal::timestamp_ns>::max();
    for (const Entry& e : entries_) {
      const hal::timestamp_ns due = start_ + static_cast<hal::timestamp_ns>(e.next_cycle) * e.runner->period_ns();
      if (due < next) next = due;
    }
    if (entries_.empty() || next > end) break;
    clock_.advance_to(next);
    for (Entry& e : entries_) {
      const hal::timestamp_ns due = start_ + static_cast<hal::timestamp_ns>(e.next_cycle) * e.runner->period_ns();
      if (due != next) continue;
      e.runner->run_cycle(due, 0, 0);
      ++e.next_cycle;
    }
  }
  return clock_.now();
}

}  // namespace robot::runtime
