#include <gtest/gtest.h>

#include <vector>

#include "app/bridge/message_ring.hpp"
#include "app/runtime/alloc_counter.hpp"
#include "tests/support/allocation_counting.hpp"

namespace robot::bridge {
namespace {

// The recorder thread pushes every live message: the ring must not turn that into allocations.
TEST(MessageRing, PushAndPopDoNotAllocate) {
  MessageRing ring(1 << 16);
  ROBOT_CHECK_ALLOCATION_COUNTING(runtime::allocation_counting_active(), runtime::malloc_counting_active());
  const std::vector<std::uint8_t> p(500, 4);
  const std::uint64_t before = runtime::thread_allocations();
  for (int i = 0; i < 10000; ++i) {
    ring.try_push(1, static_cast<std::uint32_t>(i), 0, p.data(), p.size());
    RingMessage m;
    if (i % 3 && ring.peek(m)) ring.pop();
  }
  EXPECT_EQ(runtime::thread_allocations() - before, 0u);
}

}  // namespace
}  // namespace robot::bridge
