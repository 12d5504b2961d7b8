#include "hal_sim/world/person_waits.hpp"

#include <algorithm>

namespace robot::sim {

PersonWaits::PersonWaits(std::size_t people) : people_(people), logs_(std::make_unique<Log[]>(people)) {}

double PersonWaits::waited_s(std::size_t i, double t_s) const noexcept {
  if (i >= people_) return 0;
  const Log& log = logs_[i];
  const std::size_t n = log.n.load(std::memory_order_acquire);
  double sum = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double from = log.waits[k].from_s.load(std::memory_order_relaxed);
    if (from >= t_s) break;  // in time order
    sum += std::min(t_s, log.waits[k].to_s.load(std::memory_order_acquire)) - from;
  }
  return sum;
}

bool PersonWaits::waiting(std::size_t i, double t_s) const noexcept {
  if (i >= people_) return false;
  const Log& log = logs_[i];
  const std::size_t n = log.n.load(std::memory_order_acquire);
  for (std::size_t k = n; k-- > 0;) {
    const double from = log.waits[k].from_s.load(std::memory_order_relaxed);
    if (from <= t_s) return t_s < log.waits[k].to_s.load(std::memory_order_acquire);
  }
  return false;
}

bool PersonWaits::begin(std::size_t i, double t_s) noexcept {
  if (i >= people_) return false;
  Log& log = logs_[i];
  const std::size_t n = log.n.load(std::memory_order_relaxed);
  if (n == kCapacity) {
    refused_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  log.waits[n].from_s.store(t_s, std::memory_order_relaxed);
  log.waits[n].to_s.store(kOpen, std::memory_order_relaxed);
  log.n.store(n + 1, std::memory_order_release);  // publishes the interval to readers
  return true;
}

void PersonWaits::end(std::size_t i, double t_s) noexcept {
  if (i >= people_) return;
  Log& log = logs_[i];
  const std::size_t n = log.n.load(std::memory_order_relaxed);
  if (n > 0) log.waits[n - 1].to_s.store(t_s, std::memory_order_release);
}

std::size_t PersonWaits::count(std::size_t i) const noexcept {
  return i < people_ ? logs_[i].n.load(std::memory_order_acquire) : 0;
}

}  // namespace robot::sim
