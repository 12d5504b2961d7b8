#include "drivers/v4l2/v4l2_camera.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace robot::drivers::v4l2 {
namespace {

std::uint32_t fourcc_from_name(const std::string& n) {
  if (n == "YUYV") return V4L2_PIX_FMT_YUYV;
  if (n == "GREY") return V4L2_PIX_FMT_GREY;
  return 0;
}
int bytes_per_pixel(std::uint32_t fourcc) { return fourcc == V4L2_PIX_FMT_YUYV ? 2 : 1; }

}  // namespace

V4l2Camera::V4l2Camera(const V4l2Params& p, V4l2Io& io, const hal::Clock& clock) : p_(p), io_(io), clock_(clock) {}

V4l2Camera::~V4l2Camera() { teardown(); }

hal::Status V4l2Camera::configure() noexcept {
  fourcc_ = fourcc_from_name(p_.pixel_format);
  if (fourcc_ == 0 || p_.width <= 0 || p_.height <= 0 || p_.frame_rate_hz <= 0 || p_.buffers < 2 ||
      p_.buffers > kMaxBuffers || p_.pool_slots < 2)
    return hal::Status::InvalidArgument;
  slot_bytes_ = static_cast<std::size_t>(p_.width) * p_.height;  // grey, one byte a pixel
  try {
    if (pool_.configure(static_cast<std::size_t>(p_.pool_slots), slot_bytes_) != hal::Status::Ok)
      return hal::Status::InvalidArgument;
  } catch (...) {
    return hal::Status::Fault;
  }
  return configured();
}

void V4l2Camera::on_deactivate() noexcept { teardown(); }

bool V4l2Camera::open_and_start() noexcept {
  fd_ = io_.open(p_.device.c_str(), O_RDWR | O_NONBLOCK);
  if (fd_ < 0) {
    counters_.increment(Counter::OpenFailures);
    return false;
  }
  counters_.increment(Counter::Opens);
  auto setup_failed = [this](Counter c) {
    counters_.increment(c);
    teardown();
    return false;
  };
  v4l2_capability cap{};
  if (io_.ioctl(fd_, VIDIOC_QUERYCAP, &cap) != 0) return setup_failed(Counter::SetupFailures);
  // A node's own capabilities are in device_caps when the driver fills it (a device with several
  // nodes reports the union in capabilities).
  const std::uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  if (!(caps & V4L2_CAP_VIDEO_CAPTURE) || !(caps & V4L2_CAP_STREAMING)) return setup_failed(Counter::NotCapture);

  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.width = static_cast<std::uint32_t>(p_.width);
  fmt.fmt.pix.height = static_cast<std::uint32_t>(p_.height);
  fmt.fmt.pix.pixelformat = fourcc_;
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  if (io_.ioctl(fd_, VIDIOC_S_FMT, &fmt) != 0) return setup_failed(Counter::FormatRefused);
  // S_FMT adjusts what it cannot do and says so in the same struct: use what it chose.
  actual_fourcc_ = fmt.fmt.pix.pixelformat;
  width_ = static_cast<int>(fmt.fmt.pix.width);
  height_ = static_cast<int>(fmt.fmt.pix.height);
  bytes_per_line_ = static_cast<int>(fmt.fmt.pix.bytesperline);
  if ((actual_fourcc_ != V4L2_PIX_FMT_YUYV && actual_fourcc_ != V4L2_PIX_FMT_GREY) ||
      width_ <= 0 || height_ <= 0 || static_cast<std::size_t>(width_) * height_ > slot_bytes_ ||
      bytes_per_line_ < width_ * bytes_per_pixel(actual_fourcc_))
    return setup_failed(Counter::FormatRefused);

  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  parm.parm.capture.timeperframe.numerator = 1000;
  parm.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(p_.frame_rate_hz * 1000.0 + 0.5);
  if (io_.ioctl(fd_, VIDIOC_S_PARM, &parm) != 0) return setup_failed(Counter::SetupFailures);
  const auto& tpf = parm.parm.capture.timeperframe;
  actual_rate_hz_ = tpf.numerator ? static_cast<double>(tpf.denominator) / tpf.numerator : 0.0;

  v4l2_requestbuffers req{};
  req.count = static_cast<std::uint32_t>(p_.buffers);
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (io_.ioctl(fd_, VIDIOC_REQBUFS, &req) != 0 || req.count < 2 || req.count > kMaxBuffers)
    return setup_failed(Counter::SetupFailures);
  buffer_count_ = static_cast<int>(req.count);
  for (int i = 0; i < buffer_count_; ++i) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = static_cast<std::uint32_t>(i);
    if (io_.ioctl(fd_, VIDIOC_QUERYBUF, &b) != 0) return setup_failed(Counter::SetupFailures);
    void* addr = io_.mmap(b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, static_cast<off_t>(b.m.offset));
    if (addr == MAP_FAILED) return setup_failed(Counter::SetupFailures);
    maps_[static_cast<std::size_t>(i)] = {addr, b.length};
    if (io_.ioctl(fd_, VIDIOC_QBUF, &b) != 0) return setup_failed(Counter::SetupFailures);
  }
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (io_.ioctl(fd_, VIDIOC_STREAMON, &type) != 0) return setup_failed(Counter::SetupFailures);
  have_device_seq_ = false;
  last_frame_ = clock_.now();
  state_ = State::Streaming;
  return true;
}

