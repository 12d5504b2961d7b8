// The Aravis driver against Aravis's own fake GigE Vision camera on loopback: >= 200 frames into
// the pool (size, sequence, monotonic stamps), then the camera is killed mid-stream and restarted,
// and the same driver instance must reconnect and stream again. Prints frames/s, failed and
// underrun counts and the reconnection time.
#include <gtest/gtest.h>
#include <time.h>

#include <cstdio>
#include <thread>

#include "drivers/aravis/aravis_camera.hpp"
#include "drivers/aravis/test/fake_gv_camera.hpp"

using namespace robot;
using drivers::aravis::AravisCamera;
using C = AravisCamera::Counter;

namespace {

std::int64_t mono_now() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

struct Streamed {
  int frames = 0;
  std::uint64_t skipped_sequence = 0;  // sequence numbers never delivered
  double first_ns = 0, last_ns = 0;
};

// Reads until n frames arrived or timeout_s passed; checks every frame as it comes.
Streamed read_frames(AravisCamera& cam, int n, double timeout_s, std::int64_t& last_stamp, std::int64_t& last_seq) {
  Streamed s;
  const std::int64_t end = mono_now() + static_cast<std::int64_t>(timeout_s * 1e9);
  hal::ImagePool::Lease lease;
  while (s.frames < n && mono_now() < end) {
    if (cam.read(lease) != hal::Status::Ok) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    const hal::ImageFrame& f = lease.meta();
    EXPECT_EQ(f.image.width, 320);
    EXPECT_EQ(f.image.height, 240);
    EXPECT_EQ(f.image.stride_bytes, 320);
    EXPECT_EQ(f.image.format, hal::PixelFormat::Mono8);
    EXPECT_EQ(f.image.data, lease.bytes());
    EXPECT_EQ(lease.size_bytes(), 320u * 240u);
    EXPECT_EQ(f.device_id, 61);
    EXPECT_GT(f.timestamp_ns, last_stamp) << "frame " << f.sequence;
    // A stamp on the robot's monotonic clock, taken just before the driver saw the frame.
    const std::int64_t now = mono_now();
    EXPECT_LE(f.timestamp_ns, now);
    EXPECT_GT(f.timestamp_ns, now - 500'000'000) << "stamp not converted to the monotonic clock?";
    if (last_seq >= 0) {
      EXPECT_GT(static_cast<std::int64_t>(f.sequence), last_seq);
      if (f.sequence > last_seq + 1) s.skipped_sequence += f.sequence - last_seq - 1;
    }
    last_seq = f.sequence;
    last_stamp = f.timestamp_ns;
    if (s.frames == 0) s.first_ns = static_cast<double>(now);
    s.last_ns = static_cast<double>(now);
    ++s.frames;
    lease.release();
  }
  return s;
}

}  // namespace

