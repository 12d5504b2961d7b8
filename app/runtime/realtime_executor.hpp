#pragma once
// Runs each loop on its own thread against CLOCK_MONOTONIC, sleeping to absolute deadlines
// (clock_nanosleep, TIMER_ABSTIME). A cycle that starts more than one period late skips the
// missed deadlines (counted) instead of running a burst to catch up.
#include <atomic>
#include <thread>
#include <vector>

#include "app/runtime/loop_runner.hpp"
#include "drivers/hal/time.hpp"

namespace robot::runtime {

class RealtimeExecutor {
 public:
  RealtimeExecutor() = default;
  RealtimeExecutor(const RealtimeExecutor&) = delete;
  RealtimeExecutor& operator=(const RealtimeExecutor&) = delete;
  ~RealtimeExecutor() { join(); }

  void add(LoopRunner& runner) { runners_.push_back(&runner); }
  // Before start(): the loops see time as monotonic minus `origin` (a replay on the wall clock
  // runs on its recording's time base); deadlines stay on the monotonic clock. Default 0.
  void set_time_origin(hal::timestamp_ns origin) { origin_ = origin; }
  // Starts all threads; the first deadlines are aligned to `start` on the monotonic clock.
  void start(hal::timestamp_ns start, const std::atomic<bool>& stop);
  void join();
  // Warnings from thread setup (SCHED_FIFO refused, ...), one per loop at most; read after start.
  int warnings() const { return warnings_.load(); }

 private:
  void thread_main(LoopRunner& runner, hal::timestamp_ns start, const std::atomic<bool>& stop);
  std::vector<LoopRunner*> runners_;
  hal::timestamp_ns origin_ = 0;
  std::vector<std::thread> threads_;
  std::atomic<int> warnings_{0};
};

}  // namespace robot::runtime
