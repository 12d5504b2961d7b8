#include "drivers/sr3000/sr3000_camera.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "drivers/sr3000/raw_distance.hpp"

namespace robot::drivers::sr3000 {

Sr3000Camera::Sr3000Camera(Sr3000Params params, const hal::Clock& clock) : params_(std::move(params)), clock_(clock) {}

Sr3000Camera::~Sr3000Camera() {
  if (active()) deactivate();
  close_camera();
}

double Sr3000Camera::wrap_distance_m() const { return sr3000::wrap_distance_m(params_.modulation_hz); }

bool Sr3000Camera::open_camera(std::string& why) noexcept {
  mesa::SRCAM cam = nullptr;
  if (lib_.open_usb(&cam, params_.serial) <= 0 || cam == nullptr) {
    char serial[32];
    std::snprintf(serial, sizeof serial, "0x%08x", params_.serial);
    why = std::string("no SR3000 answered on USB (") + (params_.serial ? std::string("serial ") + serial : "first camera") +
          ") through " + lib_.path();
    return false;
  }
  const auto code = modulation_code(params_.modulation_hz);
  lib_.set_timeout(cam, params_.timeout_ms);
  // Fixed-pattern-noise correction only: the 3x3 median would blend edges into flying pixels the
  // estimators reject by themselves.
  bool ok = lib_.set_mode(cam, mesa::AM_COR_FIX_PTRN) >= 0 && lib_.set_modulation_frequency(cam, *code) >= 0 &&
            lib_.set_integration_time(cam, integration_code(params_.integration_time_ms)) >= 0;
  // Mesa's suggested SR3000 auto-exposure set-up (min 5, max 255, 10 % over, position 45); 0xff: off.
  ok = ok && (params_.auto_exposure ? lib_.set_auto_exposure(cam, 5, 255, 10, 45)
                                    : lib_.set_auto_exposure(cam, mesa::kAutoExposureOff, 0, 0, 0)) >= 0;
  const int rows = static_cast<int>(lib_.get_rows(cam)), cols = static_cast<int>(lib_.get_cols(cam));
  if (!ok) why = "the SR3000 refused its settings (mode, modulation, integration time or auto exposure)";
  else if (rows <= 0 || cols <= 0 || (rows_ != 0 && (rows != rows_ || cols != cols_))) {
    why = "the SR3000 reports an image of " + std::to_string(cols) + " x " + std::to_string(rows) +
          (rows_ ? " instead of " + std::to_string(cols_) + " x " + std::to_string(rows_) : std::string());
    ok = false;
  }
  if (!ok) {
    lib_.close(cam);
    return false;
  }
  rows_ = rows;
  cols_ = cols;
  cam_ = cam;
  integration_code_ = integration_code(params_.integration_time_ms);
  return true;
}

void Sr3000Camera::close_camera() noexcept {
  if (cam_) lib_.close(cam_);
  cam_ = nullptr;
  link_.store(Link::Closed, std::memory_order_release);
}

hal::Status Sr3000Camera::configure() noexcept {
  if (!modulation_code(params_.modulation_hz)) {
    error_ = params_.name + ": the SR3000 cannot modulate at " + std::to_string(params_.modulation_hz / 1e6) +
             " MHz (40, 30, 21, 20 or 19 MHz)";
    return hal::Status::InvalidArgument;
  }
  if (!(params_.fx > 0 && params_.fy > 0)) {
    error_ = params_.name + ": the SR3000 needs its intrinsics (fx, fy, cx, cy) to turn ranges into depth";
    return hal::Status::InvalidArgument;
  }
  try {
    if (!lib_.loaded() && !lib_.load(params_.library)) {
      error_ = params_.name + ": " + lib_.error();
      return hal::Status::Unavailable;
    }
    std::string why;
    if (!cam_ && !open_camera(why)) {
      error_ = params_.name + ": " + why;
      return hal::Status::Unavailable;
    }
    const std::size_t n = static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_);
    metres_per_unit_z_.resize(n);
    const double per_unit = metres_per_raw_unit(params_.modulation_hz);
    for (int y = 0; y < rows_; ++y)
      for (int x = 0; x < cols_; ++x) {
        const double dx = (x - params_.cx) / params_.fx, dy = (y - params_.cy) / params_.fy;
        metres_per_unit_z_[static_cast<std::size_t>(y * cols_ + x)] = static_cast<float>(per_unit / std::sqrt(dx * dx + dy * dy + 1.0));
      }
    if (pool_.configure(params_.pool_slots, n * (sizeof(float) + sizeof(std::uint16_t))) != hal::Status::Ok) {
      error_ = params_.name + ": the frame pool needs at least two slots";
      return hal::Status::InvalidArgument;
    }
  } catch (const std::bad_alloc&) {
    error_ = params_.name + ": out of memory";
    return hal::Status::Fault;
  }
  link_.store(Link::Streaming, std::memory_order_release);
  return configured();
}

hal::Status Sr3000Camera::read(hal::TofPool::Lease& out) noexcept {
  if (!active()) return hal::Status::NotConfigured;
  out = pool_.acquire_oldest();
  return out.valid() ? hal::Status::Ok : hal::Status::NoData;
}

