#pragma once
// A simulated rectified stereo pair: two identical pinhole cameras, the right one baseline_m along
// the left camera's optical x axis, exposed together.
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

class SimStereoCamera final : public hal::DeviceBase<hal::StereoCameraDevice> {
 public:
  SimStereoCamera(const StereoSpec& spec, const SimContext& ctx);
  const char* name() const noexcept override { return spec_.name.c_str(); }
  hal::Status configure() noexcept override;
  std::span<const hal::NamedCounter> counters() const noexcept override { return counters_.all(); }
  hal::Status read(hal::StereoPool::Lease& out) noexcept override;

  void capture(hal::timestamp_ns now, const GroundTruth& truth) noexcept;
  hal::SpscQueue<SensorTruth, 64>& truth_out() { return truth_out_; }  // left camera poses
  const StereoSpec& spec() const { return spec_; }
  // Real time: scenario time 0 on the robot clock (start-up only, before the sensor's loop runs).
  void set_scenario_start(hal::timestamp_ns t) { ctx_.start_ns = t; }
  render::CameraIntrinsics intrinsics() const;

 private:
  StereoSpec spec_;
  SimContext ctx_;
  render::Renderer left_, right_;
  hal::StereoPool pool_;
  std::vector<render::TexturedRect> dynamic_;
  hal::SpscQueue<SensorTruth, 64> truth_out_;
  std::uint32_t seq_ = 0;
  hal::CounterSet<1> counters_{{"frames"}};
};

}  // namespace robot::sim
