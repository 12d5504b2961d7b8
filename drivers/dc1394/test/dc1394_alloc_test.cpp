// No allocation per frame in the IIDC driver's steady state (poll: wait, dequeue, corrupt check,
// copy or de-interleave + rectify, enqueue; and read), mono and Bumblebee2, counted by the
// allocation hooks. The fake bus allocates nothing while streaming.
#include <gtest/gtest.h>

#include "app/runtime/alloc_counter.hpp"
#include "drivers/dc1394/bumblebee2_camera.hpp"
#include "drivers/dc1394/dc1394_camera.hpp"
#include "drivers/dc1394/test/fake_dc1394_bus.hpp"
#include "tests/support/allocation_counting.hpp"

using namespace robot;

namespace {

template <typename Camera, typename Lease>
void run(Camera& cam, test::FakeDc1394Bus& bus, hal::SimClock& clock, std::uint64_t& frames, std::uint64_t& allocs) {
  ASSERT_EQ(cam.configure(), hal::Status::Ok);
  ASSERT_EQ(cam.activate(), hal::Status::Ok);
  Lease lease;
  for (int i = 0; i < 400; ++i) {
    clock.advance_to(clock.now() + 20 * hal::kNsPerMs);
    bus.produce(clock.now(), [i](int x, int y) { return static_cast<std::uint8_t>(i + x + y); }, i == 250);
    if (i == 300) bus.produce(clock.now(), [](int, int) { return std::uint8_t{9}; });  // a frame behind: drained
    const std::uint64_t before = runtime::thread_allocations();
    cam.poll();
    while (cam.read(lease) == hal::Status::Ok) {
      if (i >= 100) ++frames;
      lease.release();
    }
    if (i >= 100) allocs += runtime::thread_allocations() - before;
  }
  cam.deactivate();
}

}  // namespace

TEST(Dc1394Allocations, SteadyStateAllocatesNothing) {
  ROBOT_CHECK_ALLOCATION_COUNTING(runtime::allocation_counting_active(), runtime::malloc_counting_active());
  hal::SimClock clock(1'000'000'000);
  {
    test::FakeDc1394Bus bus(clock);
    drivers::dc1394::Dc1394Params p;
    p.video.width = 160;
    p.video.height = 120;
    p.own_thread = false;
    drivers::dc1394::Dc1394Camera cam(p, bus, clock);
    std::uint64_t frames = 0, allocs = 0;
    run<drivers::dc1394::Dc1394Camera, hal::ImagePool::Lease>(cam, bus, clock, frames, allocs);
    std::printf("dc1394 mono steady state: %llu frames, %llu allocations\n", static_cast<unsigned long long>(frames),
                static_cast<unsigned long long>(allocs));
    EXPECT_GE(frames, 295u);
    EXPECT_EQ(allocs, 0u);
    EXPECT_EQ(cam.stream().counter(drivers::dc1394::Dc1394Stream::Counter::Corrupt), 1u);
    EXPECT_EQ(cam.stream().counter(drivers::dc1394::Dc1394Stream::Counter::Drained), 1u);
  }
  {
    test::FakeDc1394Bus bus(clock);
    drivers::dc1394::Bumblebee2Params p;
    p.camera.video.format7 = true;
    p.camera.video.coding = drivers::dc1394::ColorCoding::Raw16;
    p.camera.video.width = 160;
    p.camera.video.height = 120;
    p.camera.own_thread = false;
    p.left = {150, 150, 80, 60, {-0.2, 0.05, 0, 0, 0}, {1, 0, 0, 0, 1, 0, 0, 0, 1}};
    p.right = p.left;
    p.rectified = {150, 110, 140, 140, 75, 55};
    drivers::dc1394::Bumblebee2Camera cam(p, bus, clock);
    std::uint64_t frames = 0, allocs = 0;
    run<drivers::dc1394::Bumblebee2Camera, hal::StereoPool::Lease>(cam, bus, clock, frames, allocs);
    std::printf("bumblebee2 steady state: %llu frames, %llu allocations\n", static_cast<unsigned long long>(frames),
                static_cast<unsigned long long>(allocs));
    EXPECT_GE(frames, 295u);
    EXPECT_EQ(allocs, 0u);
  }
}
