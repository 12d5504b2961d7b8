#include "app/runtime/bare_loop.hpp"

#include <algorithm>

#include <cstdio>

#include "app/runtime/monotonic_sleep.hpp"
#include "app/runtime/thread_setup.hpp"

namespace robot::runtime {

void run_bare_loop(const BareLoopSpec& spec, hal::timestamp_ns first_deadline, hal::timestamp_ns end, BareLoopResult& out,
                   const std::atomic<bool>* stop) noexcept {
  const SetupResult prio = set_realtime_priority(spec.priority);
  const SetupResult aff = set_cpu_affinity(spec.cpu);
  for (const SetupResult* r : {&prio, &aff}) {
    if (!r->ok && out.setup_ok) {
      out.setup_ok = false;
      std::snprintf(out.message, sizeof out.message, "%s", r->message);
    }
  }
  prefault_stack();
  const auto period = static_cast<hal::duration_ns>(1e9 / spec.rate_hz);
  // The same accounting as RealtimeExecutor: a wake-up a period or more late skips the missed
  // deadlines instead of running a burst.
  for (hal::timestamp_ns deadline = first_deadline; deadline < end && !(stop && stop->load(std::memory_order_relaxed)); deadline += period) {
    sleep_until(deadline);
    const hal::duration_ns late = monotonic_now() - deadline;
    if (late >= period) {
      // Only the deadlines before the end were missed; a wake-up past it ran the last one.
      const auto skipped = static_cast<std::uint64_t>(std::min(late, end - 1 - deadline) / period);
      out.skipped_periods += skipped;
      deadline += static_cast<hal::duration_ns>(skipped) * period;
    }
    out.lateness.record(late);
    ++out.cycles;
  }
}

}  // namespace robot::runtime
