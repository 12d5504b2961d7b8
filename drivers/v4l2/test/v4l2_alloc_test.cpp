// No allocation per frame in the V4L2 driver's steady state (poll: poll, DQBUF, convert, QBUF;
// and read), counted by the allocation hooks. The emulation's own work (produce) is not counted.
#include <gtest/gtest.h>

#include "app/runtime/alloc_counter.hpp"
#include "drivers/v4l2/v4l2_camera.hpp"
#include "hal_sim/twins/v4l2_emulation.hpp"
#include "tests/support/allocation_counting.hpp"

using namespace robot;

TEST(V4l2Allocations, SteadyStatePollAndReadAllocateNothing) {
  ROBOT_CHECK_ALLOCATION_COUNTING(runtime::allocation_counting_active(), runtime::malloc_counting_active());
  sim::V4l2Emulation emu;
  hal::SimClock clock(1'000'000'000);
  drivers::v4l2::V4l2Params p;
  drivers::v4l2::V4l2Camera cam(p, emu, clock);
  ASSERT_EQ(cam.configure(), hal::Status::Ok);
  ASSERT_EQ(cam.activate(), hal::Status::Ok);
  hal::ImagePool::Lease lease;
  std::uint64_t allocs = 0, frames = 0;
  for (int i = 0; i < 600; ++i) {
    clock.advance_to(clock.now() + 10 * hal::kNsPerMs);
    emu.produce(clock.now());
    if (i == 300) emu.error_on_next_frame();  // the error path is steady state too
    const std::uint64_t before = runtime::thread_allocations();
    cam.poll();
    while (cam.read(lease) == hal::Status::Ok) {
      if (i >= 100) ++frames;
      lease.release();
    }
    if (i >= 100) allocs += runtime::thread_allocations() - before;
  }
  std::printf("v4l2 steady state: %llu frames, %llu allocations\n", static_cast<unsigned long long>(frames),
              static_cast<unsigned long long>(allocs));
  EXPECT_GE(frames, 490u);
  EXPECT_EQ(allocs, 0u);
}
