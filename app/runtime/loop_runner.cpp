#include "app/runtime/loop_runner.hpp"

#include "app/runtime/alloc_counter.hpp"

namespace robot::runtime {

double LoopStats::measured_rate_hz(double nominal_hz) const {
  if (cycles < 2 || last_cycle_ns <= first_cycle_ns) return cycles ? nominal_hz : 0.0;
  return static_cast<double>(cycles - 1) / hal::to_seconds(last_cycle_ns - first_cycle_ns);
}

LoopRunner::LoopRunner(LoopBody& body, const LoopConfig& cfg)
    : body_(body), cfg_(cfg), period_ns_(hal::period_from_rate_hz(cfg.rate_hz)) {}

void LoopRunner::run_cycle(hal::timestamp_ns deadline, hal::duration_ns lateness, std::uint64_t skipped) noexcept {
  const std::uint64_t before = thread_allocations();
  body_.step(deadline);
  const std::uint64_t made = thread_allocations() - before;
  if (stats_.cycles == 0) stats_.first_cycle_ns = deadline;
  stats_.last_cycle_ns = deadline;
  if (stats_.cycles < cfg_.warmup_cycles) {
    stats_.allocations_during_warmup += made;
  } else {
    stats_.allocations_after_warmup += made;
  }
  ++stats_.cycles;
  stats_.skipped_periods += skipped;
  stats_.lateness.record(lateness);
  if (lateness > recent_max_late_.load(std::memory_order_relaxed)) recent_max_late_.store(lateness, std::memory_order_relaxed);
  heartbeat_.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace robot::runtime
