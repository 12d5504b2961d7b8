// The IIDC driver's whole state machine against a fake of the libdc1394 seam: set-up (GUID, 1394B
// and ISO speed, Format7 ROI, DMA ring, transmission), streaming with stamps moved to the
// monotonic clock, a corrupt frame, a ring that fell behind (frames_behind drained to the newest),
// a failing set-up and a vanished camera (ISO resources released, the camera found again by GUID),
// a silent camera; and the Bumblebee2 path: a Raw16 stream de-interleaved and rectified into a
// stereo frame equal to the ideal rendering of the scene.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/dc1394/bumblebee2_camera.hpp"
#include "drivers/dc1394/dc1394_camera.hpp"
#include "drivers/dc1394/test/fake_dc1394_bus.hpp"
#include "drivers/dc1394/test/rendered_pair.hpp"

using namespace robot;
using drivers::dc1394::Dc1394Camera;
using drivers::dc1394::Dc1394Stream;
using C = Dc1394Stream::Counter;
using test::FakeDc1394Bus;

namespace {

constexpr std::uint64_t kGuid = 0x00b09d0100a1b2c3ULL;

drivers::dc1394::Dc1394Params mono_params() {
  drivers::dc1394::Dc1394Params p;
  p.guid = kGuid;
  p.video.format7 = true;
  p.video.format7_mode = 1;
  p.video.left = 32;
  p.video.top = 16;
  p.video.width = 64;
  p.video.height = 48;
  p.video.frame_rate_hz = 50;
  p.video.iso_speed_mbps = 800;
  p.dma_buffers = 6;
  p.exposure_us = 2000;
  p.own_thread = false;
  return p;
}

std::uint8_t pattern(int frame, int x, int y) { return static_cast<std::uint8_t>(frame * 7 + x + 3 * y); }

struct Rig {
  explicit Rig(drivers::dc1394::Dc1394Params p = mono_params()) : params(p), cam(params, bus, clock) {}
  // 20 ms of time; the camera captures a frame (captured 5 ms ago) unless told not to; one poll.
  void step(bool frame = true, bool corrupt = false) {
    clock.advance_to(clock.now() + 20 * hal::kNsPerMs);
    if (frame) produce(corrupt);
    cam.poll();
  }
  void produce(bool corrupt = false) {
    const int n = produced++;
    last_capture_ns = clock.now() - 5 * hal::kNsPerMs;
    bus.produce(last_capture_ns, [n](int x, int y) { return pattern(n, x, y); }, corrupt);
  }
  hal::SimClock clock{1'000'000'000};
  FakeDc1394Bus bus{clock, {0x1111, kGuid}};
  drivers::dc1394::Dc1394Params params;
  Dc1394Camera cam;
  int produced = 0;
  std::int64_t last_capture_ns = 0;
};

}  // namespace

TEST(Dc1394Stream, SetsUpTheCameraAndStreamsStampedFrames) {
  Rig r;
  ASSERT_EQ(r.cam.configure(), hal::Status::Ok);
  ASSERT_EQ(r.cam.activate(), hal::Status::Ok);
  r.cam.poll();  // connects
  ASSERT_EQ(r.cam.stream().state(), Dc1394Stream::State::Streaming) << r.cam.stream().last_error();
  EXPECT_EQ(r.cam.stream().guid(), kGuid);  // not the first camera on the bus: the one asked for
  EXPECT_EQ(r.bus.speed_mbps, 800);
  EXPECT_TRUE(r.bus.b_mode);
  EXPECT_TRUE(r.bus.setup.format7);
  EXPECT_EQ(r.bus.setup.format7_mode, 1);
  EXPECT_EQ(r.bus.setup.left, 32);
  EXPECT_EQ(r.bus.setup.width, 64);
  EXPECT_EQ(r.bus.dma_buffers, 6);
  EXPECT_TRUE(r.bus.transmitting);
  std::int64_t last = 0;
  for (int i = 0; i < 20; ++i) {
    r.step();
    hal::ImagePool::Lease lease;
    ASSERT_EQ(r.cam.read(lease), hal::Status::Ok) << i;
    const hal::ImageFrame& f = lease.meta();
    EXPECT_EQ(f.sequence, static_cast<std::uint32_t>(i));
    EXPECT_EQ(f.image.width, 64);
    EXPECT_EQ(f.image.row<std::uint8_t>(10)[20], pattern(i, 20, 10));
    // The wall-clock stamp (microseconds) back on the monotonic clock, less a frame period (20 ms
    // at 50 Hz) and half the exposure.
    const std::int64_t expected = r.last_capture_ns - 20 * hal::kNsPerMs - 1 * hal::kNsPerMs;
    EXPECT_NEAR(static_cast<double>(f.timestamp_ns), static_cast<double>(expected), 1000.0);
    EXPECT_GT(f.timestamp_ns, last);
    last = f.timestamp_ns;
  }
  EXPECT_EQ(r.cam.stream().counter(C::Frames), 20u);
  EXPECT_EQ(r.bus.queued_buffers(), 6);  // every buffer went back to the ring
  r.cam.deactivate();
  EXPECT_FALSE(r.bus.transmitting);
  EXPECT_FALSE(r.bus.iso_allocated);
}

TEST(Dc1394Stream, CorruptFrameIsCountedAndNotDelivered) {
  Rig r;
  ASSERT_EQ(r.cam.configure(), hal::Status::Ok);
  ASSERT_EQ(r.cam.activate(), hal::Status::Ok);
  r.cam.poll();
  r.step();
  r.step(true, /*corrupt=*/true);
  r.step();
  EXPECT_EQ(r.cam.stream().counter(C::Corrupt), 1u);
  EXPECT_EQ(r.cam.stream().counter(C::Frames), 2u);
  std::vector<std::uint32_t> seqs;
  hal::ImagePool::Lease lease;
  while (r.cam.read(lease) == hal::Status::Ok) {
    seqs.push_back(lease.meta().sequence);
    lease.release();
  }
  EXPECT_EQ(seqs, (std::vector<std::uint32_t>{0, 2}));  // the corrupt one leaves a gap
  EXPECT_EQ(r.bus.queued_buffers(), 6);
}

TEST(Dc1394Stream, RingThatFellBehindIsDrainedToTheNewestFrame) {
  Rig r;
  ASSERT_EQ(r.cam.configure(), hal::Status::Ok);
  ASSERT_EQ(r.cam.activate(), hal::Status::Ok);
  r.cam.poll();
  r.step();
  r.produce();
  r.produce();
  r.produce();  // three frames waiting: the consumer is late
  r.clock.advance_to(r.clock.now() + hal::kNsPerMs);
  r.cam.poll();
  EXPECT_EQ(r.cam.stream().counter(C::Drained), 2u);
  EXPECT_EQ(r.bus.ready_buffers(), 0);
  EXPECT_EQ(r.bus.queued_buffers(), 6);
  hal::ImagePool::Lease lease;
  ASSERT_EQ(r.cam.read(lease), hal::Status::Ok);
  lease.release();
  ASSERT_EQ(r.cam.read(lease), hal::Status::Ok);
  EXPECT_EQ(lease.meta().sequence, 3u);  // the newest, after a gap of the two drained
  EXPECT_EQ(lease.meta().image.row<std::uint8_t>(0)[0], pattern(3, 0, 0));
}

TEST(Dc1394Stream, MissingGuidAndUnreadableSetUpAreCounted) {
  drivers::dc1394::Dc1394Params p = mono_params();
  p.guid = 0x2222;
  Rig r(p);
  ASSERT_EQ(r.cam.configure(), hal::Status::Ok);
  ASSERT_EQ(r.cam.activate(), hal::Status::Ok);
  r.cam.poll();
  EXPECT_EQ(r.cam.stream().state(), Dc1394Stream::State::Disconnected);
  EXPECT_EQ(r.cam.stream().counter(C::NotFound), 1u);
  EXPECT_NE(r.cam.stream().last_error().find("GUID"), std::string::npos);
  hal::ImagePool::Lease lease;
  EXPECT_EQ(r.cam.read(lease), hal::Status::NoData);
}

TEST(Dc1394Stream, FailedSetUpReleasesTheIsoChannelSoTheNextAttemptWorks) {
  Rig r;
  ASSERT_EQ(r.cam.configure(), hal::Status::Ok);
  ASSERT_EQ(r.cam.activate(), hal::Status::Ok);
  r.bus.fail_next(FakeDc1394Bus::Fail::TransmissionOn);
  r.cam.poll();
  EXPECT_EQ(r.cam.stream().counter(C::ConnectFailures), 1u);
  EXPECT_EQ(r.cam.stream().counter(C::IsoReleases), 1u);
  EXPECT_FALSE(r.bus.iso_allocated);
  r.clock.advance_to(r.clock.now() + 600 * hal::kNsPerMs);  // reconnect_interval_s 0.5
  r.cam.poll();
  EXPECT_EQ(r.cam.stream().state(), Dc1394Stream::State::Streaming) << r.cam.stream().last_error();
  EXPECT_EQ(r.bus.setup_refusals, 0);
}

TEST(Dc1394Stream, VanishedCameraIsReleasedAndFoundAgainByGuid) {
  Rig r;
  ASSERT_EQ(r.cam.configure(), hal::Status::Ok);
  ASSERT_EQ(r.cam.activate(), hal::Status::Ok);
  r.cam.poll();
  for (int i = 0; i < 5; ++i) r.step();
  r.bus.unplug();
  r.step(false);
  EXPECT_EQ(r.cam.stream().state(), Dc1394Stream::State::Disconnected);
  EXPECT_EQ(r.cam.stream().counter(C::WaitErrors), 1u);
  EXPECT_EQ(r.cam.stream().counter(C::Disconnects), 1u);
  EXPECT_EQ(r.cam.stream().counter(C::IsoReleases), 1u);
  EXPECT_FALSE(r.bus.iso_allocated);  // capture_stop on a vanished camera could not free it
  for (int i = 0; i < 40; ++i) r.step(false);  // 0.8 s unplugged: attempts find nothing
  EXPECT_GE(r.cam.stream().counter(C::NotFound), 1u);
  r.bus.plug();
  for (int i = 0; i < 30 && r.cam.stream().state() != Dc1394Stream::State::Streaming; ++i) r.step(false);
  ASSERT_EQ(r.cam.stream().state(), Dc1394Stream::State::Streaming) << r.cam.stream().last_error();
  EXPECT_EQ(r.bus.setup_refusals, 0);
  hal::ImagePool::Lease lease;
  while (r.cam.read(lease) == hal::Status::Ok) lease.release();
  for (int i = 0; i < 5; ++i) r.step();
  int n = 0;
  while (r.cam.read(lease) == hal::Status::Ok) {
    ++n;
    lease.release();
  }
  EXPECT_GE(n, 4);  // the pool holds 4
  EXPECT_EQ(r.cam.stream().counter(C::Connects), 2u);
}

TEST(Dc1394Stream, SilentCameraIsTornDownAndReconnected) {
  Rig r;
  ASSERT_EQ(r.cam.configure(), hal::Status::Ok);
  ASSERT_EQ(r.cam.activate(), hal::Status::Ok);
  r.cam.poll();
  r.step();
  for (int i = 0; i < 90; ++i) r.step(false);  // 1.8 s without a frame: lost after 1.0 s, retried 0.5 s later
  EXPECT_EQ(r.cam.stream().counter(C::Stalls), 1u);
  EXPECT_GE(r.cam.stream().counter(C::Connects), 2u);
  EXPECT_FALSE(r.bus.iso_allocated && r.cam.stream().state() == Dc1394Stream::State::Disconnected);
}

TEST(Bumblebee2, Raw16StreamBecomesTheRectifiedPairInTheRightOrder) {
  const test::PairCalibration pc = test::bumblebee_like_pair();
  drivers::dc1394::Bumblebee2Params p;
  p.camera.guid = kGuid;
  p.camera.video.format7 = true;
  p.camera.video.format7_mode = 3;
  p.camera.video.coding = drivers::dc1394::ColorCoding::Raw16;
  p.camera.video.width = pc.raw_width;
  p.camera.video.height = pc.raw_height;
  p.camera.own_thread = false;
  p.left = pc.left;
  p.right = pc.right;
  p.rectified = pc.rect;
  hal::SimClock clock{1'000'000'000};
  FakeDc1394Bus bus{clock, {kGuid}};
  drivers::dc1394::Bumblebee2Camera cam(p, bus, clock);
  ASSERT_EQ(cam.configure(), hal::Status::Ok);
  ASSERT_EQ(cam.activate(), hal::Status::Ok);
  cam.poll();
  ASSERT_EQ(cam.stream().state(), Dc1394Stream::State::Streaming);
  // The scene seen by each raw camera, the right one's pixel in the first byte of each word.
  const auto raw_left = test::render_raw(pc.left, pc.raw_width, pc.raw_height);
  const auto raw_right = test::render_raw(pc.right, pc.raw_width, pc.raw_height);
  clock.advance_to(clock.now() + 30 * hal::kNsPerMs);
  bus.produce(clock.now(), [&](int x, int y) {
    const std::size_t i = static_cast<std::size_t>(y * pc.raw_width + x / 2);
    return (x % 2 == 0) ? raw_right[i] : raw_left[i];
  });
  cam.poll();
  hal::StereoPool::Lease lease;
  ASSERT_EQ(cam.read(lease), hal::Status::Ok);
  const hal::StereoFrame& f = lease.meta();
  ASSERT_EQ(f.left.width, pc.rect.width);
  ASSERT_EQ(f.right.height, pc.rect.height);
  const auto ideal = test::render_ideal(pc.rect);
  auto error = [&](const hal::ImageView& img) {
    double sum = 0;
    int n = 0;
    for (int v = 2; v < img.height - 2; ++v)
      for (int u = 2; u < img.width - 2; ++u) {
        const int a = img.row<std::uint8_t>(v)[u];
        if (a == 0) continue;
        sum += std::abs(a - ideal[static_cast<std::size_t>(v * img.width + u)]);
        ++n;
      }
    return n ? sum / n : 1e9;
  };
  const double el = error(f.left), er = error(f.right);
  std::printf("bumblebee2: mean |rectified - ideal| left %.2f, right %.2f grey levels\n", el, er);
  EXPECT_LT(el, 2.5);
  EXPECT_LT(er, 2.5);
  // Each image is its own camera's: the left map applied to the right camera's pixels (a swapped
  // pair) would not reproduce the scene.
  drivers::dc1394::RectificationMap swapped;
  ASSERT_TRUE(swapped.build(pc.left, pc.raw_width, pc.raw_height, pc.rect));
  std::vector<std::uint8_t> wrong(ideal.size());
  swapped.apply(raw_right.data(), pc.raw_width, wrong.data(), pc.rect.width);
  const hal::ImageView wrong_view{wrong.data(), pc.rect.width, pc.rect.height, pc.rect.width, hal::PixelFormat::Mono8};
  EXPECT_GT(error(wrong_view), 5.0);
}
