#include "app/runtime/alloc_counter.hpp"

#include "app/runtime/alloc_counter_state.hpp"

namespace robot::runtime {

std::uint64_t thread_allocations() noexcept { return detail::t_allocations; }
std::uint64_t process_allocations() noexcept { return detail::g_allocations.load(std::memory_order_relaxed); }
bool allocation_counting_active() noexcept { return detail::g_hooks_linked.load(std::memory_order_relaxed); }
bool malloc_counting_active() noexcept { return detail::g_malloc_hooked.load(std::memory_order_relaxed); }

}  // namespace robot::runtime
