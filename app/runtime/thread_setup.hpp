#pragma once
// Process and thread preparation for real-time loops. Failures are not fatal: the caller gets a
// message to print once and the loop runs with normal scheduling.
#include <cstddef>

namespace robot::runtime {

struct SetupResult {
  bool ok = true;
  char message[160] = {};  // why it failed, when !ok
};

// mlockall(MCL_CURRENT | MCL_FUTURE): no page faults after start-up.
SetupResult lock_process_memory();
// Touches `bytes` of the calling thread's stack so its pages are resident before the loop starts.
void prefault_stack(std::size_t bytes = 256 * 1024);
// SCHED_FIFO at `priority` (1..99; 0 leaves normal scheduling).
SetupResult set_realtime_priority(int priority);
// Pins the calling thread to one CPU (-1 leaves it free).
SetupResult set_cpu_affinity(int cpu);

}  // namespace robot::runtime
