#pragma once
// Allocation counting for the "no allocation in steady state" proof. The counting hooks
// (operator new/delete in every form, and outside sanitizer builds malloc, calloc, realloc,
// posix_memalign, aligned_alloc, memalign, valloc and pvalloc) live in the robot::alloc_hooks
// object library; link it into a binary to turn counting on. A test asserting zero allocations
// checks both flags below first (tests/support/allocation_counting.hpp).
#include <cstdint>

namespace robot::runtime {

// Allocations made by the calling thread since it started.
std::uint64_t thread_allocations() noexcept;
// Allocations made by the whole process.
std::uint64_t process_allocations() noexcept;
// True when the hooks are linked in; otherwise the counts above are meaningless zeros.
bool allocation_counting_active() noexcept;
// True when the C allocator (malloc and its aligned/page variants) is counted too; false under
// ASan/TSan, which own malloc.
bool malloc_counting_active() noexcept;

}  // namespace robot::runtime
