#pragma once
// Named failure/event counters that every driver exposes and the status report prints.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>

namespace robot::hal {

struct NamedCounter {
  const char* name = "";
  std::atomic<std::uint64_t> value{0};

  void increment(std::uint64_t n = 1) noexcept { value.fetch_add(n, std::memory_order_relaxed); }
  std::uint64_t get() const noexcept { return value.load(std::memory_order_relaxed); }
};

// A fixed set of counters, indexed by an enum of the owner's choosing.
template <std::size_t N>
class CounterSet {
 public:
  // By value: GCC 12 for aarch64 warns (-Wuninitialized, an error here) that a braced list bound to
  // a const reference is read uninitialized once the constructor is inlined; a copy it does not.
  explicit CounterSet(std::array<const char*, N> names) {
    for (std::size_t i = 0; i < N; ++i) counters_[i].name = names[i];
  }
  template <typename E>
  void increment(E which, std::uint64_t n = 1) noexcept {
    counters_[static_cast<std::size_t>(which)].increment(n);
  }
  template <typename E>
  std::uint64_t get(E which) const noexcept {
    return counters_[static_cast<std::size_t>(which)].get();
  }
  std::span<const NamedCounter> all() const noexcept { return {counters_.data(), N}; }

 private:
  std::array<NamedCounter, N> counters_{};
};

}  // namespace robot::hal
