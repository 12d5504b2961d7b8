#pragma once
// A simulated SR3000-class time-of-flight camera: 176 x 144 depth and amplitude at 25 Hz. Range is
// measured by phase, so it wraps at c / (2 f_mod) (7.49 m at 20 MHz). Amplitude follows albedo,
// incidence and 1 / d^2; range noise grows as amplitude falls; weak pixels are invalid (NaN).
// Configured episodes distort the data like the real sensor does: multipath (surfaces near bright
// or concave geometry read too far) and flying pixels (edge pixels mixing foreground and background).
#include <span>
#include <vector>

#include "drivers/hal/camera_devices.hpp"
#include "drivers/hal/counters.hpp"
#include "drivers/hal/device_base.hpp"
#include "drivers/hal/spsc_queue.hpp"
#include "estimation/render/renderer.hpp"
#include "hal_sim/sensors/sensor_specs.hpp"
#include "hal_sim/sensors/sim_context.hpp"
#include "hal_sim/sim_rng.hpp"
#include "hal_sim/sim_world.hpp"

namespace robot::sim {

constexpr double kSpeedOfLight = 299'792'458.0;

class SimTof final : public hal::DeviceBase<hal::TofDevice> {
 public:
  enum class Counter : std::uint8_t { Frames, InvalidPixels, DistortedFrames, BlackoutFrames, kCount };
  SimTof(const TofSpec& spec, const SimContext& ctx);
  const char* name() const noexcept override { return spec_.name.c_str(); }
  hal::Status configure() noexcept override;
  std::span<const hal::NamedCounter> counters() const noexcept override { return counters_.all(); }
  hal::Status read(hal::TofPool::Lease& out) noexcept override;

  void capture(hal::timestamp_ns now, const GroundTruth& truth) noexcept;
  hal::SpscQueue<SensorTruth, 64>& truth_out() { return truth_out_; }
  const TofSpec& spec() const { return spec_; }
  // Real time: scenario time 0 on the robot clock (start-up only, before the sensor's loop runs).
  void set_scenario_start(hal::timestamp_ns t) { ctx_.start_ns = t; }
  render::CameraIntrinsics intrinsics() const;
  double wrap_distance_m() const { return kSpeedOfLight / (2.0 * spec_.modulation_hz); }
  // The noise-free z depth of the last capture (ground truth depth map).
  const std::vector<float>& true_depth_z_m() const { return renderer_.depth_z_m(); }

 private:
  TofSpec spec_;
  SimContext ctx_;
  render::Renderer renderer_;
  hal::TofPool pool_;
  std::vector<render::TexturedRect> dynamic_;
  std::vector<float> ray_norm_;  // |(x, y, 1)| per pixel: range = z * ray_norm
  std::vector<float> range_;
  hal::SpscQueue<SensorTruth, 64> truth_out_;
  SimRng rng_;
  std::uint32_t seq_ = 0;
  hal::CounterSet<static_cast<std::size_t>(Counter::kCount)> counters_{{"frames", "invalid_pixels", "distorted_frames", "blackout_frames"}};
};

}  // namespace robot::sim
