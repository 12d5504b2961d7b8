// No allocation per frame in the Aravis driver's steady state: poll() (pop, status, convert into
// the pool, push back, statistics) and read() on the test's thread, counted by the allocation hooks
// after warm-up. Aravis's own stream thread is not counted (it is not the driver's code).
#include <gtest/gtest.h>

#include "app/runtime/alloc_counter.hpp"
#include "drivers/aravis/aravis_camera.hpp"
#include "drivers/aravis/test/fake_gv_camera.hpp"
#include "tests/support/allocation_counting.hpp"

using namespace robot;
using drivers::aravis::AravisCamera;

TEST(AravisAllocations, SteadyStatePollAndReadAllocateNothing) {
  ROBOT_CHECK_ALLOCATION_COUNTING(runtime::allocation_counting_active(), runtime::malloc_counting_active());
  // scripts/dev setup installs aravis-tools: a missing fake camera is a broken set-up, not a skip.
  ASSERT_FALSE(test::find_fake_gv_camera().empty()) << "needs arv-fake-gv-camera-0.8 (aravis-tools, ./scripts/dev setup)";
  test::FakeGvCamera fake(test::make_temp_dir("arvalloc") + "/fake.log");
  ASSERT_TRUE(fake.start());
  drivers::aravis::AravisParams p;
  p.camera = "127.0.0.1";
  p.width = 320;
  p.height = 240;
  p.frame_rate_hz = 100;
  p.own_thread = false;
  AravisCamera cam(p);
  ASSERT_EQ(cam.configure(), hal::Status::Ok);
  ASSERT_EQ(cam.activate(), hal::Status::Ok);
  hal::ImagePool::Lease lease;
  int frames = 0, counted_frames = 0;
  std::uint64_t allocs = 0;
  for (int i = 0; i < 3000 && counted_frames < 300; ++i) {
    const bool counting = frames >= 50 && cam.machine_state() == AravisCamera::State::Streaming;
    const std::uint64_t before = runtime::thread_allocations();
    cam.poll();
    int got = 0;
    while (cam.read(lease) == hal::Status::Ok) {
      ++got;
      lease.release();
    }
    if (counting) {
      allocs += runtime::thread_allocations() - before;
      counted_frames += got;
    }
    frames += got;
  }
  std::printf("aravis steady state: %d frames counted, %llu allocations on the polling thread\n", counted_frames,
              static_cast<unsigned long long>(allocs));
  EXPECT_GE(counted_frames, 300) << cam.last_error();
  EXPECT_EQ(allocs, 0u);
  cam.deactivate();
}
