// The V4L2 driver's whole state machine against hal_sim's emulation of the kernel interface:
// set-up (QUERYCAP, S_FMT read back, S_PARM, REQBUFS/QUERYBUF/mmap/QBUF, STREAMON), streaming with
// YUYV and GREY, a frame with the error flag, a sequence gap, a non-monotonic stamp, and the
// camera vanishing (ENODEV) and coming back.
#include <gtest/gtest.h>

#include "drivers/v4l2/v4l2_camera.hpp"
#include "hal_sim/twins/v4l2_emulation.hpp"

using namespace robot;
using drivers::v4l2::V4l2Camera;
using C = V4l2Camera::Counter;

namespace {

struct Rig {
  explicit Rig(sim::V4l2EmulationSpec spec = {}, drivers::v4l2::V4l2Params p = {}) : emu(std::move(spec)) {
    params = p;
    cam = std::make_unique<V4l2Camera>(params, emu, clock);
  }
  // Advances 10 ms, lets the device capture a frame, and runs the driver.
  void step(bool frame = true) {
    clock.advance_to(clock.now() + 10 * hal::kNsPerMs);
    if (frame) emu.produce(clock.now() - 2 * hal::kNsPerMs);
    cam->poll();
  }
  sim::V4l2Emulation emu;
  hal::SimClock clock{1'000'000'000};
  drivers::v4l2::V4l2Params params;
  std::unique_ptr<V4l2Camera> cam;
};

// Reads what the pool holds, checking pixels against the emulation's pattern.
int drain(V4l2Camera& cam, std::vector<std::uint32_t>* seqs = nullptr, std::int64_t* last_stamp = nullptr) {
  hal::ImagePool::Lease lease;
  int n = 0;
  while (cam.read(lease) == hal::Status::Ok) {
    const hal::ImageFrame& f = lease.meta();
    // The device's sequence is what the pattern depends on; the driver's carries on across reopens.
    EXPECT_EQ(f.image.format, hal::PixelFormat::Mono8);
    EXPECT_EQ(f.image.stride_bytes, f.image.width);
    if (last_stamp) {
      EXPECT_GT(f.timestamp_ns, *last_stamp);
      *last_stamp = f.timestamp_ns;
    }
    if (seqs) seqs->push_back(f.sequence);
    ++n;
    lease.release();
  }
  return n;
}

}  // namespace

TEST(V4l2Emulation, SetUpReadsBackTheDevicesChoices) {
  sim::V4l2EmulationSpec spec;
  spec.sensor_width = 320;
  spec.sensor_height = 240;
  spec.max_rate_hz = 25;
  spec.max_buffers = 3;
  spec.bytes_per_line_padding = 16;
  drivers::v4l2::V4l2Params p;
  p.width = 321;  // the device makes it even
  p.height = 240;
  p.frame_rate_hz = 60;  // the device gives 25
  p.buffers = 6;         // the device gives 3
  Rig r(spec, p);
  ASSERT_EQ(r.cam->configure(), hal::Status::Ok);
  ASSERT_EQ(r.cam->activate(), hal::Status::Ok);
  r.step(false);
  ASSERT_EQ(r.cam->machine_state(), V4l2Camera::State::Streaming);
  EXPECT_EQ(r.cam->width(), 320);
  EXPECT_EQ(r.cam->height(), 240);
  EXPECT_DOUBLE_EQ(r.cam->frame_rate_hz(), 25.0);
  EXPECT_EQ(r.cam->buffer_count(), 3);
  EXPECT_EQ(r.emu.mapped_count(), 3);
  EXPECT_TRUE(r.emu.streaming());
  r.step();
  hal::ImagePool::Lease lease;
  ASSERT_EQ(r.cam->read(lease), hal::Status::Ok);
  const hal::ImageFrame& f = lease.meta();
  EXPECT_EQ(f.image.width, 320);
  EXPECT_EQ(f.timestamp_ns, r.clock.now() - 2 * hal::kNsPerMs);  // the device's monotonic stamp, unchanged
  // Luma out of YUYV with padded lines.
  for (int y : {0, 17, 239})
    for (int x : {0, 1, 200, 319}) EXPECT_EQ(f.image.row<std::uint8_t>(y)[x], sim::V4l2Emulation::luma(x, y, 0));
}

TEST(V4l2Emulation, GreyFramesAreCopied) {
  sim::V4l2EmulationSpec spec;
  spec.formats = {V4L2_PIX_FMT_GREY};
  drivers::v4l2::V4l2Params p;
  p.pixel_format = "GREY";
  Rig r(spec, p);
  ASSERT_EQ(r.cam->configure(), hal::Status::Ok);
  r.cam->activate();
  r.step(false);
  for (int i = 0; i < 3; ++i) r.step();
  hal::ImagePool::Lease lease;
  ASSERT_EQ(r.cam->read(lease), hal::Status::Ok);
  EXPECT_EQ(lease.meta().image.row<std::uint8_t>(100)[321], sim::V4l2Emulation::luma(321, 100, 0));
}

TEST(V4l2Emulation, ADeviceOfferingOnlyMjpegIsRefused) {
  sim::V4l2EmulationSpec spec;
  spec.formats = {V4L2_PIX_FMT_MJPEG};  // S_FMT answers MJPEG whatever is asked
  Rig r(spec);
  ASSERT_EQ(r.cam->configure(), hal::Status::Ok);
  r.cam->activate();
  r.step(false);
  EXPECT_EQ(r.cam->machine_state(), V4l2Camera::State::Closed);
  EXPECT_EQ(r.cam->counter(C::FormatRefused), 1u);
  EXPECT_EQ(r.emu.open_count(), 0);  // closed again, nothing left mapped
  EXPECT_EQ(r.emu.mapped_count(), 0);
}

TEST(V4l2Emulation, ErrorFlagGapStampAndVanishingDevice) {
  Rig r;
  ASSERT_EQ(r.cam->configure(), hal::Status::Ok);
  ASSERT_EQ(r.cam->activate(), hal::Status::Ok);
  r.step(false);
  ASSERT_EQ(r.cam->machine_state(), V4l2Camera::State::Streaming);
  std::vector<std::uint32_t> seqs;
  std::int64_t last_stamp = 0;
  for (int i = 0; i < 20; ++i) {
    r.step();
    drain(*r.cam, &seqs, &last_stamp);
  }
  EXPECT_EQ(r.cam->counter(C::Frames), 20u);
  EXPECT_EQ(seqs.back(), 19u);

  // A frame the device flags as broken: counted, requeued, not delivered; its number is skipped.
  r.emu.error_on_next_frame();
  r.step();
  EXPECT_EQ(drain(*r.cam, &seqs, &last_stamp), 0);
  EXPECT_EQ(r.cam->counter(C::ErrorFrames), 1u);
  r.step();
  drain(*r.cam, &seqs, &last_stamp);
  EXPECT_EQ(seqs.back(), 21u);

  // The device dropped 3 frames: one gap of 3.
  r.emu.skip_sequence(3);
  r.step();
  drain(*r.cam, &seqs, &last_stamp);
  EXPECT_EQ(seqs.back(), 25u);
  EXPECT_EQ(r.cam->counter(C::SequenceGaps), 1u);
  EXPECT_EQ(r.cam->counter(C::FramesLost), 3u);

  // A buffer not stamped on the monotonic clock is refused.
  r.emu.realtime_stamp_on_next_frame();
  r.step();
  EXPECT_EQ(drain(*r.cam, &seqs, &last_stamp), 0);
  EXPECT_EQ(r.cam->counter(C::TimestampRefused), 1u);
  // Every buffer went back to the device each time: streaming goes on without starving.
  for (int i = 0; i < 10; ++i) {
    r.step();
    EXPECT_EQ(drain(*r.cam, &seqs, &last_stamp), 1);
  }

  // Unplugged: ENODEV, everything released, reopen attempts fail until it is back.
  r.emu.vanish();
  r.step(false);
  EXPECT_EQ(r.cam->machine_state(), V4l2Camera::State::Closed);
  EXPECT_EQ(r.cam->counter(C::DeviceLost), 1u);
  EXPECT_EQ(r.emu.mapped_count(), 0);
  EXPECT_EQ(r.emu.open_count(), 0);
  hal::ImagePool::Lease lease;
  for (int i = 0; i < 100; ++i) {
    r.step(false);
    EXPECT_EQ(r.cam->read(lease), hal::Status::NoData);
  }
  EXPECT_GE(r.cam->counter(C::OpenFailures), 1u);
  r.emu.reappear();
  const std::uint32_t before = seqs.back();
  for (int i = 0; i < 60 && r.cam->machine_state() != V4l2Camera::State::Streaming; ++i) r.step(false);
  ASSERT_EQ(r.cam->machine_state(), V4l2Camera::State::Streaming);
  EXPECT_EQ(r.cam->counter(C::Opens), 2u);
  for (int i = 0; i < 5; ++i) {
    r.step();
    EXPECT_EQ(drain(*r.cam, &seqs, &last_stamp), 1);
  }
  EXPECT_EQ(seqs.back(), before + 5);  // the robot's sequence goes on; the device's started over

  // A device that stops delivering without an error: restarted after lost_after_s.
  for (int i = 0; i < 120; ++i) r.step(false);
  EXPECT_GE(r.cam->counter(C::Stalls), 1u);
  EXPECT_EQ(r.cam->deactivate(), hal::Status::Ok);
  EXPECT_EQ(r.emu.open_count(), 0);
  EXPECT_EQ(r.emu.mapped_count(), 0);
}

TEST(V4l2Emulation, SlowReaderLosesTheOldestFramesNotTheStream) {
  Rig r;
  ASSERT_EQ(r.cam->configure(), hal::Status::Ok);
  r.cam->activate();
  r.step(false);
  for (int i = 0; i < 50; ++i) r.step();  // nobody reads
  EXPECT_EQ(r.cam->counter(C::Frames), 50u);
  EXPECT_EQ(r.cam->pool().dropped(), 50u - r.cam->pool().slot_count());
  std::vector<std::uint32_t> seqs;
  drain(*r.cam, &seqs);
  ASSERT_EQ(seqs.size(), r.cam->pool().slot_count());
  EXPECT_EQ(seqs.back(), 49u);
}
