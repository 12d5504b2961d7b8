#include "hal_sim/twins/v4l2_emulation.hpp"

#include <poll.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace robot::sim {

V4l2Emulation::V4l2Emulation(V4l2EmulationSpec spec)
    : spec_(std::move(spec)), fourcc_(spec_.formats.at(0)), width_(spec_.sensor_width),
      height_(spec_.sensor_height), rate_hz_(spec_.max_rate_hz) {}

int V4l2Emulation::fail(int err) const {
  errno = err;
  return -1;
}
int V4l2Emulation::fd_ok(int fd) const {
  if (fd != kFd || open_fds_ == 0) return EBADF;
  if (gone_) return ENODEV;
  return 0;
}
int V4l2Emulation::mapped_count() const {
  return static_cast<int>(std::count_if(buffers_.begin(), buffers_.end(), [](const Buffer& b) { return b.mapped; }));
}

int V4l2Emulation::open(const char* path, int) noexcept {
  if (gone_ || spec_.path != path) return fail(ENOENT);
  if (open_fds_ > 0) return fail(EBUSY);  // one client at a time, as a UVC camera streaming is
  ++open_fds_;
  return kFd;
}

int V4l2Emulation::close(int fd) noexcept {
  if (fd != kFd || open_fds_ == 0) return fail(EBADF);
  --open_fds_;
  // Closing stops streaming and frees buffers that are no longer mapped, as the kernel does.
  streaming_ = false;
  queue_.clear();
  done_.clear();
  if (mapped_count() == 0) buffers_.clear();
  return 0;
}