void Sr3000Camera::on_activate() noexcept {
  running_.store(true, std::memory_order_release);
  try {
    thread_ = std::thread([this] { acquisition_loop(); });
  } catch (const std::system_error&) {
    running_.store(false);
    counters_.increment(Counter::AcquireFailures);
  }
}

void Sr3000Camera::on_deactivate() noexcept {
  running_.store(false, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

void Sr3000Camera::acquisition_loop() noexcept {
  // A thread inherits its creator's policy: started from a SCHED_FIFO loop it would compete with
  // control for the CPU while it waits on USB. Acquisition is not real-time work.
  sched_param sp{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
  int consecutive_failures = 0;
  std::string why;
  why.reserve(256);
  while (running_.load(std::memory_order_acquire)) {
    if (!cam_) {
      for (int waited = 0; waited < params_.reopen_interval_ms && running_.load(std::memory_order_acquire); waited += 10)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (!running_.load(std::memory_order_acquire)) break;
      if (open_camera(why)) {
        counters_.increment(Counter::Reopens);
        link_.store(Link::Streaming, std::memory_order_release);
        consecutive_failures = 0;
      }
      continue;
    }
    const hal::timestamp_ns t0 = clock_.now();
    const int bytes = lib_.acquire(cam_);
    const hal::timestamp_ns t1 = clock_.now();
    // SR_Acquire triggers the integration and then waits for the USB transfer: the frame is
    // stamped at the middle of the integration, which starts with the call (never later than
    // the middle of the call, should the library return early).
    const auto half_integration = static_cast<hal::timestamp_ns>(integration_ms(integration_code_) * 0.5e6);
    if (bytes >= 0 && deliver(t0 + std::min(half_integration, (t1 - t0) / 2))) {
      consecutive_failures = 0;
      continue;
    }
    counters_.increment(bytes < 0 ? Counter::AcquireFailures : Counter::BadImages);
    if (++consecutive_failures >= params_.failures_before_reset) {
      counters_.increment(Counter::Resets);
      close_camera();
    }
  }
}

bool Sr3000Camera::deliver(hal::timestamp_ns stamp) noexcept {
  mesa::ImgEntry* list = nullptr;
  const int count = lib_.get_image_list(cam_, &list);
  const std::uint16_t* distance = nullptr;
  const std::uint16_t* amplitude = nullptr;
  for (int i = 0; list && i < count; ++i) {
    const mesa::ImgEntry& e = list[i];
    if (e.dataType != mesa::ImgEntry::DT_USHORT || e.width != cols_ || e.height != rows_ || !e.data) continue;
    if (e.imgType == mesa::ImgEntry::IT_DISTANCE) distance = static_cast<const std::uint16_t*>(e.data);
    if (e.imgType == mesa::ImgEntry::IT_AMPLITUDE) amplitude = static_cast<const std::uint16_t*>(e.data);
  }
  if (!distance || !amplitude) return false;

  hal::TofPool::Lease lease = pool_.acquire_for_write();
  if (!lease.valid()) {
    counters_.increment(Counter::PoolExhausted);
    return true;  // the camera is fine; every slot is held by readers
  }
  const std::size_t n = static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_);
  auto* depth = reinterpret_cast<float*>(lease.bytes());
  auto* amp = reinterpret_cast<std::uint16_t*>(lease.bytes() + n * sizeof(float));
  const auto threshold = static_cast<double>(params_.amplitude_threshold);
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  std::uint64_t invalid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint16_t raw = distance[i];
    amp[i] = amplitude[i];
    if (amplitude[i] < threshold || (raw & static_cast<std::uint16_t>(~kNoRangeBits)) == 0) {
      depth[i] = kNaN;
      ++invalid;
    } else {
      depth[i] = static_cast<float>(decode_raw_units(raw)) * metres_per_unit_z_[i];
    }
  }
  hal::TofFrame& f = lease.meta();
  f.timestamp_ns = stamp;
  f.sequence = ++sequence_;
  f.device_id = params_.device_id;
  f.depth_m = {lease.bytes(), cols_, rows_, cols_ * static_cast<int>(sizeof(float)), hal::PixelFormat::Float32};
  f.amplitude = {lease.bytes() + n * sizeof(float), cols_, rows_, cols_ * static_cast<int>(sizeof(std::uint16_t)), hal::PixelFormat::Mono16};
  f.modulation_frequency_hz = params_.modulation_hz;
  f.integration_time_ms = static_cast<float>(integration_ms(integration_code_));
  // Under auto exposure the library changes the integration time; the next stamp needs it.
  if (lib_.get_integration_time) integration_code_ = lib_.get_integration_time(cam_);
  lease.commit();
  counters_.increment(Counter::Frames);
  counters_.increment(Counter::InvalidPixels, invalid);
  const std::uint64_t drops = pool_.dropped();
  counters_.increment(Counter::DroppedFrames, drops - drops_seen_);
  drops_seen_ = drops;
  return true;
}

}  // namespace robot::drivers::sr3000
