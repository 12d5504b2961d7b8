#include "app/runtime/realtime_executor.hpp"

#include <pthread.h>

#include <cstdio>

#include "app/runtime/monotonic_sleep.hpp"
#include "app/runtime/thread_setup.hpp"

namespace robot::runtime {

void RealtimeExecutor::start(hal::timestamp_ns start, const std::atomic<bool>& stop) {
  threads_.reserve(runners_.size());
  for (LoopRunner* r : runners_) threads_.emplace_back([this, r, start, &stop] { thread_main(*r, start, stop); });
}

void RealtimeExecutor::join() {
  for (std::thread& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

void RealtimeExecutor::thread_main(LoopRunner& runner, hal::timestamp_ns start, const std::atomic<bool>& stop) {
  const LoopConfig& cfg = runner.config();
  char thread_name[16];
  std::snprintf(thread_name, sizeof thread_name, "rt:%s", cfg.name);
  pthread_setname_np(pthread_self(), thread_name);
  const SetupResult prio = set_realtime_priority(cfg.priority);
  const SetupResult aff = set_cpu_affinity(cfg.cpu);
  for (const SetupResult* r : {&prio, &aff}) {
    if (!r->ok) {
      warnings_.fetch_add(1);
      std::fprintf(stderr, "robotd: warning: loop '%s': %s\n", cfg.name, r->message);
    }
  }
  prefault_stack();

  const hal::duration_ns period = runner.period_ns();
  hal::timestamp_ns deadline = start + cfg.phase_ns;
  while (!stop.load(std::memory_order_relaxed)) {
    sleep_until(deadline);
    const hal::timestamp_ns woke = monotonic_now();
    hal::duration_ns late = woke - deadline;
    std::uint64_t skipped = 0;
    if (late >= period) {
      skipped = static_cast<std::uint64_t>(late / period);
      deadline += static_cast<hal::duration_ns>(skipped) * period;
    }
    runner.run_cycle(deadline - origin_, woke - deadline + static_cast<hal::duration_ns>(skipped) * period, skipped);
    runner.record_step_cost(monotonic_now() - woke);
    deadline += period;
  }
}

}  // namespace robot::runtime
