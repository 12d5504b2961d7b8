#include "drivers/aravis/aravis_camera.hpp"

#include <arv.h>
#include <time.h>

#include <algorithm>
#include <cstring>
#include <utility>

namespace robot::drivers::aravis {
namespace {

std::int64_t clock_ns(clockid_t id) noexcept {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
std::int64_t mono_ns() noexcept { return clock_ns(CLOCK_MONOTONIC); }

// Takes the error's message (if any) and clears it; true when there was an error.
bool take_error(GError*& err, std::string& where, const char* what) {
  if (!err) return false;
  where = std::string(what) + ": " + err->message;
  g_clear_error(&err);
  return true;
}

void on_control_lost(ArvDevice*, gpointer flag) {
  // Aravis's heartbeat thread: only the flag is touched here.
  static_cast<std::atomic<bool>*>(flag)->store(true, std::memory_order_release);
}

bool interface_is_loopback(ArvCamera* cam) {
  if (!arv_camera_is_gv_device(cam)) return false;
  GSocketAddress* sa = arv_gv_device_get_interface_address(ARV_GV_DEVICE(arv_camera_get_device(cam)));
  if (!sa || !G_IS_INET_SOCKET_ADDRESS(sa)) return false;
  return g_inet_address_get_is_loopback(g_inet_socket_address_get_address(G_INET_SOCKET_ADDRESS(sa)));
}

}  // namespace

struct AravisCamera::Arv {
  ArvCamera* camera = nullptr;
  ArvStream* stream = nullptr;
  gulong lost_handler = 0;
};

AravisCamera::AravisCamera(AravisParams p) : p_(std::move(p)), arv_(std::make_unique<Arv>()) {}

AravisCamera::~AravisCamera() {
  if (thread_.joinable()) {
    stop_.store(true);
    thread_.join();
  }
  disconnect();
  if (reaper_.joinable()) reaper_.join();
}

hal::Status AravisCamera::configure() noexcept {
  layout_ = layout_from_name(p_.pixel_format);
  if (layout_ == SourceLayout::Unknown || p_.stream_buffers < 2 || p_.pool_slots < 2 || p_.width < 0 ||
      p_.height < 0 || p_.frame_rate_hz <= 0 || p_.pop_timeout_s <= 0)
    return hal::Status::InvalidArgument;
  width_ = p_.width;
  height_ = p_.height;
  if (width_ == 0 || height_ == 0) {
    // The region is the camera's: ask it once now, so that the pool can be sized.
    if (!connect()) return hal::Status::Unavailable;
    disconnect();
  }
  const std::size_t bpp = source_bytes_per_pixel(layout_);
  try {
    if (pool_.configure(static_cast<std::size_t>(p_.pool_slots),
                        static_cast<std::size_t>(width_) * height_ * bpp) != hal::Status::Ok)
      return hal::Status::InvalidArgument;
    // Stream buffers: the payload may carry chunk data or padding beyond the image; a quarter more
    // than the image covers what cameras add in practice. Reused by every connection.
    buffer_capacity_ = static_cast<std::size_t>(width_) * height_ * bpp * 5 / 4 + 4096;
    buffer_memory_ = std::make_unique<std::uint8_t[]>(buffer_capacity_ * static_cast<std::size_t>(p_.stream_buffers));
  } catch (...) {
    return hal::Status::Fault;
  }
  return configured();
}

void AravisCamera::on_activate() noexcept {
  stop_.store(false);
  next_connect_ns_ = 0;
  if (!p_.own_thread) return;
  try {
    thread_ = std::thread([this] {
      while (!stop_.load(std::memory_order_acquire)) poll();
    });
  } catch (...) {
    // No thread: nothing streams, and the counters say the camera never connected.
  }
}

void AravisCamera::on_deactivate() noexcept {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  disconnect();
}

bool AravisCamera::connect() noexcept {
  GError* err = nullptr;
  Arv& a = *arv_;
  a.camera = arv_camera_new(p_.camera.empty() ? nullptr : p_.camera.c_str(), &err);
  if (take_error(err, last_error_, "open") || !a.camera) {
    if (a.camera) g_clear_object(&a.camera);
    counters_.increment(Counter::ConnectFailures);
    return false;
  }
  auto fail = [&](const char* what) {
    take_error(err, last_error_, what);
    disconnect();
    counters_.increment(Counter::ConnectFailures);
    return false;
  };
  if (arv_camera_is_gv_device(a.camera) && (!p_.packet_socket || interface_is_loopback(a.camera)))
    arv_camera_gv_set_stream_options(a.camera, ARV_GV_STREAM_OPTION_PACKET_SOCKET_DISABLED);
  arv_camera_set_pixel_format_from_string(a.camera, p_.pixel_format.c_str(), &err);
  if (err) return fail("pixel format");
  if (width_ > 0 && height_ > 0) {
    arv_camera_set_region(a.camera, p_.roi_x, p_.roi_y, width_, height_, &err);
    if (err) return fail("region");
  }
  int x = 0, y = 0, w = 0, h = 0;
  arv_camera_get_region(a.camera, &x, &y, &w, &h, &err);
  if (err) return fail("region read back");
  if (width_ == 0 || height_ == 0) {
    width_ = w;
    height_ = h;
  } else if (w != width_ || h != height_) {
    last_error_ = "region: the camera took " + std::to_string(w) + "x" + std::to_string(h) + ", not " +
                  std::to_string(width_) + "x" + std::to_string(height_);
    disconnect();
    counters_.increment(Counter::ConnectFailures);
    return false;
  }
  if (arv_camera_is_frame_rate_available(a.camera, nullptr)) {
    arv_camera_set_frame_rate(a.camera, p_.frame_rate_hz, &err);
    if (err) return fail("frame rate");
  }
  if (p_.exposure_us > 0) {
    arv_camera_set_exposure_time(a.camera, p_.exposure_us, &err);
    if (err) return fail("exposure");
  }
  if (p_.gain_db >= 0) {
    arv_camera_set_gain(a.camera, p_.gain_db, &err);
    if (err) return fail("gain");
  }
  exposure_us_ = arv_camera_is_exposure_time_available(a.camera, nullptr)
                     ? arv_camera_get_exposure_time(a.camera, nullptr)
                     : 0.0;
  if (arv_camera_is_gv_device(a.camera)) {
    // Largest packet the path carries; a camera without the test-packet feature keeps its size.
    arv_camera_gv_auto_packet_size(a.camera, &err);
    g_clear_error(&err);
  }
  payload_ = arv_camera_get_payload(a.camera, &err);
  if (err) return fail("payload");
  if (payload_ > buffer_capacity_ && buffer_capacity_ != 0) {
    last_error_ = "payload of " + std::to_string(payload_) + " bytes exceeds the stream buffers";
    disconnect();
    counters_.increment(Counter::ConnectFailures);
    return false;
  }
  if (buffer_capacity_ != 0) {
    a.stream = arv_camera_create_stream(a.camera, nullptr, nullptr, &err);
    if (err || !a.stream) return fail("stream");
    if (ARV_IS_GV_STREAM(a.stream))
      g_object_set(a.stream, "socket-buffer", ARV_GV_STREAM_SOCKET_BUFFER_AUTO, nullptr);
    for (int i = 0; i < p_.stream_buffers; ++i)
      arv_stream_push_buffer(a.stream, arv_buffer_new(payload_, buffer_memory_.get() + i * buffer_capacity_));
    control_lost_.store(false);
    a.lost_handler = g_signal_connect(arv_camera_get_device(a.camera), "control-lost", G_CALLBACK(on_control_lost),
                                      &control_lost_);
    arv_camera_set_acquisition_mode(a.camera, ARV_ACQUISITION_MODE_CONTINUOUS, &err);
    if (err) return fail("acquisition mode");
    arv_camera_start_acquisition(a.camera, &err);
    if (err) return fail("start acquisition");
    seen_completed_ = seen_failures_ = seen_underruns_ = 0;
    have_block_id_ = false;
    last_frame_ns_ = mono_ns();
    state_.store(State::Streaming, std::memory_order_release);
  }
  counters_.increment(Counter::Connects);
  return true;
}

void AravisCamera::disconnect(bool camera_gone) noexcept {
  Arv& a = *arv_;
  state_.store(State::Disconnected, std::memory_order_release);
  if (a.stream) update_statistics();
  if (a.camera) {
    // Stopping a camera that is gone costs every retry of the control channel: skip it.
    if (a.stream && !camera_gone) {
      GError* err = nullptr;
      arv_camera_stop_acquisition(a.camera, &err);  // the camera may be gone: nothing to do about it
      g_clear_error(&err);
    }
    if (a.lost_handler) g_signal_handler_disconnect(arv_camera_get_device(a.camera), a.lost_handler);
  }
  a.lost_handler = 0;
  // The stream owns the buffers pushed to it (the memory under them is ours and stays: the reaper
  // is joined before the memory could go, in the destructor).
  ArvStream* stream = std::exchange(a.stream, nullptr);
  ArvCamera* camera = std::exchange(a.camera, nullptr);
  if (!stream && !camera) return;
  if (camera_gone) {
    // Releasing a camera that is gone takes Aravis seconds of control-channel retries; do it on
    // the side so the next connection attempt starts now. One at a time.
    if (reaper_.joinable()) reaper_.join();
    try {
      reaper_ = std::thread([stream, camera] {
        if (stream) g_object_unref(stream);
        if (camera) g_object_unref(camera);
      });
      return;
    } catch (...) {
      // No thread: release here, slowly.
    }
  }
  if (stream) g_object_unref(stream);
  if (camera) g_object_unref(camera);
}

void AravisCamera::poll() noexcept {
  const std::int64_t now = mono_ns();
  if (state_.load(std::memory_order_relaxed) == State::Disconnected) {
    if (now < next_connect_ns_) {
      timespec ts{0, static_cast<long>(std::min<std::int64_t>(next_connect_ns_ - now, 50'000'000))};
      nanosleep(&ts, nullptr);
      return;
    }
    next_connect_ns_ = now + static_cast<std::int64_t>(p_.reconnect_interval_s * 1e9);
    connect();
    return;
  }
  if (control_lost_.load(std::memory_order_acquire)) {
    counters_.increment(Counter::ControlLost);
    counters_.increment(Counter::Disconnects);
    disconnect(true);
    return;
  }
  ArvBuffer* b = arv_stream_timeout_pop_buffer(arv_->stream, static_cast<guint64>(p_.pop_timeout_s * 1e6));
  if (!b) {
    counters_.increment(Counter::PopTimeouts);
    update_statistics();
    if (mono_ns() - last_frame_ns_ > static_cast<std::int64_t>(p_.lost_after_s * 1e9)) {
      counters_.increment(Counter::SilentTimeouts);
      counters_.increment(Counter::Disconnects);
      disconnect(true);
    }
    return;
  }
  handle_buffer(b);
  arv_stream_push_buffer(arv_->stream, b);  // always back, whatever it held
  update_statistics();
}

void AravisCamera::handle_buffer(void* buffer) noexcept {
  ArvBuffer* b = static_cast<ArvBuffer*>(buffer);
  // Every buffer carries a block id, failed or not: the ids never seen are frames lost outright.
  const std::uint64_t id = arv_buffer_get_frame_id(b);
  std::uint64_t step = 1;
  if (have_block_id_) {
    step = block_id_delta(last_block_id_, id);
    if (step > 1) counters_.increment(Counter::FramesLost, step - 1);
  }
  have_block_id_ = true;
  last_block_id_ = id;
  if (step > 0) {
    if (sequence_started_)
      sequence_ += static_cast<std::uint32_t>(step);
    else
      sequence_started_ = true;
  }

  const ArvBufferStatus st = arv_buffer_get_status(b);
  if (st != ARV_BUFFER_STATUS_SUCCESS) {
    counters_.increment(Counter::Failed);
    switch (st) {
      case ARV_BUFFER_STATUS_MISSING_PACKETS: counters_.increment(Counter::MissingPackets); break;
      case ARV_BUFFER_STATUS_SIZE_MISMATCH: counters_.increment(Counter::SizeMismatch); break;
      case ARV_BUFFER_STATUS_TIMEOUT: counters_.increment(Counter::BufferTimeouts); break;
      case ARV_BUFFER_STATUS_WRONG_PACKET_ID: counters_.increment(Counter::WrongPacketId); break;
      case ARV_BUFFER_STATUS_ABORTED: counters_.increment(Counter::Aborted); break;
      default: break;
    }
    return;
  }
  const std::size_t bpp = source_bytes_per_pixel(layout_);
  size_t size = 0;
  const auto* data = static_cast<const std::uint8_t*>(arv_buffer_get_image_data(b, &size));
  if (arv_buffer_get_payload_type(b) != ARV_BUFFER_PAYLOAD_TYPE_IMAGE || !data ||
      arv_buffer_get_image_width(b) != width_ || arv_buffer_get_image_height(b) != height_ ||
      size < static_cast<std::size_t>(width_) * height_ * bpp) {
    counters_.increment(Counter::FormatErrors);
    return;
  }
  last_frame_ns_ = mono_ns();
  hal::ImagePool::Lease lease = pool_.acquire_for_write();
  if (!lease.valid()) return;  // every slot held by readers: counted by the pool (exhausted)
  const int stride = width_ * static_cast<int>(bpp);
  if (is_bayer(layout_))
    bayer8_to_grey(data, width_, height_, width_, lease.bytes(), stride);
  else
    std::memcpy(lease.bytes(), data, static_cast<std::size_t>(stride) * height_);
  hal::ImageFrame& f = lease.meta();
  f.timestamp_ns = stamp(arv_buffer_get_system_timestamp(b));
  f.sequence = sequence_;
  f.device_id = p_.device_id;
  f.image = hal::ImageView{lease.bytes(), width_, height_, stride,
                           layout_ == SourceLayout::Mono16 ? hal::PixelFormat::Mono16 : hal::PixelFormat::Mono8};
  lease.commit();
  counters_.increment(Counter::Frames);
}

std::int64_t AravisCamera::stamp(std::uint64_t system_timestamp_ns) noexcept {
  // The offset is read now rather than once, so a wall-clock step (NTP) moves only later frames.
  const std::int64_t offset = mono_ns() - clock_ns(CLOCK_REALTIME);
  std::int64_t t = static_cast<std::int64_t>(system_timestamp_ns) + offset -
                   static_cast<std::int64_t>(exposure_us_ * 500.0);
  if (system_timestamp_ns == 0) t = mono_ns();  // a transport that does not stamp
  if (t <= last_stamp_ns_) {
    counters_.increment(Counter::TimeStepsBack);
    t = last_stamp_ns_ + 1;
  }
  last_stamp_ns_ = t;
  return t;
}

void AravisCamera::update_statistics() noexcept {
  guint64 completed = 0, failures = 0, underruns = 0;
  arv_stream_get_statistics(arv_->stream, &completed, &failures, &underruns);
  if (completed > seen_completed_) counters_.increment(Counter::StreamCompleted, completed - seen_completed_);
  if (failures > seen_failures_) counters_.increment(Counter::StreamFailures, failures - seen_failures_);
  if (underruns > seen_underruns_) counters_.increment(Counter::Underruns, underruns - seen_underruns_);
  seen_completed_ = completed;
  seen_failures_ = failures;
  seen_underruns_ = underruns;
}

hal::Status AravisCamera::read(hal::ImagePool::Lease& out) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  out = pool_.acquire_oldest();
  return out.valid() ? hal::Status::Ok : hal::Status::NoData;
}

}  // namespace robot::drivers::aravis
