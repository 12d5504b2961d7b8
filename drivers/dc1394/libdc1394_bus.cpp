#include "drivers/dc1394/libdc1394_bus.hpp"

#include <dc1394/dc1394.h>
#include <poll.h>
#include <time.h>

#include <cerrno>
#include <cmath>

namespace robot::drivers::dc1394 {
namespace {

dc1394camera_t* camera_of(Dc1394Bus::Camera c) { return static_cast<dc1394camera_t*>(c); }

bool speed_code(int mbps, dc1394speed_t& out) {
  switch (mbps) {
    case 100: out = DC1394_ISO_SPEED_100; return true;
    case 200: out = DC1394_ISO_SPEED_200; return true;
    case 400: out = DC1394_ISO_SPEED_400; return true;
    case 800: out = DC1394_ISO_SPEED_800; return true;
    case 1600: out = DC1394_ISO_SPEED_1600; return true;
    case 3200: out = DC1394_ISO_SPEED_3200; return true;
    default: return false;
  }
}

// The fixed IIDC modes a mono camera offers (Format 1 and 2).
bool fixed_mode(const VideoSetup& v, dc1394video_mode_t& out) {
  struct Entry {
    int w, h;
    ColorCoding c;
    dc1394video_mode_t mode;
  };
  static const Entry kModes[] = {
      {640, 480, ColorCoding::Mono8, DC1394_VIDEO_MODE_640x480_MONO8},
      {800, 600, ColorCoding::Mono8, DC1394_VIDEO_MODE_800x600_MONO8},
      {1024, 768, ColorCoding::Mono8, DC1394_VIDEO_MODE_1024x768_MONO8},
      {1280, 960, ColorCoding::Mono8, DC1394_VIDEO_MODE_1280x960_MONO8},
      {1600, 1200, ColorCoding::Mono8, DC1394_VIDEO_MODE_1600x1200_MONO8},
      {640, 480, ColorCoding::Mono16, DC1394_VIDEO_MODE_640x480_MONO16},
      {800, 600, ColorCoding::Mono16, DC1394_VIDEO_MODE_800x600_MONO16},
      {1024, 768, ColorCoding::Mono16, DC1394_VIDEO_MODE_1024x768_MONO16},
      {1280, 960, ColorCoding::Mono16, DC1394_VIDEO_MODE_1280x960_MONO16},
      {1600, 1200, ColorCoding::Mono16, DC1394_VIDEO_MODE_1600x1200_MONO16},
  };
  for (const Entry& e : kModes)
    if (e.w == v.width && e.h == v.height && e.c == v.coding) {
      out = e.mode;
      return true;
    }
  return false;
}

// The IIDC rate nearest to the one asked for (the rates are powers of two times 1.875 Hz).
dc1394framerate_t nearest_rate(double hz) {
  static const struct {
    double hz;
    dc1394framerate_t code;
  } kRates[] = {{1.875, DC1394_FRAMERATE_1_875}, {3.75, DC1394_FRAMERATE_3_75}, {7.5, DC1394_FRAMERATE_7_5},
                {15, DC1394_FRAMERATE_15},       {30, DC1394_FRAMERATE_30},     {60, DC1394_FRAMERATE_60},
                {120, DC1394_FRAMERATE_120},     {240, DC1394_FRAMERATE_240}};
  dc1394framerate_t best = DC1394_FRAMERATE_30;
  double best_err = 1e9;
  for (const auto& r : kRates)
    if (std::fabs(std::log(r.hz / hz)) < best_err) {
      best_err = std::fabs(std::log(r.hz / hz));
      best = r.code;
    }
  return best;
}

dc1394color_coding_t coding_code(ColorCoding c) {
  switch (c) {
    case ColorCoding::Mono8: return DC1394_COLOR_CODING_MONO8;
    case ColorCoding::Mono16: return DC1394_COLOR_CODING_MONO16;
    case ColorCoding::Raw16: return DC1394_COLOR_CODING_RAW16;
  }
  return DC1394_COLOR_CODING_MONO8;
}

}  // namespace

LibDc1394Bus::~LibDc1394Bus() {
  if (context_) dc1394_free(static_cast<dc1394_t*>(context_));
}

int LibDc1394Bus::enumerate(std::span<std::uint64_t> out) noexcept {
  if (!context_) context_ = dc1394_new();
  if (!context_) return -1;
  dc1394camera_list_t* list = nullptr;
  if (dc1394_camera_enumerate(static_cast<dc1394_t*>(context_), &list) != DC1394_SUCCESS || !list) return -1;
  int n = 0;
  for (std::uint32_t i = 0; i < list->num && static_cast<std::size_t>(n) < out.size(); ++i) out[static_cast<std::size_t>(n++)] = list->ids[i].guid;
  dc1394_camera_free_list(list);
  return n;
}

Dc1394Bus::Camera LibDc1394Bus::open(std::uint64_t guid, int unit) noexcept {
  if (!context_) return nullptr;
  auto* d = static_cast<dc1394_t*>(context_);
  return unit < 0 ? dc1394_camera_new(d, guid) : dc1394_camera_new_unit(d, guid, unit);
}

void LibDc1394Bus::close(Camera cam) noexcept {
  if (cam) dc1394_camera_free(camera_of(cam));
}

bool LibDc1394Bus::set_speed(Camera cam, int iso_speed_mbps, bool b_mode) noexcept {
  dc1394speed_t speed{};
  if (!speed_code(iso_speed_mbps, speed)) return false;
  dc1394camera_t* c = camera_of(cam);
  const bool use_b = b_mode && c->bmode_capable == DC1394_TRUE;
  if (iso_speed_mbps > 400 && !use_b) return false;  // legacy 1394A tops out at 400 Mb/s
  if (dc1394_video_set_operation_mode(c, use_b ? DC1394_OPERATION_MODE_1394B : DC1394_OPERATION_MODE_LEGACY) != DC1394_SUCCESS)
    return false;
  return dc1394_video_set_iso_speed(c, speed) == DC1394_SUCCESS;
}

bool LibDc1394Bus::set_video(Camera cam, const VideoSetup& v) noexcept {
  dc1394camera_t* c = camera_of(cam);
  if (v.format7) {
    if (v.format7_mode < 0 || v.format7_mode > 7) return false;
    const auto mode = static_cast<dc1394video_mode_t>(DC1394_VIDEO_MODE_FORMAT7_0 + v.format7_mode);
    if (dc1394_video_set_mode(c, mode) != DC1394_SUCCESS) return false;
    // The largest packet the bus allows: the frame rate follows from it.
    return dc1394_format7_set_roi(c, mode, coding_code(v.coding), DC1394_USE_MAX_AVAIL, v.left, v.top, v.width,
                                  v.height) == DC1394_SUCCESS;
  }
  dc1394video_mode_t mode{};
  if (!fixed_mode(v, mode)) return false;
  if (dc1394_video_set_mode(c, mode) != DC1394_SUCCESS) return false;
  return dc1394_video_set_framerate(c, nearest_rate(v.frame_rate_hz)) == DC1394_SUCCESS;
}

bool LibDc1394Bus::capture_setup(Camera cam, int dma_buffers) noexcept {
  return dc1394_capture_setup(camera_of(cam), static_cast<std::uint32_t>(dma_buffers), DC1394_CAPTURE_FLAGS_DEFAULT) ==
         DC1394_SUCCESS;
}

void LibDc1394Bus::capture_stop(Camera cam) noexcept { dc1394_capture_stop(camera_of(cam)); }

bool LibDc1394Bus::set_transmission(Camera cam, bool on) noexcept {
  return dc1394_video_set_transmission(camera_of(cam), on ? DC1394_ON : DC1394_OFF) == DC1394_SUCCESS;
}

int LibDc1394Bus::wait_frame(Camera cam, int timeout_ms) noexcept {
  pollfd p{dc1394_capture_get_fileno(camera_of(cam)), POLLIN, 0};
  if (p.fd < 0) return -1;
  int r = 0;
  do r = ::poll(&p, 1, timeout_ms);
  while (r < 0 && errno == EINTR);
  if (r > 0 && (p.revents & (POLLERR | POLLHUP | POLLNVAL))) return -1;
  return r < 0 ? -1 : (r > 0 ? 1 : 0);
}

bool LibDc1394Bus::dequeue(Camera cam, Dc1394Frame& out, bool& got) noexcept {
  dc1394video_frame_t* f = nullptr;
  got = false;
  if (dc1394_capture_dequeue(camera_of(cam), DC1394_CAPTURE_POLICY_POLL, &f) != DC1394_SUCCESS) return false;
  if (!f) return true;
  out.image = f->image;
  out.width = static_cast<int>(f->size[0]);
  out.height = static_cast<int>(f->size[1]);
  out.image_bytes = f->image_bytes;
  out.frames_behind = f->frames_behind;
  out.timestamp_us = f->timestamp;
  out.native = f;
  got = true;
  return true;
}

bool LibDc1394Bus::is_corrupt(Camera cam, const Dc1394Frame& f) noexcept {
  return dc1394_capture_is_frame_corrupt(camera_of(cam), static_cast<dc1394video_frame_t*>(f.native)) == DC1394_TRUE;
}

bool LibDc1394Bus::enqueue(Camera cam, const Dc1394Frame& f) noexcept {
  return dc1394_capture_enqueue(camera_of(cam), static_cast<dc1394video_frame_t*>(f.native)) == DC1394_SUCCESS;
}

void LibDc1394Bus::iso_release_all(Camera cam) noexcept { dc1394_iso_release_all(camera_of(cam)); }

std::int64_t LibDc1394Bus::stamp_clock_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace robot::drivers::dc1394
