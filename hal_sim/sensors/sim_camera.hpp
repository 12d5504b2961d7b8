#pragma once
// A simulated mono camera: renders the world from its mount on the robot at its frame rate into a
// fixed pool of frames, with the scenario's lighting and seeded sensor noise.
#include <span>
#include <vector>

#include "drivers/hal/camera_devices.hpp"
#include "drivers/hal/counters.hpp"
#include "drivers/hal/device_base.hpp"
#include "drivers/hal/spsc_queue.hpp"
#include "estimation/render/renderer.hpp"
#include "hal_sim/sensors/sensor_specs.hpp"
#include "hal_sim/sensors/sim_context.hpp"
#include "hal_sim/sim_world.hpp"

namespace robot::sim {

class SimCamera final : public hal::DeviceBase<hal::CameraDevice> {
 public:
  enum class Counter : std::uint8_t { Frames, Dropped, kCount };
  SimCamera(const CameraSpec& spec, const SimContext& ctx);

  const char* name() const noexcept override { return spec_.name.c_str(); }
  hal::Status configure() noexcept override;
  std::span<const hal::NamedCounter> counters() const noexcept override { return counters_.all(); }
  hal::Status read(hal::ImagePool::Lease& out) noexcept override;

  // Simulator side: renders the frame exposed at `now` with the robot where `truth` says.
  void capture(hal::timestamp_ns now, const GroundTruth& truth) noexcept;
  // Camera poses at capture (for /ground_truth); one reader.
  hal::SpscQueue<SensorTruth, 64>& truth_out() { return truth_out_; }
  const CameraSpec& spec() const { return spec_; }
  // Real time: scenario time 0 on the robot clock (start-up only, before the sensor's loop runs).
  void set_scenario_start(hal::timestamp_ns t) { ctx_.start_ns = t; }
  const render::Renderer& renderer() const { return renderer_; }

 private:
  CameraSpec spec_;
  SimContext ctx_;
  render::Renderer renderer_;
  hal::ImagePool pool_;
  std::vector<render::TexturedRect> dynamic_;
  std::vector<float> blur_;  // exposure-averaged albedo when motion blur is on
  hal::SpscQueue<SensorTruth, 64> truth_out_;
  // Body roll/pitch disturbance at scenario time t (rad), and its state.
  Eigen::Vector2d disturbance(double t, const GroundTruth& truth) noexcept;
  double vib_phase_[4] = {0, 0, 0, 0};
  double accel_filtered_ = 0, last_t_ = -1;
  std::uint32_t seq_ = 0;
  std::uint64_t dropped_seen_ = 0;
  hal::CounterSet<static_cast<std::size_t>(Counter::kCount)> counters_{{"frames", "dropped_frames"}};
};

// Fills a SensorTruth from a world pose.
SensorTruth make_sensor_truth(hal::timestamp_ns t, std::uint32_t seq, const Eigen::Isometry3d& T_world_sensor);

}  // namespace robot::sim
