#pragma once
// Allocation counting for the "no allocation in steady state" proof. The counting hooks
// (operator new/delete in every form, and malloc/calloc/realloc outside sanitizer builds) live in
// the robot::alloc_hooks object library; link it into a binary to turn counting on.
#include <cstdint>

namespace robot::runtime {

// Allocations made by the calling thread since it started.
std::uint64_t thread_allocations() noexcept;
// Allocations made by the whole process.
std::uint64_t process_allocations() noexcept;
// True when the hooks are linked in; otherwise the counts above are meaningless zeros.
bool allocation_counting_active() noexcept;
// True when malloc/calloc/realloc are counted too (not under ASan/TSan, which own malloc).
bool malloc_counting_active() noexcept;

}  // namespace robot::runtime