void V4l2Camera::teardown() noexcept {
  if (fd_ >= 0) {
    // On a vanished device these fail with ENODEV; the mappings still have to go.
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (state_ == State::Streaming) io_.ioctl(fd_, VIDIOC_STREAMOFF, &type);
  }
  for (int i = 0; i < kMaxBuffers; ++i) {
    Mapping& m = maps_[static_cast<std::size_t>(i)];
    if (m.addr) io_.munmap(m.addr, m.length);
    m = {};
  }
  if (fd_ >= 0) {
    if (buffer_count_ > 0) {
      v4l2_requestbuffers req{};
      req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      req.memory = V4L2_MEMORY_MMAP;
      io_.ioctl(fd_, VIDIOC_REQBUFS, &req);  // count 0: the device frees its buffers
    }
    io_.close(fd_);
  }
  fd_ = -1;
  buffer_count_ = 0;
  state_ = State::Closed;
}

void V4l2Camera::fail_streaming(int err) noexcept {
  counters_.increment(err == ENODEV ? Counter::DeviceLost : Counter::IoErrors);
  teardown();
  next_open_ = clock_.now() + static_cast<hal::timestamp_ns>(p_.reopen_interval_s * 1e9);
}

void V4l2Camera::poll() noexcept {
  if (!active()) return;
  const hal::timestamp_ns now = clock_.now();
  if (state_ == State::Closed) {
    if (now < next_open_) return;
    next_open_ = now + static_cast<hal::timestamp_ns>(p_.reopen_interval_s * 1e9);
    open_and_start();
    return;
  }
  short revents = 0;
  const int r = io_.poll(fd_, POLLIN, p_.poll_timeout_ms, revents);
  if (r < 0 && errno != EINTR) return fail_streaming(errno);
  if (r > 0 && (revents & (POLLERR | POLLHUP | POLLNVAL)) && !(revents & POLLIN)) {
    // Nothing to read and an error pending: DQBUF says which.
  } else if (r <= 0) {
    if (clock_.now() - last_frame_ > static_cast<hal::timestamp_ns>(p_.lost_after_s * 1e9)) {
      counters_.increment(Counter::Stalls);
      teardown();
      next_open_ = clock_.now();
    }
    return;
  }
  for (;;) {  // everything that is ready, so a burst does not wait for the next poll
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    if (io_.ioctl(fd_, VIDIOC_DQBUF, &b) != 0) {
      if (errno == EAGAIN) return;
      return fail_streaming(errno);
    }
    if (b.index >= static_cast<std::uint32_t>(buffer_count_)) return fail_streaming(EINVAL);
    // The device's sequence counts every frame it captured, so a jump is frames it dropped.
    if (have_device_seq_ && b.sequence != last_device_seq_ + 1) {
      const std::uint32_t skipped = b.sequence - last_device_seq_ - 1;
      if (b.sequence > last_device_seq_) {
        counters_.increment(Counter::SequenceGaps);
        counters_.increment(Counter::FramesLost, skipped);
      }
    }
    const std::uint32_t step = have_device_seq_ ? b.sequence - last_device_seq_ : 1;
    have_device_seq_ = true;
    last_device_seq_ = b.sequence;
    if (sequence_started_)
      sequence_ += step;
    else
      sequence_started_ = true;

    const Mapping& m = maps_[b.index];
    if (b.flags & V4L2_BUF_FLAG_ERROR) {
      counters_.increment(Counter::ErrorFrames);
    } else if ((b.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) != V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) {
      counters_.increment(Counter::TimestampRefused);
    } else if (b.bytesused < static_cast<std::uint32_t>(bytes_per_line_) * static_cast<std::uint32_t>(height_) ||
               b.bytesused > m.length) {
      counters_.increment(Counter::ShortFrames);
    } else {
      const std::int64_t stamp = static_cast<std::int64_t>(b.timestamp.tv_sec) * 1'000'000'000 +
                                 static_cast<std::int64_t>(b.timestamp.tv_usec) * 1000;
      deliver(m.addr, stamp);
    }
    if (io_.ioctl(fd_, VIDIOC_QBUF, &b) != 0) return fail_streaming(errno);  // always back to the device
  }
}

void V4l2Camera::deliver(const void* data, std::int64_t stamp_ns) noexcept {
  last_frame_ = clock_.now();
  hal::ImagePool::Lease lease = pool_.acquire_for_write();
  if (!lease.valid()) return;  // every slot held by readers: counted by the pool
  const auto* src = static_cast<const std::uint8_t*>(data);
  std::uint8_t* dst = lease.bytes();
  for (int y = 0; y < height_; ++y) {
    const std::uint8_t* row = src + static_cast<std::ptrdiff_t>(y) * bytes_per_line_;
    std::uint8_t* out = dst + static_cast<std::ptrdiff_t>(y) * width_;
    if (actual_fourcc_ == V4L2_PIX_FMT_YUYV) {
      for (int x = 0; x < width_; ++x) out[x] = row[2 * x];  // Y0 U Y1 V: luma is every other byte
    } else {
      std::memcpy(out, row, static_cast<std::size_t>(width_));
    }
  }
  hal::ImageFrame& f = lease.meta();
  f.timestamp_ns = stamp_ns;
  f.sequence = sequence_;
  f.device_id = p_.device_id;
  f.image = hal::ImageView{dst, width_, height_, width_, hal::PixelFormat::Mono8};
  lease.commit();
  counters_.increment(Counter::Frames);
}

hal::Status V4l2Camera::read(hal::ImagePool::Lease& out) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  out = pool_.acquire_oldest();
  return out.valid() ? hal::Status::Ok : hal::Status::NoData;
}

}  // namespace robot::drivers::v4l2