int V4l2Emulation::s_fmt(v4l2_format& f) {
  if (f.type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return fail(EINVAL);
  if (!buffers_.empty() || streaming_) return fail(EBUSY);
  v4l2_pix_format& p = f.fmt.pix;
  if (std::find(spec_.formats.begin(), spec_.formats.end(), p.pixelformat) == spec_.formats.end())
    p.pixelformat = spec_.formats.front();
  p.width = std::clamp<std::uint32_t>(p.width & ~1u, 16, static_cast<std::uint32_t>(spec_.sensor_width));
  p.height = std::clamp<std::uint32_t>(p.height & ~1u, 16, static_cast<std::uint32_t>(spec_.sensor_height));
  p.field = V4L2_FIELD_NONE;
  const std::uint32_t bpp = p.pixelformat == V4L2_PIX_FMT_YUYV ? 2 : 1;
  p.bytesperline = p.width * bpp + static_cast<std::uint32_t>(spec_.bytes_per_line_padding);
  p.sizeimage = p.bytesperline * p.height;
  p.colorspace = V4L2_COLORSPACE_SRGB;
  fourcc_ = p.pixelformat;
  width_ = static_cast<int>(p.width);
  height_ = static_cast<int>(p.height);
  bytes_per_line_ = static_cast<int>(p.bytesperline);
  return 0;
}

int V4l2Emulation::reqbufs(v4l2_requestbuffers& r) {
  if (r.type != V4L2_BUF_TYPE_VIDEO_CAPTURE || r.memory != V4L2_MEMORY_MMAP) return fail(EINVAL);
  if (streaming_ || mapped_count() > 0) return fail(EBUSY);
  if (bytes_per_line_ == 0) {  // no S_FMT yet: the current format
    v4l2_format f{};
    f.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    f.fmt.pix.width = static_cast<std::uint32_t>(width_);
    f.fmt.pix.height = static_cast<std::uint32_t>(height_);
    f.fmt.pix.pixelformat = fourcc_;
    s_fmt(f);
  }
  buffers_.clear();
  queue_.clear();
  done_.clear();
  r.count = std::min<std::uint32_t>(r.count, static_cast<std::uint32_t>(spec_.max_buffers));
  const std::uint32_t size = static_cast<std::uint32_t>(bytes_per_line_ * height_);
  buffers_.resize(r.count);
  for (std::uint32_t i = 0; i < r.count; ++i) {
    Buffer& b = buffers_[i];
    b.memory.assign(size, 0);
    b.info = {};
    b.info.index = i;
    b.info.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.info.memory = V4L2_MEMORY_MMAP;
    b.info.length = size;
    b.info.m.offset = i * 0x100000u;  // the cookie mmap must be given back
  }
  return 0;
}

int V4l2Emulation::ioctl(int fd, unsigned long request, void* arg) noexcept {
  if (const int e = fd_ok(fd)) return fail(e);
  switch (request) {
    case VIDIOC_QUERYCAP: {
      auto& c = *static_cast<v4l2_capability*>(arg);
      c = {};
      std::strncpy(reinterpret_cast<char*>(c.driver), "uvcvideo", sizeof c.driver - 1);
      std::strncpy(reinterpret_cast<char*>(c.card), "hal_sim V4L2 emulation", sizeof c.card - 1);
      c.device_caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
      c.capabilities = c.device_caps | V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_DEVICE_CAPS | V4L2_CAP_META_CAPTURE;
      return 0;
    }
    case VIDIOC_S_FMT: return s_fmt(*static_cast<v4l2_format*>(arg));
    case VIDIOC_G_FMT: {
      auto& f = *static_cast<v4l2_format*>(arg);
      if (f.type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return fail(EINVAL);
      f.fmt.pix = {};
      f.fmt.pix.width = static_cast<std::uint32_t>(width_);
      f.fmt.pix.height = static_cast<std::uint32_t>(height_);
      f.fmt.pix.pixelformat = fourcc_;
      f.fmt.pix.bytesperline = static_cast<std::uint32_t>(bytes_per_line_);
      f.fmt.pix.sizeimage = static_cast<std::uint32_t>(bytes_per_line_ * height_);
      return 0;
    }
    case VIDIOC_S_PARM:
    case VIDIOC_G_PARM: {
      auto& p = *static_cast<v4l2_streamparm*>(arg);
      if (p.type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return fail(EINVAL);
      if (request == VIDIOC_S_PARM) {
        if (streaming_) return fail(EBUSY);
        const auto& t = p.parm.capture.timeperframe;
        const double asked = (t.numerator && t.denominator) ? static_cast<double>(t.denominator) / t.numerator : 0;
        rate_hz_ = asked > 0 ? std::min(asked, spec_.max_rate_hz) : spec_.max_rate_hz;
      }
      p.parm.capture = {};
      p.parm.capture.capability = V4L2_CAP_TIMEPERFRAME;
      p.parm.capture.timeperframe.numerator = 1000;
      p.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(rate_hz_ * 1000.0 + 0.5);
      return 0;
    }
    case VIDIOC_REQBUFS: return reqbufs(*static_cast<v4l2_requestbuffers*>(arg));
    case VIDIOC_QUERYBUF: {
      auto& b = *static_cast<v4l2_buffer*>(arg);
      if (b.type != V4L2_BUF_TYPE_VIDEO_CAPTURE || b.index >= buffers_.size()) return fail(EINVAL);
      const Buffer& mine = buffers_[b.index];
      b = mine.info;
      b.flags = (mine.queued ? V4L2_BUF_FLAG_QUEUED : 0u) | (mine.done ? V4L2_BUF_FLAG_DONE : 0u) |
                (mine.mapped ? V4L2_BUF_FLAG_MAPPED : 0u);
      return 0;
    }
    case VIDIOC_QBUF: {
      auto& b = *static_cast<v4l2_buffer*>(arg);
      if (b.type != V4L2_BUF_TYPE_VIDEO_CAPTURE || b.memory != V4L2_MEMORY_MMAP || b.index >= buffers_.size())
        return fail(EINVAL);
      Buffer& mine = buffers_[b.index];
      if (mine.queued || mine.done) return fail(EINVAL);
      mine.queued = true;
      queue_.push_back(static_cast<int>(b.index));
      b.flags |= V4L2_BUF_FLAG_QUEUED;
      return 0;
    }
    case VIDIOC_DQBUF: {
      auto& b = *static_cast<v4l2_buffer*>(arg);
      if (b.type != V4L2_BUF_TYPE_VIDEO_CAPTURE || b.memory != V4L2_MEMORY_MMAP || !streaming_) return fail(EINVAL);
      if (done_.empty()) return fail(EAGAIN);
      Buffer& mine = buffers_[static_cast<std::size_t>(done_.front())];
      done_.erase(done_.begin());
      mine.done = false;
      b = mine.info;
      return 0;
    }
    case VIDIOC_STREAMON:
    case VIDIOC_STREAMOFF: {
      if (*static_cast<int*>(arg) != V4L2_BUF_TYPE_VIDEO_CAPTURE) return fail(EINVAL);
      if (request == VIDIOC_STREAMON) {
        if (buffers_.empty()) return fail(EINVAL);
        if (!streaming_) sequence_ = 0;  // the kernel's sequence starts over with each STREAMON
        streaming_ = true;
      } else {
        // STREAMOFF takes every buffer back from the device: none queued, none done.
        streaming_ = false;
        for (Buffer& mine : buffers_) mine.queued = mine.done = false;
        queue_.clear();
        done_.clear();
      }
      return 0;
    }
    default: return fail(ENOTTY);
  }
}

void* V4l2Emulation::mmap(std::size_t length, int, int flags, int fd, off_t offset) noexcept {
  if (const int e = fd_ok(fd)) {
    errno = e;
    return MAP_FAILED;
  }
  for (Buffer& b : buffers_) {
    if (static_cast<off_t>(b.info.m.offset) == offset && !(flags & MAP_PRIVATE)) {
      if (length != b.info.length) break;
      b.mapped = true;
      return b.memory.data();
    }
  }
  errno = EINVAL;
  return MAP_FAILED;
}

int V4l2Emulation::munmap(void* addr, std::size_t length) noexcept {
  // Mappings outlive a vanished device (the kernel keeps the pages until munmap).
  for (Buffer& b : buffers_) {
    if (b.mapped && b.memory.data() == addr && b.info.length == length) {
      b.mapped = false;
      if (open_fds_ == 0 && mapped_count() == 0) buffers_.clear();
      return 0;
    }
  }
  return fail(EINVAL);
}

int V4l2Emulation::poll(int fd, short events, int, short& revents) noexcept {
  revents = 0;
  if (fd != kFd || open_fds_ == 0) {
    revents = POLLNVAL;
    return 1;
  }
  if (gone_) {
    revents = POLLERR | POLLHUP;
    return 1;
  }
  if (!streaming_) {
    revents = POLLERR;  // as the kernel's vb2 poll says for a queue not streaming
    return 1;
  }
  if ((events & POLLIN) && !done_.empty()) revents = POLLIN | POLLRDNORM;
  return revents ? 1 : 0;
}

bool V4l2Emulation::produce(std::int64_t t_ns) {
  if (gone_ || !streaming_) return false;
  sequence_ += skip_;
  skip_ = 0;
  const std::uint32_t seq = sequence_++;
  if (queue_.empty()) return false;  // no buffer: the frame is lost, its sequence number too
  Buffer& b = buffers_[static_cast<std::size_t>(queue_.front())];
  queue_.erase(queue_.begin());
  const int bpp = fourcc_ == V4L2_PIX_FMT_YUYV ? 2 : 1;
  for (int y = 0; y < height_; ++y) {
    std::uint8_t* row = b.memory.data() + static_cast<std::ptrdiff_t>(y) * bytes_per_line_;
    for (int x = 0; x < width_; ++x) {
      if (bpp == 2) {
        row[2 * x] = luma(x, y, seq);
        row[2 * x + 1] = 128;  // U or V: grey
      } else {
        row[x] = luma(x, y, seq);
      }
    }
  }
  b.queued = false;
  b.done = true;
  b.info.sequence = seq;
  b.info.bytesused = static_cast<std::uint32_t>(bytes_per_line_ * height_);
  b.info.field = V4L2_FIELD_NONE;
  b.info.flags = V4L2_BUF_FLAG_DONE | V4L2_BUF_FLAG_TSTAMP_SRC_SOE |
                 (realtime_next_ ? V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN : V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) |
                 (error_next_ ? V4L2_BUF_FLAG_ERROR : 0u);
  b.info.timestamp.tv_sec = t_ns / 1'000'000'000;
  b.info.timestamp.tv_usec = (t_ns % 1'000'000'000) / 1000;
  error_next_ = realtime_next_ = false;
  done_.push_back(static_cast<int>(b.info.index));
  return true;
}

}  // namespace robot::sim