TEST(AravisFakeCamera, StreamsThenReconnectsAfterTheCameraDiesAndReturns) {
  // scripts/dev setup installs aravis-tools: a missing fake camera is a broken set-up, not a skip.
  ASSERT_FALSE(test::find_fake_gv_camera().empty()) << "needs arv-fake-gv-camera-0.8 (aravis-tools, ./scripts/dev setup)";
  const std::string dir = test::make_temp_dir("arvfake");
  test::FakeGvCamera fake(dir + "/fake1.log");
  ASSERT_TRUE(fake.start());

  drivers::aravis::AravisParams p;
  p.camera = "127.0.0.1";
  p.width = 320;
  p.height = 240;
  p.frame_rate_hz = 100;
  p.device_id = 61;
  p.lost_after_s = 0.5;
  p.reconnect_interval_s = 0.25;
  AravisCamera cam(p);
  ASSERT_EQ(cam.configure(), hal::Status::Ok);
  ASSERT_EQ(cam.activate(), hal::Status::Ok);

  std::int64_t last_stamp = 0, last_seq = -1;
  const Streamed a = read_frames(cam, 250, 20, last_stamp, last_seq);
  ASSERT_GE(a.frames, 200) << "connect error: " << cam.last_error();
  const double fps = (a.frames - 1) / ((a.last_ns - a.first_ns) * 1e-9);
  const std::uint64_t failed_a = cam.counter(C::Failed), underruns_a = cam.counter(C::Underruns);
  // Every sequence number missing is a frame the driver saw fail, or never saw at all.
  EXPECT_LE(a.skipped_sequence, cam.counter(C::Failed) + cam.counter(C::FramesLost) + cam.pool().dropped());
  // Loose on purpose: the fake camera shares two loaded cores with the whole test suite.
  EXPECT_LE(a.skipped_sequence, static_cast<std::uint64_t>(a.frames / 10)) << "more than 10 % of the frames lost";
  EXPECT_GT(fps, 50.0);

  // Mid-stream: the camera vanishes.
  fake.kill_now();
  const std::int64_t killed = mono_now();
  while (cam.machine_state() == AravisCamera::State::Streaming && mono_now() - killed < 5'000'000'000)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const std::int64_t stop_waiting = mono_now();
  ASSERT_EQ(cam.machine_state(), AravisCamera::State::Disconnected)
      << "frames " << cam.counter(C::Frames) << " failed " << cam.counter(C::Failed) << " pop_timeouts "
      << cam.counter(C::PopTimeouts) << " connects " << cam.counter(C::Connects) << " disconnects "
      << cam.counter(C::Disconnects);
  const double detect_s = (stop_waiting - killed) * 1e-9;
  EXPECT_GE(cam.counter(C::Disconnects), 1u);
  // While it is away the driver keeps trying (an attempt on an absent camera takes Aravis a few
  // seconds) and read() keeps answering at once.
  hal::ImagePool::Lease lease;
  while (cam.read(lease) == hal::Status::Ok) lease.release();  // what was still in the pool
  const std::int64_t away = mono_now();
  while (cam.counter(C::ConnectFailures) == 0 && mono_now() - away < 8'000'000'000) {
    const std::int64_t t0 = mono_now();
    EXPECT_EQ(cam.read(lease), hal::Status::NoData);
    EXPECT_LT(mono_now() - t0, 5'000'000) << "read() blocked";
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_GE(cam.counter(C::ConnectFailures), 1u);

  test::FakeGvCamera again(dir + "/fake2.log");
  ASSERT_TRUE(again.start());
  const std::int64_t restarted = mono_now();
  const Streamed b1 = read_frames(cam, 1, 15, last_stamp, last_seq);
  ASSERT_EQ(b1.frames, 1) << "no frame after the camera came back; last error: " << cam.last_error();
  const double reconnect_s = (b1.first_ns - restarted) * 1e-9;
  const Streamed b = read_frames(cam, 200, 20, last_stamp, last_seq);
  EXPECT_GE(b.frames, 200);
  EXPECT_GE(cam.counter(C::Connects), 2u);
  EXPECT_EQ(cam.machine_state(), AravisCamera::State::Streaming);
  const double fps_b = (b.frames - 1) / ((b.last_ns - b.first_ns) * 1e-9);

  std::printf("aravis fake camera: %d frames at %.1f frames/s, failed %llu, underruns %llu before the kill; "
              "lost seen after %.2f s; first frame %.2f s after the restart; %d more frames at %.1f frames/s; "
              "totals: frames %llu failed %llu underruns %llu frames_lost %llu connects %llu "
              "connect_failures %llu disconnects %llu silent_timeouts %llu control_lost %llu\n",
              a.frames, fps, static_cast<unsigned long long>(failed_a), static_cast<unsigned long long>(underruns_a),
              detect_s, reconnect_s, b.frames, fps_b, static_cast<unsigned long long>(cam.counter(C::Frames)),
              static_cast<unsigned long long>(cam.counter(C::Failed)),
              static_cast<unsigned long long>(cam.counter(C::Underruns)),
              static_cast<unsigned long long>(cam.counter(C::FramesLost)),
              static_cast<unsigned long long>(cam.counter(C::Connects)),
              static_cast<unsigned long long>(cam.counter(C::ConnectFailures)),
              static_cast<unsigned long long>(cam.counter(C::Disconnects)),
              static_cast<unsigned long long>(cam.counter(C::SilentTimeouts)),
              static_cast<unsigned long long>(cam.counter(C::ControlLost)));
  EXPECT_EQ(cam.deactivate(), hal::Status::Ok);
}

// A camera that is not there: configure refuses (the region cannot be learned) and says why.
TEST(AravisFakeCamera, AbsentCameraWithoutARegionIsUnavailable) {
  drivers::aravis::AravisParams p;
  p.camera = "127.0.0.1";
  AravisCamera cam(p);
  EXPECT_EQ(cam.configure(), hal::Status::Unavailable);
  EXPECT_FALSE(cam.last_error().empty());
  EXPECT_EQ(cam.counter(C::ConnectFailures), 1u);
}
