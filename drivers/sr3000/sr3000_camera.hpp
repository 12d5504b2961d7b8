#pragma once
// Mesa SR3000 time-of-flight camera through libmesasr (loaded at run time). SR_Acquire blocks for
// the integration and the USB transfer, so acquisition runs on a thread of its own with normal
// scheduling, never on a real-time loop; frames reach the pipeline through the fixed pool
// (drop-oldest, counted). The thread is a small state machine: stream while acquisitions succeed,
// close the camera after a run of failures (unplugged, USB reset) and open it again until it
// answers. Each frame is stamped at the middle of its integration on the robot's clock.
#include <atomic>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "drivers/hal/camera_devices.hpp"
#include "drivers/hal/clock.hpp"
#include "drivers/hal/counters.hpp"
#include "drivers/hal/device_base.hpp"
#include "drivers/sr3000/mesa_library.hpp"
#include "drivers/sr3000/sr3000_params.hpp"

namespace robot::drivers::sr3000 {

class Sr3000Camera final : public hal::DeviceBase<hal::TofDevice> {
 public:
  enum class Counter : std::uint8_t { Frames, AcquireFailures, BadImages, Resets, Reopens, DroppedFrames, PoolExhausted, InvalidPixels, kCount };
  enum class Link : std::uint8_t { Closed, Streaming };

  Sr3000Camera(Sr3000Params params, const hal::Clock& clock);
  ~Sr3000Camera() override;
  Sr3000Camera(const Sr3000Camera&) = delete;
  Sr3000Camera& operator=(const Sr3000Camera&) = delete;

  const char* name() const noexcept override { return params_.name.c_str(); }
  // Loads the library, opens the camera and sets it up, allocates the pool. Unavailable (with
  // error() saying why, naming the library) when the library or the camera is missing.
  hal::Status configure() noexcept override;
  hal::Status read(hal::TofPool::Lease& out) noexcept override;
  std::span<const hal::NamedCounter> counters() const noexcept override { return counters_.all(); }

  const std::string& error() const { return error_; }
  Link link() const { return link_.load(std::memory_order_acquire); }
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  double wrap_distance_m() const;

 private:
  void on_activate() noexcept override;
  void on_deactivate() noexcept override;
  bool open_camera(std::string& why) noexcept;
  void close_camera() noexcept;
  void acquisition_loop() noexcept;
  bool deliver(hal::timestamp_ns stamp) noexcept;

  Sr3000Params params_;
  const hal::Clock& clock_;
  MesaLibrary lib_;
  mesa::SRCAM cam_ = nullptr;
  int rows_ = 0, cols_ = 0;
  std::vector<float> metres_per_unit_z_;  // per pixel: raw units -> z depth (wrap and ray folded in)
  hal::TofPool pool_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<Link> link_{Link::Closed};
  std::uint32_t sequence_ = 0;
  unsigned char integration_code_ = 49;
  std::uint64_t drops_seen_ = 0;
  std::string error_;
  hal::CounterSet<static_cast<std::size_t>(Counter::kCount)> counters_{
      {"frames", "acquire_failures", "bad_images", "resets", "reopens", "dropped_frames", "pool_exhausted", "invalid_pixels"}};
};

}  // namespace robot::drivers::sr3000
