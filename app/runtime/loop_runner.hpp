#pragma once
// Runs a LoopBody once per period and keeps its statistics: cycles, lateness, skipped periods and
// allocations after warm-up. Used by both executors so they count the same way.
#include <atomic>
#include <cstdint>

#include "app/runtime/lateness_histogram.hpp"
#include "app/runtime/loop_body.hpp"

namespace robot::runtime {

struct LoopConfig {
  const char* name = "loop";
  double rate_hz = 100.0;
  int priority = 0;          // SCHED_FIFO priority in real time (0: normal scheduling)
  int cpu = -1;              // CPU to pin to in real time (-1: any)
  // Real time: deadlines at start + phase + k periods. Lockstep ignores it (order at equal
  // timestamps gives the same data flow there).
  hal::duration_ns phase_ns = 0;
  std::uint64_t warmup_cycles = 100;
  bool realtime_critical = true;  // counted in the allocation-free proof
};

struct LoopStats {
  std::uint64_t cycles = 0;
  std::uint64_t skipped_periods = 0;
  std::uint64_t allocations_after_warmup = 0;
  std::uint64_t allocations_during_warmup = 0;
  hal::timestamp_ns first_cycle_ns = 0;
  hal::timestamp_ns last_cycle_ns = 0;
  LatenessHistogram lateness;
  LatenessHistogram step_duration;  // wall-clock cost of step(), real-time mode only

  double measured_rate_hz(double nominal_hz) const;
};

class LoopRunner {
 public:
  LoopRunner(LoopBody& body, const LoopConfig& cfg);
  LoopRunner(const LoopRunner&) = delete;
  LoopRunner& operator=(const LoopRunner&) = delete;

  // One cycle scheduled for `deadline`, started `lateness` after it, after `skipped` missed periods.
  // step_cost_ns: filled in by real-time executors that measure the wall-clock cost; -1 otherwise.
  void run_cycle(hal::timestamp_ns deadline, hal::duration_ns lateness, std::uint64_t skipped) noexcept;
  void record_step_cost(hal::duration_ns cost) noexcept { stats_.step_duration.record(cost); }

  const LoopConfig& config() const { return cfg_; }
  const LoopStats& stats() const { return stats_; }
  hal::duration_ns period_ns() const { return period_ns_; }
  // Advances once per cycle; the supervisor feeds the watchdog only while every heartbeat moves.
  std::uint64_t heartbeat() const noexcept { return heartbeat_.load(std::memory_order_relaxed); }
  // Largest lateness since the previous call, for a live display from another thread.
  hal::duration_ns take_recent_max_lateness() noexcept { return recent_max_late_.exchange(0, std::memory_order_relaxed); }

 private:
  LoopBody& body_;
  LoopConfig cfg_;
  hal::duration_ns period_ns_;
  LoopStats stats_;
  std::atomic<std::uint64_t> heartbeat_{0};
  std::atomic<hal::duration_ns> recent_max_late_{0};
};

}  // namespace robot::runtime
