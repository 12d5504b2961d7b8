#include "app/runtime/alloc_counter_state.hpp"

namespace robot::runtime::detail {

thread_local std::uint64_t t_allocations __attribute__((tls_model("initial-exec"))) = 0;
std::atomic<std::uint64_t> g_allocations{0};
std::atomic<bool> g_hooks_linked{false};
std::atomic<bool> g_malloc_hooked{false};

}  // namespace robot::runtime::detail
