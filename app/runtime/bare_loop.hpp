#pragma once
// The yardstick for robotd's loop timing: a thread that only sleeps to absolute deadlines, set up
// as the real-time executor sets up a loop (priority, CPU, prefaulted stack) and counted the same
// way. Its lateness is what the kernel and the machine give at that priority; a loop's lateness
// beyond it is robotd's own doing (its other loops, its locks, its page faults).
#include <atomic>
#include <cstdint>

#include "app/runtime/lateness_histogram.hpp"
#include "drivers/hal/time.hpp"

namespace robot::runtime {

struct BareLoopSpec {
  double rate_hz = 100;
  int priority = 0;  // SCHED_FIFO (0: normal scheduling)
  int cpu = -1;
};

struct BareLoopResult {
  LatenessHistogram lateness;
  std::uint64_t cycles = 0;
  std::uint64_t skipped_periods = 0;
  bool setup_ok = true;
  char message[160] = {};  // why the priority or CPU was refused, when !setup_ok
};

// Runs on the calling thread from `first_deadline` until a deadline reaches `end` or `stop` is set.
void run_bare_loop(const BareLoopSpec& spec, hal::timestamp_ns first_deadline, hal::timestamp_ns end, BareLoopResult& out,
                   const std::atomic<bool>* stop = nullptr) noexcept;

}  // namespace robot::runtime
