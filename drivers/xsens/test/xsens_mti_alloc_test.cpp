// No allocation in the MTi driver's steady state (poll + read while streaming), counted by the
// allocation hooks. The twin allocates freely: only the driver's calls are counted.
#include <gtest/gtest.h>

#include "app/runtime/alloc_counter.hpp"
#include "drivers/xsens/xsens_mti.hpp"
#include "hal_sim/twins/mti_twin.hpp"
#include "tests/support/allocation_counting.hpp"
#include "tests/support/run_process.hpp"

using namespace robot;

TEST(XsensMtiAllocations, SteadyStatePollAndReadAllocateNothing) {
  ROBOT_CHECK_ALLOCATION_COUNTING(runtime::allocation_counting_active(), runtime::malloc_counting_active());
  hal::SimClock clock(1'000'000'000);
  const std::string link = test::make_temp_dir("mtialloc") + "/ttyMTI";
  sim::MtiTwin twin(link);
  drivers::xsens::MtiParams p;
  p.port = link;
  drivers::xsens::XsensMti mti(p, clock);
  ASSERT_EQ(mti.configure(), hal::Status::Ok);
  ASSERT_EQ(mti.activate(), hal::Status::Ok);
  hal::ImuSample truth, s;
  std::uint64_t driver_allocs = 0, samples = 0;
  for (int i = 0; i < 3000; ++i) {
    clock.advance_to(clock.now() + hal::kNsPerMs);
    twin.step(clock.now(), truth);
    const std::uint64_t before = runtime::thread_allocations();
    mti.poll();
    while (mti.read(s) == hal::Status::Ok) ++samples;
    if (i >= 1000) driver_allocs += runtime::thread_allocations() - before;  // after a second of warm-up
  }
  EXPECT_EQ(mti.machine_state(), drivers::xsens::XsensMti::State::Measuring);
  EXPECT_GT(samples, 250u);
  EXPECT_EQ(driver_allocs, 0u);
}
