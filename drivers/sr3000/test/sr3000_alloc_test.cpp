// No allocation per frame in the SR3000 driver's steady state: the acquiring thread (the driver's
// loop, the library's SR_Acquire and the conversion into the pool) and the reader's read().
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "app/runtime/alloc_counter.hpp"
#include "drivers/sr3000/test/fake_sr3000_rig.hpp"
#include "tests/support/allocation_counting.hpp"

using namespace robot;

TEST(Sr3000Allocations, SteadyStateAcquisitionAndReadAllocateNothing) {
  ROBOT_CHECK_ALLOCATION_COUNTING(runtime::allocation_counting_active(), runtime::malloc_counting_active());
  test::FakeSr3000Rig rig;
  rig.allocation_count = [] { return runtime::thread_allocations(); };  // on the acquiring thread
  std::string why;
  ASSERT_TRUE(rig.plug_in(why)) << why;
  drivers::sr3000::Sr3000Camera cam(rig.params(), rig.clock);
  ASSERT_EQ(cam.configure(), hal::Status::Ok) << cam.error();
  ASSERT_EQ(cam.activate(), hal::Status::Ok);
  std::uint64_t frames = 0, reader_allocs = 0;
  // Natively the loop ends at 120 frames well before the deadline; the deadline and the floors
  // are for a slow machine: under qemu-user (the cross build's tests) on a loaded 2-core machine the
  // fake camera rendered 23 frames in 10 s, and 40 captures leave 30 steady-state intervals.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (frames < 120 && std::chrono::steady_clock::now() < until) {
    const std::uint64_t before = runtime::thread_allocations();
    hal::TofPool::Lease lease;
    const bool got = cam.read(lease) == hal::Status::Ok;
    lease.release();
    if (frames >= 20) reader_allocs += runtime::thread_allocations() - before;
    if (got) ++frames;
    else std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  cam.deactivate();
  const std::size_t captures = std::min(rig.captures.load(), test::FakeSr3000Rig::kMaxCaptures);
  ASSERT_GE(captures, 40u);
  // Between two captures the acquiring thread converted and delivered a frame and acquired the next.
  const std::uint64_t acquisition_allocs = rig.capture_allocations[captures - 1] - rig.capture_allocations[10];
  std::printf("SR3000 steady state: %llu frames read; allocations over captures 10..%zu: acquiring thread %llu, reader %llu\n",
              static_cast<unsigned long long>(frames), captures - 1, static_cast<unsigned long long>(acquisition_allocs),
              static_cast<unsigned long long>(reader_allocs));
  EXPECT_GE(frames, 40u);
  EXPECT_EQ(acquisition_allocs, 0u);
  EXPECT_EQ(reader_allocs, 0u);
}
