#pragma once
// Shared between the counter queries and the hooks; not for other users.
#include <atomic>
#include <cstdint>

namespace robot::runtime::detail {

extern thread_local std::uint64_t t_allocations __attribute__((tls_model("initial-exec")));
extern std::atomic<std::uint64_t> g_allocations;
extern std::atomic<bool> g_hooks_linked;
extern std::atomic<bool> g_malloc_hooked;

inline void count_allocation() noexcept {
  ++t_allocations;
  g_allocations.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace robot::runtime::detail
